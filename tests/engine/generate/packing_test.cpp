#include "engine/generate/packing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace ballast {
namespace {

TEST(Lattice, CubicCountAndSpacing) {
  const auto s = cubic_lattice(Vec3(0, 0, 0), Vec3(1, 1, 1), 0.1, 0.2);
  EXPECT_EQ(s.size(), 125u);  // 5 x 5 x 5 spheres of diameter 0.2 in a unit cube
  EXPECT_NEAR(s[1].x.x() - s[0].x.x(), 0.2, 1e-12);
  for (const auto& b : s) EXPECT_TRUE((b.x.array() >= 0.1 - 1e-12).all() && (b.x.array() <= 0.9 + 1e-12).all());
}

TEST(Lattice, HexagonalSpheresTouchButDoNotOverlap) {
  const auto s = hexagonal_lattice(Vec3(0, 0, 0), Vec3(2, 2, 2), 0.1, 0.0);
  double closest = 1e9;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) closest = std::min(closest, (s[i].x - s[j].x).norm());
  EXPECT_NEAR(closest, 0.2, 1e-9);
  // Close packing fills pi / sqrt(18) = 74 % of space away from the box faces.
  const double solid = static_cast<double>(s.size()) * 4.0 / 3.0 * pi * 1e-3;
  EXPECT_GT(solid / 8.0, 0.55);
}

TEST(Grading, SampledMassFollowsTheCurve) {
  // Grade 60 ballast near the lower bound (002 Table 8): 26.5 mm 0 %, 37.5 mm 25 %, 53 mm 90 %, 58 mm 100 %.
  const std::vector<GradingPoint> g{{0.0265, 0.0}, {0.0375, 25.0}, {0.053, 90.0}, {0.058, 100.0}};
  std::mt19937_64 rng(11);
  const auto d = sample_grading(g, 2.0, rng);  // 2 m^3 of solid: a few tens of thousands of stones
  double total = 0.0, below_375 = 0.0, below_53 = 0.0;
  for (double x : d) {
    const double v = x * x * x;
    total += v;
    if (x < 0.0375) below_375 += v;
    if (x < 0.053) below_53 += v;
    EXPECT_GE(x, 0.0265);
    EXPECT_LE(x, 0.058);
  }
  EXPECT_NEAR(100.0 * below_375 / total, 25.0, 1.0);
  EXPECT_NEAR(100.0 * below_53 / total, 90.0, 1.0);
  EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), std::greater<>()));
}

TEST(RandomPacking, PlacesWithoutOverlapInsideTheBox) {
  std::mt19937_64 rng(3);
  const std::vector<double> radii(300, 0.05);
  const auto s = random_packing(Vec3(0, 0, 0), Vec3(1, 1, 1), radii, false, 10000, rng);
  ASSERT_EQ(s.size(), 300u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE((s[i].x.array() >= 0.05).all() && (s[i].x.array() <= 0.95).all());
    for (std::size_t j = i + 1; j < s.size(); ++j) EXPECT_GE((s[i].x - s[j].x).norm(), 0.1);
  }
}

TEST(RandomPacking, JamsWithAClearError) {
  std::mt19937_64 rng(3);
  const std::vector<double> radii(200, 0.1);  // 84 % solid: impossible by sequential addition
  try {
    (void)random_packing(Vec3(0, 0, 0), Vec3(1, 1, 1), radii, false, 200, rng);
    FAIL() << "expected a jam";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("jammed after placing"), std::string::npos);
  }
  const auto overlapping = random_packing(Vec3(0, 0, 0), Vec3(1, 1, 1), radii, true, 1, rng);
  EXPECT_EQ(overlapping.size(), 200u);
}

}  // namespace
}  // namespace ballast
