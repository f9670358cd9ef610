// Breakages grouped by layer and template: counts and means of hand-made events.
#include "io/report/breakage_tables.hpp"

#include <gtest/gtest.h>

namespace ballast::io::report {
namespace {

BreakRecord at(double z, double sigma, double tau, double radius, std::int64_t body) {
  BreakRecord b;
  b.z = z;
  b.sigma = sigma;
  b.tau = tau;
  b.radius = radius;
  b.body = body;
  return b;
}

TEST(BreakageTables, LayersCountByHeightAboveTheFloor) {
  // Floor at z = 0.01: heights 0.02, 0.09 (layer 0-100), 0.15 (100-200), 0.25, 0.299 (200-300), 0.35 (outside).
  const std::vector<BreakRecord> b = {at(0.03, 2e6, 1e6, 1e-3, 0), at(0.10, 1e6, 3e6, 2e-3, 0), at(0.16, 5e6, 0, 1e-3, 1),
                                      at(0.26, 1e6, 1e6, 1e-3, 1), at(0.309, 3e6, 1e6, 3e-3, 2), at(0.36, 1e6, 0, 1e-3, 2)};
  const std::vector<BreakStats> rows = by_layer(b, 0.01, {0.0, 0.1, 0.2, 0.3});
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].label, "0-100");
  EXPECT_EQ(rows[0].count, 2);
  EXPECT_DOUBLE_EQ(rows[0].mean_sigma, 1.5e6);
  EXPECT_DOUBLE_EQ(rows[0].mean_tau, 2e6);
  EXPECT_DOUBLE_EQ(rows[0].mean_strength, 2.5e6);  // max(2, 1) and max(1, 3) MPa
  EXPECT_DOUBLE_EQ(rows[0].mean_diameter, 3e-3);   // 2 x mean(1, 2) mm
  EXPECT_EQ(rows[1].count, 1);
  EXPECT_EQ(rows[2].count, 2);
  EXPECT_EQ(rows[3].label, "outside");
  EXPECT_EQ(rows[3].count, 1);
  EXPECT_EQ(rows[4].label, "all");
  EXPECT_EQ(rows[4].count, 6);
}

TEST(BreakageTables, ShapesCountByTheBodysTemplate) {
  const std::vector<BreakRecord> b = {at(0, 1e6, 0, 1e-3, 0), at(0, 3e6, 0, 1e-3, 1), at(0, 2e6, 0, 1e-3, 2), at(0, 1e6, 0, 1e-3, 7)};
  const std::map<std::int64_t, std::string> tpl = {{0, "1"}, {1, "2"}, {2, "1"}, {3, "4"}};
  const std::vector<BreakStats> rows = by_template(b, tpl);
  ASSERT_EQ(rows.size(), 5u);  // 1, 2, 4, unknown, all
  EXPECT_EQ(rows[0].label, "1");
  EXPECT_EQ(rows[0].count, 2);
  EXPECT_DOUBLE_EQ(rows[0].mean_strength, 1.5e6);
  EXPECT_EQ(rows[1].count, 1);
  EXPECT_EQ(rows[2].label, "4");
  EXPECT_EQ(rows[2].count, 0);
  EXPECT_EQ(rows[3].label, "unknown");
  EXPECT_EQ(rows[3].count, 1);
  EXPECT_EQ(rows[4].count, 4);
}

}  // namespace
}  // namespace ballast::io::report
