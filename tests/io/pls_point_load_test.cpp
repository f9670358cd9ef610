// The point-load scenario of template 1 (scenarios/calibration/pls_template1.yaml), reduced to a
// fast run: loaded 20 times faster (0.1 m/s, strain rate 4 /s; the peak moves by 1 % against the
// scenario's rate) with the tips seated (platen friction 1, as steel tips that indent the rock,
// so that the doubled-strength run breaks bonds instead of slipping out). Physics that holds
// whatever the calibration: the lump between the tips is a spring in series with the two tip
// contacts, so its initial slope lies below the series stiffness of those contacts (k = pi R E*
// each, R the tip sphere's radius: the wall law with L = R). The peak is bond failure: bonds
// break at it, and doubling sigma_c and c raises it, by at most 2 (the factor of a linear lump
// failing at its first bond) and here by at least 1.15 (a peak set by slip or by a compression
// column does not move: x1.000 with the earlier templates). Measured x1.25, below 2 because the
// bonds fail at 14 % strain (E_bar 0.12 GPa, sigma_c 17 MPa) while the crown sphere is pushed
// into the lump (README, section pls_template*.yaml). Is = P / De^2 lies within 0.3-3 x 002's.
#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace ballast {
namespace {

const std::string pls_file = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/pls_template1.yaml";
constexpr double contact_emod = 1.2e9;  // Table 1, ballast-platen contact E*
constexpr double seed_lab_is = 1.284e6;  // 002, template 1, Pa
constexpr double seed_pfc_is = 1.199e6;

SpecimenResult run(double strength_factor, std::vector<CurvePoint>* curve) {
  const std::vector<std::string> set = {
      "contacts.1.friction=1.0", "stages.load.wall_motion.top.velocity=[0,0,-0.1]",
      "stages.load.travel.distance=0.003", "output.progress_seconds=0",
      "bonds.0.tensile_strength=" + std::to_string(1.7e7 * strength_factor),
      "bonds.0.cohesion=" + std::to_string(1.65e7 * strength_factor)};
  const spec::Scenario sc = io::load_scenario(pls_file, set);
  System system;
  build_system(sc, system);
  ScenarioRunner runner(sc, system);
  runner.prepare();
  SpecimenProbe probe(sc, system);
  runner.run(probe);
  EXPECT_TRUE(probe.finished());
  if (curve != nullptr) *curve = probe.curve();
  return probe.result();
}

TEST(PlsPointLoad, PeakIsBondFailureAndRisesWithBondStrength) {
  std::vector<CurvePoint> curve;
  const SpecimenResult base = run(1.0, &curve);
  ASSERT_GT(base.peak_force, 0.0);
  ASSERT_GT(curve.size(), 100u);
  // Both tips sit on spheres of radius 3.0 mm (the scenario's pose): k = pi R E* per contact.
  const double k_tip = pi * 3.0e-3 * contact_emod;
  const double k_series = 0.5 * k_tip;
  // Secant slope from 10 % to 50 % of the peak force.
  std::size_t a = 0, b = 0;
  while (a < curve.size() && curve[a].force < 0.1 * base.peak_force) ++a;
  b = a;
  while (b < curve.size() && curve[b].force < 0.5 * base.peak_force) ++b;
  ASSERT_LT(b, curve.size());
  const double slope = (curve[b].force - curve[a].force) / (curve[b].displacement - curve[a].displacement);
  EXPECT_LT(slope, k_series) << "slope " << slope << " N/m, tip contacts in series " << k_series;
  EXPECT_GT(slope, 0.2 * k_series) << "slope " << slope << " N/m, tip contacts in series " << k_series;
  // A peak inside the travel, with bonds broken at it.
  EXPECT_LT(base.displacement_at_peak, 0.0029) << "no peak within the travel";
  EXPECT_GE(base.bonds_broken_at_peak, 1);
  // The seed's order of magnitude (De = the cluster diameter, as the scenario).
  EXPECT_GT(base.point_load_index, 0.3 * seed_lab_is);
  EXPECT_LT(base.point_load_index, 3.0 * seed_lab_is);
  EXPECT_GT(base.point_load_index, 0.3 * seed_pfc_is);
  EXPECT_LT(base.point_load_index, 3.0 * seed_pfc_is);

  const SpecimenResult strong = run(2.0, nullptr);
  const double factor = strong.peak_force / base.peak_force;
  EXPECT_GE(strong.bonds_broken_at_peak, 1);
  EXPECT_GT(factor, 1.15);
  EXPECT_LT(factor, 2.0);
  std::printf("slope %.4g N/m (tip contacts in series %.4g N/m); peak %.4g N at %.4g mm, Is(De = 51 mm) %.4g kPa "
              "(lab %.0f), %lld bonds broken at the peak; doubled strength: peak %.4g N (x%.3f), %lld broken at it\n",
              slope, k_series, base.peak_force, base.displacement_at_peak * 1e3, base.point_load_index * 1e-3,
              seed_lab_is * 1e-3, static_cast<long long>(base.bonds_broken_at_peak), strong.peak_force, factor,
              static_cast<long long>(strong.bonds_broken_at_peak));
}

}  // namespace
}  // namespace ballast
