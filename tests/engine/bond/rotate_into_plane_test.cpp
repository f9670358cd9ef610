// rotate_into_plane: the shear force and bending moment of a bond are projected onto the turned
// contact plane and keep their magnitude, for the tiny turns of a step (series branch) and for
// large ones (square-root branch).

#include "engine/bond/parallel_bond.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast {
namespace {

class RotateIntoPlane : public ::testing::TestWithParam<double> {};

TEST_P(RotateIntoPlane, KeepsTheMagnitudeInTheNewPlane) {
  const double turn = GetParam();  // rad between the old plane and the new one
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  double worst_magnitude = 0.0, worst_normal = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 n0 = Vec3(g(rng), g(rng), g(rng)).normalized();
    Vec3 v = Vec3(g(rng), g(rng), g(rng));
    v = (v - v.dot(n0) * n0).normalized() * (1.0 + std::abs(g(rng)));  // in the old plane
    const Vec3 axis = n0.cross(Vec3(g(rng), g(rng), g(rng))).normalized();
    const Vec3 n = (std::cos(turn) * n0 + std::sin(turn) * axis.cross(n0)).normalized();
    const double before = v.norm();
    rotate_into_plane(v, n);
    worst_magnitude = std::max(worst_magnitude, std::abs(v.norm() / before - 1.0));
    worst_normal = std::max(worst_normal, std::abs(v.dot(n)) / before);
  }
  EXPECT_LT(worst_magnitude, 1e-15) << "turn " << turn;
  EXPECT_LT(worst_normal, 1e-15) << "turn " << turn;
}

// 1e-9 rad is a typical step; 3e-3 sits just below the series' limit (x ~ turn^2 < 1e-5), 1e-2
// and 0.5 use the square root.
INSTANTIATE_TEST_SUITE_P(Turns, RotateIntoPlane, ::testing::Values(1e-9, 1e-5, 3e-3, 1e-2, 0.5));

TEST(RotateIntoPlaneEdges, ZeroAndNormalVectors) {
  Vec3 zero = Vec3::Zero();
  rotate_into_plane(zero, Vec3::UnitZ());
  EXPECT_EQ(zero, Vec3::Zero());
  Vec3 along = Vec3(0.0, 0.0, 2.0);  // wholly normal to the plane: projected away, no blow-up
  rotate_into_plane(along, Vec3::UnitZ());
  EXPECT_TRUE(along.allFinite());
  EXPECT_LT(along.norm(), 1e-15);
}

}  // namespace
}  // namespace ballast
