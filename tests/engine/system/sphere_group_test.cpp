// Sphere groups: selection by box, prescribed motion that is followed exactly, the reaction force
// of a bonded chain against the closed form of springs in series, rotation held for all spheres,
// and removal of spheres.

#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

constexpr double r = 1e-3;          // m
constexpr double rho = 950.0;       // kg/m^3
constexpr double kbar = 2.5e10;     // Pa/m, bond normal and shear stiffness per area
constexpr int n_chain = 8;          // spheres in the chain, n - 1 bonds in series

// A straight chain of touching spheres along x, bonded, without contact law (only bonds act).
void build_chain(System& sys, int n) {
  const MaterialIndex mat = sys.laws.add_material("hdpe", rho);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = kbar;
  law.ks = kbar;
  law.tensile_strength = 1e12;
  law.cohesion = 1e12;
  law.same_body_only = false;
  sys.laws.set_bond(mat, mat, law);
  sys.settings.skin = 0.2 * r;
  sys.domain.lo = Vec3(-0.01, -0.01, -0.01);
  sys.domain.hi = Vec3(0.05, 0.01, 0.01);
  const double m = sphere_mass(rho, r);
  for (int k = 0; k < n; ++k) sys.particles.add(k, Vec3(2.0 * r * k, 0.0, 0.0), r, m, mat);
  // dt well below the critical step sqrt(m / (kbar A)) of one bond.
  sys.settings.dt = 0.1 * std::sqrt(m / (kbar * pi * r * r));
  sys.prepare();
  ASSERT_EQ(sys.install_bonds(), n - 1);
}

TEST(SphereGroup, SelectsByBoxAndRedefines) {
  System sys;
  build_chain(sys, n_chain);
  EXPECT_EQ(sys.define_group("left", Vec3(-1, -1, -1), Vec3(2.5 * r, 1, 1)), 2);  // centres 0 and 2r
  EXPECT_EQ(sys.define_group("right", Vec3(13.5 * r, -1, -1), Vec3(1, 1, 1)), 1);
  ASSERT_NE(sys.find_group("left"), nullptr);
  EXPECT_EQ(sys.find_group("nothing"), nullptr);
  EXPECT_EQ(sys.find_group("right")->bit, 1u);
  // Redefining keeps the bit and reselects.
  EXPECT_EQ(sys.define_group("left", Vec3(-1, -1, -1), Vec3(0.5 * r, 1, 1)), 1);
  EXPECT_EQ(sys.find_group("left")->bit, 0u);
  EXPECT_EQ(sys.particles.group[1] & 1u, 0u);
  EXPECT_THROW(sys.set_group_motion("nothing", fix_all, Vec3::Zero()), std::invalid_argument);
  for (int k = 2; k < 32; ++k) sys.define_group(std::string(1, static_cast<char>('a' + k)) + "_group", Vec3::Zero(), Vec3::Ones());
  EXPECT_THROW(sys.define_group("one_too_many", Vec3::Zero(), Vec3::Ones()), std::invalid_argument);
}

TEST(SphereGroup, MovesExactlyAtItsVelocity) {
  System sys;
  build_chain(sys, n_chain);
  sys.define_group("grip", Vec3(-1, -1, -1), Vec3(0.5 * r, 1, 1));
  sys.define_group("load", Vec3((2 * n_chain - 2.5) * r, -1, -1), Vec3(1, 1, 1));
  const Vec3 v(0.013, -0.002, 0.001);
  sys.set_group_motion("grip", fix_all, Vec3::Zero());
  sys.set_group_motion("load", fix_all, v);
  const Vec3 x0 = sys.particles.x[n_chain - 1];
  sys.initialize();
  const int steps = 500;
  sys.run(steps);
  std::size_t load = 0, grip = 0;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
    if (sys.particles.id[i] == n_chain - 1) load = i;
    if (sys.particles.id[i] == 0) grip = i;
  }
  const Vec3 expect = steps * sys.settings.dt * v;
  // Exact up to the rounding of x += v dt over the steps (a few ulps of |x| per step).
  EXPECT_NEAR((sys.particles.x[load] - x0 - expect).norm(), 0.0, steps * 4e-16 * x0.norm());
  EXPECT_NEAR((sys.find_group("load")->displacement - expect).norm(), 0.0, 1e-12 * expect.norm());
  EXPECT_EQ(sys.particles.x[grip], Vec3::Zero());
  EXPECT_EQ(sys.find_group("grip")->displacement, Vec3::Zero());
  // The free spheres between did move (the chain stretches).
  EXPECT_GT(sys.particles.x[load].x() - 2.0 * r * (n_chain - 1), 0.0);
}

