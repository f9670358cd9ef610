// Domain::delete_outside: a sphere whose centre leaves the box on a closed axis is deleted at the
// next neighbour rebuild, with every bond to it (not logged as a failure); the others run on as
// before. Without the flag the sphere flies on beyond the box.

#include "engine/system/system.hpp"

#include <gtest/gtest.h>

namespace ballast {
namespace {

constexpr double r = 5e-3;  // m
constexpr double rho = 2500.0;

// A bonded pair flying up at 5 m/s from z = 0.9 in a closed 1 m box, and a third sphere at rest
// in the box's middle; no gravity.
void build(System& sys, bool delete_outside) {
  const MaterialIndex mat = sys.laws.add_material("stone", rho);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.radius_multiplier = 1.0;
  law.kn = 1e9;
  law.ks = 1e9;
  law.tensile_strength = 1e9;
  law.cohesion = 1e9;
  sys.laws.set_bond(mat, mat, law);
  sys.settings.skin = 0.2 * r;
  sys.settings.dt = 1e-6;
  sys.domain.lo = Vec3(0, 0, 0);
  sys.domain.hi = Vec3(1, 1, 1);
  sys.domain.delete_outside = delete_outside;
  const double m = sphere_mass(rho, r);
  sys.particles.add(1, Vec3(0.5, 0.5, 0.9), r, m, mat, 7);
  sys.particles.add(2, Vec3(0.5 + 2 * r, 0.5, 0.9), r, m, mat, 7);
  sys.particles.add(3, Vec3(0.5, 0.5, 0.5), r, m, mat, 8);
  sys.particles.v[0] = Vec3(0, 0, 5.0);
  sys.particles.v[1] = Vec3(0, 0, 5.0);
  sys.bonds.add(1, 2, BondSection::make(r, law.kn, law.ks, law.tensile_strength, law.cohesion, 0.0, 1.0), 7);
  sys.initialize();
}

TEST(DeleteOutside, SpheresLeavingTheBoxAreDeletedWithTheirBonds) {
  System sys;
  build(sys, true);
  sys.run(10000);  // 0.01 s at 5 m/s: 50 mm, still inside
  EXPECT_EQ(sys.particles.n_owned, 3u);
  EXPECT_EQ(sys.lost_spheres(), 0);
  sys.run(30000);  // 0.15 m in all: the pair's centres are at z = 1.05
  ASSERT_EQ(sys.particles.n_owned, 1u);
  EXPECT_EQ(sys.particles.id[0], 3);
  EXPECT_EQ(sys.particles.x[0], Vec3(0.5, 0.5, 0.5));  // untouched
  EXPECT_EQ(sys.lost_spheres(), 2);
  EXPECT_EQ(sys.lost_bonds(), 1);
  EXPECT_EQ(sys.bonds.size(), 0u);
  EXPECT_TRUE(sys.bonds.breaks.empty());  // deleted, not failed
  EXPECT_EQ(sys.stats().spheres, 1);
}

TEST(DeleteOutside, WithoutTheFlagSpheresFlyOnBeyondTheBox) {
  System sys;
  build(sys, false);
  sys.run(40000);
  ASSERT_EQ(sys.particles.n_owned, 3u);
  for (std::size_t i = 0; i < 3; ++i) {  // rebuilds reorder the spheres
    if (sys.particles.id[i] != 3) {
      EXPECT_GT(sys.particles.x[i].z(), 1.04) << "sphere " << sys.particles.id[i];
    }
  }
  EXPECT_EQ(sys.lost_spheres(), 0);
  EXPECT_EQ(sys.bonds.size(), 1u);
  EXPECT_EQ(sys.bonds.intact(), 1u);
}

TEST(DeleteOutside, PeriodicAxesWrapInsteadOfDeleting) {
  System sys;
  sys.domain.periodic = {false, false, true};
  build(sys, true);
  sys.run(40000);
  EXPECT_EQ(sys.particles.n_owned, 3u);
  EXPECT_EQ(sys.lost_spheres(), 0);
}

}  // namespace
}  // namespace ballast
