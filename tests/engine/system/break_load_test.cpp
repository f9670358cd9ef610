// BreakEvent::body_load: the largest normal force another body or a wall presses on a body with,
// at the step one of its bonds breaks. A bonded pair (sphere 1 free, sphere 2 held) is pushed
// sideways by a third sphere of another body, or obliquely by a plane wall, until the bond fails;
// the load the break records must be the contact's kn x overlap at that step, worked out here
// from the positions, and a contact inside the body (stronger than the push) must not count.

#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace ballast {
namespace {

constexpr double r = 5e-3;  // m
constexpr double rho = 2500.0;
constexpr double kn_pair = 1e6;   // N/m
constexpr double kn_wall = 2e6;   // N/m
constexpr double speed = 0.5;     // m/s of the pusher
constexpr double internal = 2e-5;  // m, overlap of the bonded pair: 20 N inside the body

/// From the plate into the spheres: towards the held sphere (+x) and down (-z).
Vec3 plate_normal() { return Vec3(1, 0, -1).normalized(); }

struct Pusher {
  bool wall = false;
};

void build(System& sys, Pusher pusher) {
  const MaterialIndex stone = sys.laws.add_material("stone", rho);
  const MaterialIndex steel = sys.laws.add_material("steel", 7800.0);
  LinearContactLaw pair;
  pair.kn = kn_pair;
  pair.ks = 0.5 * kn_pair;
  pair.same_body = true;  // the bonded pair's own contact carries force, but is not a load
  sys.laws.set_contact(stone, stone, pair);
  LinearContactLaw wall = pair;
  wall.kn = kn_wall;
  sys.laws.set_contact(steel, stone, wall);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.radius_multiplier = 1.0;
  law.kn = 1e10;
  law.ks = 1e10;
  law.tensile_strength = 1e8;  // the 20 N of the overlap stays far below it
  law.cohesion = 1e5;          // shear fails at ~8 N
  sys.laws.set_bond(stone, stone, law);
  sys.settings.skin = 0.2 * r;
  sys.settings.dt = 1e-6;
  sys.domain.lo = Vec3(0, 0, 0);
  sys.domain.hi = Vec3(1, 1, 1);
  const double m = sphere_mass(rho, r);
  const Vec3 a(0.5, 0.5, 0.5);
  sys.particles.add(1, a, r, m, stone, 7);
  sys.particles.add(2, a + Vec3(2 * r - internal, 0, 0), r, m, stone, 7);
  sys.particles.fixity[1] = fix_all;
  if (pusher.wall) {
    // A plate at 45 degrees on the far side from the held sphere, so it touches the free one only.
    sys.walls.emplace_back("plate", steel, WallGeometry::plane(a - (r + 1e-4) * plate_normal(), plate_normal()), 0.0);
    WallDrive d;
    d.kind = WallDrive::Kind::velocity;
    d.velocity = speed * plate_normal();
    sys.walls.back().set_drive(d);
  } else {
    sys.particles.add(3, a + Vec3(0, 0, 2 * r + 1e-4), r, m, stone, 8);
    sys.particles.fixity[2] = fix_all;
    sys.particles.v[2] = Vec3(0, 0, -speed);
  }
  sys.bonds.add(1, 2, BondSection::make(r, law.kn, law.ks, law.tensile_strength, law.cohesion, 0.0, 1.0), 7);
  sys.initialize();
}

/// Steps until the first break; fails the test if none comes in 20,000 steps.
void run_to_first_break(System& sys) {
  for (int n = 0; n < 20000 && sys.bonds.breaks.empty(); ++n) sys.run(1);
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
}

const Vec3& position_of(const System& sys, ParticleId id) {
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == id) return sys.particles.x[i];
  throw std::runtime_error("no sphere " + std::to_string(id));
}

TEST(BreakLoad, IsTheNormalForceOfTheSpherePushingTheBody) {
  System sys;
  build(sys, Pusher{false});
  run_to_first_break(sys);
  const BreakEvent& e = sys.bonds.breaks.front();
  EXPECT_EQ(e.mode, BondFailure::shear);
  EXPECT_EQ(e.body, 7);
  // The positions after the step are the ones this step's forces were computed at.
  const double overlap = 2 * r - (position_of(sys, 3) - position_of(sys, 1)).norm();
  ASSERT_GT(overlap, 0.0);
  const double expected = kn_pair * overlap;  // no dashpot
  EXPECT_GT(expected, 1.0);
  EXPECT_LT(expected, kn_pair * internal) << "the push must stay below the body's own contact for the test to tell them apart";
  EXPECT_NEAR(e.body_load, expected, 1e-9 * expected);
}

TEST(BreakLoad, IsTheNormalForceOfTheWallPushingTheBody) {
  System sys;
  build(sys, Pusher{true});
  run_to_first_break(sys);
  const BreakEvent& e = sys.bonds.breaks.front();
  EXPECT_EQ(e.body, 7);
  const Vec3 plate = Vec3(0.5, 0.5, 0.5) - (r + 1e-4) * plate_normal() + sys.walls.front().displacement();
  const double overlap = r - (position_of(sys, 1) - plate).dot(plate_normal());
  ASSERT_GT(overlap, 0.0);
  const double expected = kn_wall * overlap;
  EXPECT_GT(expected, 1.0);
  EXPECT_NEAR(e.body_load, expected, 1e-9 * expected);
  // The free sphere is the plate's only contact.
  EXPECT_NEAR(-sys.walls.front().force.dot(plate_normal()), expected, 1e-9 * expected);
}

TEST(BreakLoad, IsZeroForABodyNothingTouches) {
  System sys;
  build(sys, Pusher{false});
  // Pull the held sphere away fast: the bond fails in tension before the pusher arrives.
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == 2) sys.particles.v[i] = Vec3(50.0, 0, 0);
  sys.bonds.section.front() = BondSection::make(r, 1e10, 1e10, 1e5, 1e5, 0.0, 1.0);
  run_to_first_break(sys);
  EXPECT_EQ(sys.bonds.breaks.front().mode, BondFailure::tension);
  EXPECT_EQ(sys.bonds.breaks.front().body_load, 0.0);
}

}  // namespace
}  // namespace ballast