// Springs in series: a chain of n - 1 bonds of stiffness k = kbar A, stretched by d and held until
// it is at rest, pulls the load group back with F = k d / (n - 1) and the grip forward as much.
TEST(SphereGroup, ReactionOfAPulledChainIsSpringsInSeries) {
  System sys;
  build_chain(sys, n_chain);
  sys.settings.local_damping = 0.7;
  sys.fix_rotation_of_all();
  sys.define_group("grip", Vec3(-1, -1, -1), Vec3(0.5 * r, 1, 1));
  sys.define_group("load", Vec3((2 * n_chain - 2.5) * r, -1, -1), Vec3(1, 1, 1));
  sys.set_group_motion("grip", fix_all, Vec3::Zero());
  sys.set_group_motion("load", fix_all, Vec3(0.01, 0.0, 0.0));
  sys.initialize();
  sys.run(2000);
  sys.set_group_motion("load", fix_all, Vec3::Zero());
  sys.run(20000);  // relax to rest
  const double d = sys.find_group("load")->displacement.x();
  ASSERT_GT(d, 0.0);
  const double k = kbar * pi * r * r;
  const double expect = k * d / (n_chain - 1);
  EXPECT_NEAR(sys.find_group("load")->force.x(), -expect, 1e-6 * expect);
  EXPECT_NEAR(sys.find_group("grip")->force.x(), expect, 1e-6 * expect);
  EXPECT_NEAR(sys.find_group("load")->force.y(), 0.0, 1e-9 * expect);
  // Rotation stayed held on every sphere.
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) EXPECT_EQ(sys.particles.w[i], Vec3::Zero());
}

// A transverse pull bends nothing when rotation is held: the shear springs of the chain are in
// series too, F_y = kbar_s A d_y / (n - 1) (small offset, so the geometry stays linear).
TEST(SphereGroup, TransverseReactionWithRotationHeld) {
  System sys;
  build_chain(sys, 2);
  sys.fix_rotation_of_all();
  sys.define_group("grip", Vec3(-1, -1, -1), Vec3(0.5 * r, 1, 1));
  sys.define_group("load", Vec3(1.5 * r, -1, -1), Vec3(1, 1, 1));
  sys.set_group_motion("grip", fix_all, Vec3::Zero());
  sys.set_group_motion("load", fix_all, Vec3(0.0, 1e-3, 0.0));
  sys.initialize();
  sys.run(100);
  const double dy = sys.find_group("load")->displacement.y();
  const double expect = kbar * pi * r * r * dy;
  EXPECT_NEAR(sys.find_group("load")->force.y(), -expect, 1e-3 * expect);
}

TEST(SphereGroup, RemovesSpheresOutsideAndKeepsTheRest) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("hdpe", rho);
  LinearContactLaw law;
  law.kn = 1e3;
  law.ks = 1e3;
  sys.laws.set_contact(mat, mat, law);
  sys.settings.skin = 0.2 * r;
  sys.settings.dt = 1e-5;
  sys.domain.lo = Vec3(-0.01, -0.01, -0.01);
  sys.domain.hi = Vec3(0.05, 0.01, 0.01);
  for (int k = 0; k < 10; ++k) sys.particles.add(100 + k, Vec3(1.9 * r * k, 0, 0), r, sphere_mass(rho, r), mat);
  sys.initialize();
  sys.run(3);
  const std::int64_t removed = sys.remove_spheres([](const Vec3& x) { return x.x() > 0.0105; });
  EXPECT_EQ(removed, 4);  // centres 0.0114, 0.0133, 0.0152, 0.0171
  ASSERT_EQ(sys.particles.n_owned, 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_LT(sys.particles.x[i].x(), 0.0105);
  sys.run(3);  // and the model steps on
  EXPECT_EQ(sys.stats().spheres, 6);
}

}  // namespace
}  // namespace ballast
