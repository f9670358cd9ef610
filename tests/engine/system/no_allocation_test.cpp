// The time step allocates nothing once its arrays have grown: a flowing periodic packing with
// walls and bonds runs through neighbour rebuilds while a counting operator new watches.
#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> allocations{0};
}  // namespace

// Counting replacements of the global allocation functions for this test binary.
void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ballast {
namespace {

TEST(TimeStep, AllocatesNothingOnceWarm) {
  System sys;
  const MaterialIndex rock = sys.laws.add_material("rock", 2500.0);
  LinearContactLaw law;
  law.kn = 1e5;
  law.ks = 5e4;
  law.mu = 0.5;
  law.beta_n = 0.2;
  sys.laws.set_contact(rock, rock, law);
  ParallelBondLaw bond;
  bond.gap = 1.2e-3;  // the lattice leaves 1 mm between neighbours
  bond.kn = 1e9;
  bond.ks = 1e9;
  bond.tensile_strength = 1e5;
  bond.cohesion = 1e5;
  bond.same_body_only = true;
  sys.laws.set_bond(rock, rock, bond);
  // Spheres on a slightly jittered lattice in a periodic x-y box, the lower half bonded in pairs
  // of bodies, falling onto a floor under a tilted gravity so they keep flowing.
  const double r = 0.005;
  ParticleId id = 1;
  for (int z = 0; z < 8; ++z)
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        const Vec3 at(0.011 * x + 0.0055 + 1e-4 * (y % 3), 0.011 * y + 0.0055, 0.011 * z + 0.006);
        const BodyId body = z < 4 ? (z * 64 + y * 8 + x) / 2 : -1;
        sys.particles.add(id++, at, r, sphere_mass(2500.0, r), rock, body);
      }
  sys.domain.lo = Vec3(0, 0, 0);
  sys.domain.hi = Vec3(0.088, 0.088, 0.2);
  sys.domain.periodic = {true, true, false};
  sys.walls.emplace_back("floor", rock, WallGeometry::plane(Vec3::Zero(), Vec3::UnitZ()), 0.0);
  sys.settings.gravity = Vec3(3.0, 0.0, -9.81);
  sys.settings.skin = 0.001;
  sys.settings.dt = 2e-5;
  sys.settings.local_damping = 0.1;
  sys.initialize();
  ASSERT_GT(sys.install_bonds(), 0);
  sys.run(3000);  // warm: the arrays reach their working size
  const std::int64_t rebuilds = sys.rebuild_count();
  const long before = allocations.load();
  ASSERT_GT(before, 0) << "the counting operator new is not in use";
  sys.run(2000);
  const long during = allocations.load() - before;
  EXPECT_GT(sys.rebuild_count(), rebuilds) << "the measured steps should include neighbour rebuilds";
  EXPECT_EQ(during, 0) << "allocations in 2,000 warm steps";
}

}  // namespace
}  // namespace ballast
