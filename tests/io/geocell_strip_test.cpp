// The geocell cell-wall UTS scenario (scenarios/calibration/geocell_strip_uts.yaml) on a short
// strip (20 mm instead of 108 mm, ~90 spheres): physics that holds whatever the calibration.
//  - Elastic slope against the affine (Voigt) bound of the bond network as generated: with
//    rotation held and kn = ks (kratio 1), every spring (bond and touching contact) is isotropic,
//    so the strain energy of the piecewise-linear field u_z = D clamp((z - z_grip) / H, 0, 1)
//    is 1/2 D^2 sum k (du_ij / D)^2 and, the field being admissible, the true stiffness F / D is at
//    most K_aff = sum k (du_ij / D)^2 (k = kbar_n A for a bond, pi r^2 E* / L for a contact).
//    A random packing relaxes non-affinely, so the slope lies below; by how much is a property
//    of the packing, measured here (0.6-1.0 of the bound for these near-hexagonal monolayers).
//  - Peak set by bond strength: linear bonds and held rotation make the bond stresses scale with
//    the strain, so doubling sigma_c and c would double the peak exactly but for what does not
//    scale: the pre-tension the bonds take when the mould is removed (the locked-in generation
//    overlaps push the strip apart) and the soft contacts that lose their overlap. The peak must
//    rise clearly (x 1.4 to 2.1; measured x 2.00) on an unchanged elastic branch.
#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ballast {
namespace {

const std::string strip_file = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/geocell_strip_uts.yaml";
constexpr double length = 0.020;  // m, the short strip (centres of its spheres within 1-19 mm)
constexpr double area = 2.6e-5;   // m^2, 13 x 2 mm

// Affine stiffness bound K_aff (N/m) of the specimen between the two groups, at the stage start.
class AffineBound final : public RunObserver {
 public:
  void stage_started(const System& sys, const StageProgress& prog) override {
    if (prog.stage->name != "pull") return;
    const auto& p = sys.particles;
    const std::uint32_t grip = sys.find_group("grip")->mask(), load = sys.find_group("load")->mask();
    double zg = -1.0, zl = 1.0;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if (p.group[i] & grip) zg = std::max(zg, p.x[i].z());
      if (p.group[i] & load) zl = std::min(zl, p.x[i].z());
    }
    gap = zl - zg;
    // Affine displacement per unit D of sphere i.
    auto u = [&](std::size_t i) {
      if (p.group[i] & grip) return 0.0;
      if (p.group[i] & load) return 1.0;
      return std::clamp((p.x[i].z() - zg) / gap, 0.0, 1.0);
    };
    for (std::size_t k = 0; k < sys.bonds.size(); ++k) {
      if (sys.bonds.broken[k]) continue;
      const auto i = static_cast<std::size_t>(sys.bonds.ia[k]), j = static_cast<std::size_t>(sys.bonds.ib[k]);
      const double rbar = sys.bonds.section[k].radius;
      const double du = u(j) - u(i);
      k_affine += sys.bonds.section[k].kn * pi * rbar * rbar * du * du;
    }
    const auto& nl = sys.neighbors();
    for (std::size_t i = 0; i < p.n_owned; ++i)
      for (std::uint32_t k = nl.first[i]; k < nl.first[i + 1]; ++k) {
        const std::size_t j = nl.partner[k];
        const double rs = p.radius[i] + p.radius[j];
        if ((p.x[j] - p.x[i]).squaredNorm() >= rs * rs) continue;
        const LinearContactLaw* law = sys.laws.contact(p.material[i], p.material[j]);
        if (law == nullptr) continue;
        const double du = u(j) - u(i);
        k_affine += law->normal_stiffness(p.radius[i], p.radius[j]) * du * du;
      }
  }
  double k_affine = 0.0;
  double gap = 0.0;
};

/// Runs the short strip; strengths scaled by `factor`.
SpecimenResult run(double factor, AffineBound& bound) {
  const std::vector<std::string> overrides{
      "particles.0.hi=[0.013, 0.002, 0.020]", "walls.top.point=[0, 0, 0.020]",
      "stages.bond.trim.hi=[0.013, 0.002, 0.020]", "stages.bond.groups.load.lo=[-1, -1, 0.018]",
      // 50 mm/s for 3.6 mm (18 % of the 20 mm strip), 7 mm (35 %) with doubled strengths.
      "stages.pull.duration=" + std::to_string(factor > 1.0 ? 0.14 : 0.072),
      "measure.length=0.020", "output.progress_seconds=0",
      "bonds.0.tensile_strength=" + std::to_string(8.7e6 * factor),
      "bonds.0.cohesion=" + std::to_string(3.98e7 * factor)};
  spec::Scenario sc = io::load_scenario(strip_file, overrides);
  System system;
  build_system(sc, system);
  ScenarioRunner runner(sc, system);
  runner.prepare();
  SpecimenProbe probe(sc, system);
  struct Both final : RunObserver {
    RunObserver& a;
    RunObserver& b;
    Both(RunObserver& x, RunObserver& y) : a(x), b(y) {}
    void stage_started(const System& s, const StageProgress& p) override {
      a.stage_started(s, p);
      b.stage_started(s, p);
    }
    void step_done(const System& s, const StageProgress& p) override { a.step_done(s, p); }
    void stage_finished(const System& s, const StageProgress& p, bool m) override { a.stage_finished(s, p, m); }
  } both(probe, bound);
  runner.run(both);
  return probe.result();
}

TEST(GeocellStrip, ElasticSlopeUnderTheAffineBoundAndPeakScalesWithStrength) {
  AffineBound bound;
  const SpecimenResult base = run(1.0, bound);
  ASSERT_GT(base.points, 1000);
  ASSERT_GT(bound.k_affine, 0.0);
  // Slope in the stress-strain units of the measure block: E = K length / area.
  const double e_affine = bound.k_affine * length / area;
  const double ratio = base.modulus / e_affine;
  std::printf("[strip] gap %.2f mm, E = %.4g MPa, affine bound %.4g MPa (ratio %.3f), peak %.4g MPa at %.2f %%, "
              "%lld bonds broken at peak\n",
              bound.gap * 1e3, base.modulus / 1e6, e_affine / 1e6, ratio, base.peak_stress / 1e6,
              base.strain_at_peak * 100, static_cast<long long>(base.bonds_broken_at_peak));
  EXPECT_LE(ratio, 1.0);
  EXPECT_GE(ratio, 0.6);
  // The peak is a bond failure: bonds break there and the curve falls after it.
  EXPECT_GT(base.bonds_broken_at_peak, 0);
  EXPECT_LT(base.final_stress, 0.5 * base.peak_stress);

  AffineBound unused;
  const SpecimenResult strong = run(2.0, unused);
  const double gain = strong.peak_stress / base.peak_stress;
  std::printf("[strip] doubled sigma_c and c: peak %.4g MPa at %.2f %% (x %.3f)\n", strong.peak_stress / 1e6,
              strong.strain_at_peak * 100, gain);
  EXPECT_LT(strong.strain_at_peak, 0.32);  // a peak inside the record (to 35 %), not its end
  EXPECT_GT(gain, 1.4);
  EXPECT_LT(gain, 2.1);
  // Same elastic branch: the strengths do not enter the stiffness.
  EXPECT_NEAR(strong.modulus, base.modulus, 0.02 * base.modulus);
}

}  // namespace
}  // namespace ballast
