// Stiffness and cycle minima on curves whose answers are known in closed form.
#include "engine/core/types.hpp"
#include "io/report/chamber_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast::io::report {
namespace {

TEST(ChamberMetrics, StraightLineThroughTheOriginHasOneStiffness) {
  std::vector<double> s, p;
  for (int k = 0; k <= 20; ++k) {
    s.push_back(1e-3 * k);       // m
    p.push_back(2.0e7 * 1e-3 * k);  // 20 kPa/mm = 2e7 Pa/m
  }
  const Stiffness k = normal_stiffness(s, p, 0.5);
  ASSERT_TRUE(k.valid);
  EXPECT_NEAR(k.seed, 2.0e7, 1e-3);
  EXPECT_NEAR(k.secant_last, 2.0e7, 1e-3);
  EXPECT_NEAR(k.tangent_fit, 2.0e7, 1e-3);
  EXPECT_EQ(k.fit_points, 11u);  // settlement 10..20 mm
}

TEST(ChamberMetrics, OffsetLineSeparatesTheSeedSecantFromTheSlope) {
  // p = 50 kPa + 10 kPa/mm s: at 20 mm the seed's ratio is 250 kPa / 20 mm = 12.5 kPa/mm,
  // the secant and the fitted slope over the last part are 10 kPa/mm.
  std::vector<double> s, p;
  for (int k = 1; k <= 20; ++k) {
    s.push_back(1e-3 * k);
    p.push_back(5.0e4 + 1.0e7 * 1e-3 * k);
  }
  const Stiffness k = normal_stiffness(s, p, 0.25);
  EXPECT_NEAR(k.seed, 1.25e7, 1e-2);
  EXPECT_NEAR(k.secant_last, 1.0e7, 1e-2);
  EXPECT_NEAR(k.tangent_fit, 1.0e7, 1e-2);
  EXPECT_NEAR(k.from_settlement, 0.015, 1e-12);
}

TEST(ChamberMetrics, NoSettlementNoStiffness) {
  EXPECT_FALSE(normal_stiffness({0.0, 0.0}, {1.0, 2.0}, 0.5).valid);
  EXPECT_FALSE(normal_stiffness({}, {}, 0.5).valid);
}

TEST(ChamberMetrics, CycleMinimaOfASinusoidalLoad) {
  // 10 Hz, rows every 5 ms for 3.02 s; stress 80 + 70 sin(2 pi f t) kPa, minimum at t = (N - 1/4) / f;
  // settlement ratchets 1 mm per completed cycle: at the minimum of cycle N it is N - 1 mm.
  LoadCurve c;
  for (int r = 0; r <= 604; ++r) {
    const double t = 0.005 * r;
    c.step.push_back(r);
    c.time.push_back(t);
    c.stress.push_back(8e4 + 7e4 * std::sin(2.0 * pi * 10.0 * t));
    c.settlement.push_back(1e-3 * std::floor(10.0 * t + 1e-9));
  }
  const std::vector<CycleRow> rows = cycle_minima(c, 10.0);
  ASSERT_EQ(rows.size(), 30u);
  for (const CycleRow& r : rows) {
    EXPECT_NEAR(r.time, (r.cycle - 0.25) / 10.0, 1e-9);
    EXPECT_NEAR(r.stress_min, 1e4, 1e-6);
    EXPECT_NEAR(r.settlement, 1e-3 * (r.cycle - 1), 1e-12);
  }
  EXPECT_THROW(cycle_minima(c, 0.0), std::invalid_argument);
}

TEST(ChamberMetrics, CountsStepsInAHalfOpenInterval) {
  const std::vector<std::int64_t> steps = {5, 10, 10, 20, 30};
  EXPECT_EQ(count_in(steps, 10, 30), 2);
  EXPECT_EQ(count_in(steps, 0, 10), 3);
  EXPECT_EQ(count_in(steps, 30, 40), 0);
}

}  // namespace
}  // namespace ballast::io::report
