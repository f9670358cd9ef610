// Analysis of a specimen's load curve: peak, strain at peak, secant modulus and point-load index
// on curves whose answers are known by construction.

#include "engine/scenario/measure.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

// A curve rising linearly with slope E to `peak` at strain `e_peak`, then falling linearly.
std::vector<CurvePoint> triangle(double modulus, double e_peak, double area, int n) {
  std::vector<CurvePoint> c;
  for (int k = 0; k <= n; ++k) {
    CurvePoint p;
    p.step = k;
    p.strain = 2.0 * e_peak * k / n;
    p.stress = p.strain <= e_peak ? modulus * p.strain : modulus * (2.0 * e_peak - p.strain) * 0.5;
    p.force = p.stress * area;
    p.displacement = p.strain * 0.03;
    p.bonds_broken = p.strain > e_peak ? k : 0;
    c.push_back(p);
  }
  return c;
}

TEST(AnalyseCurve, LinearBranchGivesItsSlopeAndThePeak) {
  spec::Measure m;
  m.area = 2.25e-4;
  const auto c = triangle(2.0e8, 0.05, m.area, 1000);
  const SpecimenResult r = analyse_curve(m, c);
  EXPECT_EQ(r.test, "compression");
  EXPECT_NEAR(r.peak_stress, 2.0e8 * 0.05, 1e-6);
  EXPECT_NEAR(r.strain_at_peak, 0.05, 1e-12);
  EXPECT_NEAR(r.modulus / 2.0e8, 1.0, 1e-9);
  EXPECT_NEAR(r.displacement_at_peak, 0.05 * 0.03, 1e-12);
  EXPECT_EQ(r.bonds_broken_at_peak, 0);
  EXPECT_EQ(r.bonds_broken_total, 1000);
  EXPECT_NEAR(r.final_stress, 0.0, 1e-6);
}

TEST(AnalyseCurve, SecantIgnoresASeatingToe) {
  // A soft toe (a tenth of the slope) up to 1 % strain, then slope E: the 10-50 % secant sees E
  // once the toe stays below 10 % of the peak.
  spec::Measure m;
  m.area = 1.0;
  std::vector<CurvePoint> c;
  const double e = 1.0e9, toe = 0.001;
  for (int k = 0; k <= 2000; ++k) {
    CurvePoint p;
    p.strain = 0.03 * k / 2000.0;
    p.stress = p.strain < toe ? 0.1 * e * p.strain : 0.1 * e * toe + e * (p.strain - toe);
    p.force = p.stress;
    c.push_back(p);
  }
  const SpecimenResult r = analyse_curve(m, c);
  EXPECT_NEAR(r.modulus / e, 1.0, 1e-6);
}

TEST(AnalyseCurve, PointLoadIndexIsPeakOverDiameterSquared) {
  spec::Measure m;
  m.test = spec::Measure::Test::point_load;
  m.diameter = 0.051;
  std::vector<CurvePoint> c(3);
  c[0].force = 100.0;
  c[1].force = 3340.0;
  c[2].force = 50.0;
  const SpecimenResult r = analyse_curve(m, c);
  EXPECT_EQ(r.test, "point_load");
  EXPECT_NEAR(r.point_load_index, 3340.0 / (0.051 * 0.051), 1e-6);
  EXPECT_EQ(r.modulus, 0.0);  // no area: no stress, no modulus
}

TEST(AnalyseCurve, EmptyCurveReportsNothing) {
  const SpecimenResult r = analyse_curve(spec::Measure{}, {});
  EXPECT_EQ(r.points, 0);
  EXPECT_EQ(r.peak_force, 0.0);
}

TEST(AnalyseCurve, MetricsAreNamedInAFixedOrder) {
  const auto names = SpecimenResult{}.metrics();
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[1].first, "peak_force");
  EXPECT_EQ(names[2].first, "peak_stress");
  EXPECT_EQ(names[3].first, "strain_at_peak");
  EXPECT_EQ(names[5].first, "modulus");
  EXPECT_EQ(names[6].first, "point_load_index");
}

// Cycle k of a cyclic test ends at its load minimum, (k - 1/4) / f after the stage starts, and a
// snapshot outside the measured stage (or of another test) records no cycles.
TEST(CyclesCompleted, ACycleEndsAtItsLoadMinimumAndOnlyInTheMeasuredStage) {
  spec::Scenario sc;
  sc.measure.emplace();
  sc.measure->test = spec::Measure::Test::cyclic;
  sc.measure->stage = "cyclic";
  sc.measure->frequency = 8.0;  // a period of 0.125 s; cycle k ends (k - 0.25) / 8 s in
  spec::Stage cyclic, preload;
  cyclic.name = "cyclic";
  preload.name = "preload";
  StageProgress p;
  p.stage = &cyclic;
  p.start_time = 2.0;
  EXPECT_EQ(cycles_completed(sc, p, 2.0), 0);
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 0.09), 0);     // 0.72 periods in
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 0.0945), 1);   // 0.756: past the first load minimum
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 2.45), 19);    // 19.6
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 2.47), 20);    // 19.76
  p.stage = &preload;
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 2.47), 0);
  p.stage = &cyclic;
  sc.measure->test = spec::Measure::Test::compression;
  EXPECT_EQ(cycles_completed(sc, p, 2.0 + 2.47), 0);
}

}  // namespace
}  // namespace ballast
