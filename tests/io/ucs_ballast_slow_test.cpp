// The UCS calibration scenario (scenarios/calibration/ucs_ballast.yaml) at reduced resolution:
// physics that must hold whatever the calibration — an elastic slope bounded by the affine
// estimate from the bond and contact stiffness, a peak with bond breakage and softening after it,
// and a peak that rises with the bond strength.

#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace ballast {
namespace {

const std::string ucs_file = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/ucs_ballast.yaml";
constexpr double width = 0.015, height0 = 0.030;  // as generated; the settled height is measured
constexpr double contact_emod = 1.2e9;

const Wall& wall(const System& sys, const std::string& name) {
  for (const auto& w : sys.walls)
    if (w.name() == name) return w;
  throw std::runtime_error("no wall " + name);
}

// Affine (Voigt) modulus of the bonded network, an upper bound for the packing's modulus: with
// every bonded pair moving with the mean strain and kn = ks (kratio 1), sigma = S/(3V) eps, where
// S sums k L^2 over the bonded pairs, k = contact kn + bond kbar_n A, L = R1 + R2. For equal spheres
// this is phi Z (E* + E*_bar) / 4.
double affine_modulus(const System& sys, double height) {
  const auto& p = sys.particles;
  const auto& b = sys.bonds;
  double s = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (b.broken[k]) continue;
    const auto i = static_cast<std::size_t>(b.ia[k]);
    const auto j = static_cast<std::size_t>(b.ib[k]);
    const double rmin = std::min(p.radius[i], p.radius[j]);
    const double len = p.radius[i] + p.radius[j];
    const double k_contact = pi * rmin * rmin * contact_emod / len;
    const double rbar = b.section[k].radius;
    const double k_bond = b.section[k].kn * pi * rbar * rbar;
    s += (k_contact + k_bond) * len * len;
  }
  return s / (3.0 * width * width * height);
}

// Records platen stress against axial strain during the compression stage.
class UcsProbe final : public RunObserver {
 public:
  void stage_started(const System& sys, const StageProgress& prog) override {
    compressing_ = prog.stage->name == "compress";
    if (!compressing_) return;
    start_z_ = wall(sys, "top").displacement().z();
    height_ = height0 + start_z_ - wall(sys, "bottom").displacement().z();
    affine = affine_modulus(sys, height_);
    bonds_at_start = static_cast<std::int64_t>(sys.bonds.intact());
  }
  void step_done(const System& sys, const StageProgress&) override {
    if (!compressing_) return;
    const double eps = (start_z_ - wall(sys, "top").displacement().z()) / height_;
    // Mean of both platens: the specimen is loaded from the top, so the bottom lags slightly.
    stress.push_back(0.5 * (wall(sys, "top").stress() + wall(sys, "bottom").stress()));
    strain.push_back(eps);
    broken.push_back(static_cast<std::int64_t>(sys.bonds.broken_total()));
  }
  void stage_finished(const System&, const StageProgress&, bool) override { compressing_ = false; }

  std::vector<double> stress, strain;
  std::vector<std::int64_t> broken;
  double affine = 0.0;
  std::int64_t bonds_at_start = 0;

 private:
  bool compressing_ = false;
  double start_z_ = 0.0;
  double height_ = height0;
};

// 300 spheres of 0.44-2.2 mm (the full 1,655 scaled by (1655/300)^(1/3)), same solid fraction.
std::vector<std::string> reduced(double strength_factor) {
  return {"particles.0.count=300", "particles.0.radius_min=0.44e-3", "particles.0.radius_max=2.2e-3",
          "bonds.0.tensile_strength=" + std::to_string(1.7e7 * strength_factor),
          "bonds.0.cohesion=" + std::to_string(1.65e7 * strength_factor), "output.progress_seconds=0"};
}

UcsProbe run(double strength_factor) {
  spec::Scenario sc = io::load_scenario(ucs_file, reduced(strength_factor));
  System system;
  build_system(sc, system);
  ScenarioRunner runner(sc, system);
  runner.prepare();
  UcsProbe probe;
  runner.run(probe);
  return probe;
}

std::size_t peak_index(const UcsProbe& p) {
  return static_cast<std::size_t>(std::max_element(p.stress.begin(), p.stress.end()) - p.stress.begin());
}

// Secant slope between 10 % and 50 % of the peak stress (on the rising branch).
double elastic_slope(const UcsProbe& p) {
  const std::size_t peak = peak_index(p);
  const double smax = p.stress[peak];
  std::size_t i10 = 0, i50 = 0;
  while (i10 < peak && p.stress[i10] < 0.1 * smax) ++i10;
  i50 = i10;
  while (i50 < peak && p.stress[i50] < 0.5 * smax) ++i50;
  return (p.stress[i50] - p.stress[i10]) / (p.strain[i50] - p.strain[i10]);
}

TEST(UcsBallast, ElasticSlopePeakBreakageAndStrengthScaling) {
  const UcsProbe base = run(1.0);
  ASSERT_GT(base.stress.size(), 100u);
  ASSERT_GT(base.bonds_at_start, 300);  // a connected specimen: > 2 bonds per sphere

  // (a) Positive slope, between 0.2x and 1.2x the affine bound (1.2: the bound's own sampling of
  // the specimen volume and the platen compliance are not exact).
  const double slope = elastic_slope(base);
  EXPECT_GT(slope, 0.2 * base.affine) << "slope " << slope << " affine " << base.affine;
  EXPECT_LT(slope, 1.2 * base.affine) << "slope " << slope << " affine " << base.affine;

  // (b) A peak inside the run, bonds broken by then, the stress well below it at the end.
  const std::size_t peak = peak_index(base);
  const double smax = base.stress[peak];
  EXPECT_GT(smax, 0.0);
  EXPECT_LT(peak + 10, base.stress.size()) << "no peak before the end of the travel";
  EXPECT_GT(base.broken.back(), 0);
  EXPECT_GT(base.broken.back(), base.broken[peak]);
  EXPECT_LT(base.stress.back(), 0.8 * smax);

  // (c) Doubled tensile strength and cohesion: a stronger specimen.
  const UcsProbe strong = run(2.0);
  const double smax_strong = strong.stress[peak_index(strong)];
  EXPECT_GT(smax_strong, 1.3 * smax) << "peak " << smax << " vs doubled strength " << smax_strong;
  RecordProperty("slope_pa", std::to_string(slope));
  RecordProperty("affine_pa", std::to_string(base.affine));
  RecordProperty("peak_pa", std::to_string(smax));
  RecordProperty("peak_strong_pa", std::to_string(smax_strong));
  std::printf("slope %.4g Pa, affine bound %.4g Pa, peak %.4g Pa at strain %.4g, broken %lld, "
              "doubled-strength peak %.4g Pa\n",
              slope, base.affine, smax, base.strain[peak], static_cast<long long>(base.broken.back()),
              smax_strong);
}

}  // namespace
}  // namespace ballast
