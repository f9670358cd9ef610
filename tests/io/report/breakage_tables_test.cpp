// Breakages grouped by layer and template: counts and means of hand-made events.
#include "io/report/breakage_tables.hpp"
#include "io/report/csv_table.hpp"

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

TEST(BreakageTables, PointLoadIndexIsTheBodyLoadOverItsSizeSquared) {
  // Body 1 (50 mm) broke under 2.5 kN and 5 kN, body 2 (40 mm) under 0.8 kN; body 3 has no size
  // and a log written before body_load existed gives none.
  const CsvTable t = CsvTable::parse(
      "time,step,x,y,z,mode,sigma,tau,bond_radius,id_a,id_b,body,body_load\n"
      "0.1,10,0,0,0.05,tension,1.7e7,0,0.002,1,2,1,2500\n"
      "0.2,20,0,0,0.05,shear,1e6,1.6e7,0.002,3,4,1,5000\n"
      "0.3,30,0,0,0.05,tension,1.7e7,0,0.002,5,6,2,800\n"
      "0.4,40,0,0,0.05,tension,1.7e7,0,0.002,7,8,3,900\n",
      "breaks.csv");
  std::vector<BreakRecord> b = break_records(t);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_DOUBLE_EQ(b[1].body_load, 5000.0);
  add_point_load_index(b, {{1, 0.05}, {2, 0.04}});
  EXPECT_DOUBLE_EQ(b[0].point_load_index, 1e6);  // 2.5 kN / (50 mm)^2
  EXPECT_DOUBLE_EQ(b[2].point_load_index, 5e5);  // 0.8 kN / (40 mm)^2
  EXPECT_LT(b[3].point_load_index, 0.0);
  const std::vector<BreakStats> rows = by_template(b, {{1, "1"}, {2, "2"}});
  ASSERT_EQ(rows.size(), 4u);  // 1, 2, unknown, all
  EXPECT_EQ(rows[0].indexed, 2);
  EXPECT_DOUBLE_EQ(rows[0].mean_point_load_index, 1.5e6);
  EXPECT_EQ(rows[2].indexed, 0);
  EXPECT_EQ(rows[3].count, 4);
  EXPECT_EQ(rows[3].indexed, 3);
  EXPECT_DOUBLE_EQ(rows[3].mean_point_load_index, 3.5e6 / 3.0);

  const CsvTable old = CsvTable::parse("time,step,x,y,z,mode,sigma,tau,bond_radius,id_a,id_b,body\n"
                                       "0.1,10,0,0,0.05,tension,1.7e7,0,0.002,1,2,1\n",
                                       "breaks.csv");
  std::vector<BreakRecord> o = break_records(old);
  add_point_load_index(o, {{1, 0.05}});
  EXPECT_LT(o[0].point_load_index, 0.0);
}

}  // namespace
}  // namespace ballast::io::report
