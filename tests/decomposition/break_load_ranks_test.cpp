// BreakEvent::body_load across ranks: a sphere owned by one rank pushes a bonded pair owned by
// the other until the bond fails in shear. The rank that logs the break never evaluates the
// pushing contact, so the load must come from the other rank; the decomposed run must log the
// same break at the same step with the same load as a one-rank reference, with and without a
// wall in the model (the break count then travels with the wall reduction, or in its own).
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ballast::mpi {
namespace {

constexpr double radius = 0.005;  // m
constexpr double kn = 1e6;        // N/m
constexpr double x_pair = 0.7;    // m, the pair's free sphere

spec::Scenario scenario() {
  spec::Scenario sc;
  sc.materials = {spec::Material{"rock", 2600.0}};
  spec::Contact c;
  c.material_a = c.material_b = "rock";
  c.kn = kn;
  c.ks = 0.5 * kn;
  sc.contacts = {c};
  spec::Bond b;
  b.material_a = b.material_b = "rock";
  b.gap = 1e-6;
  b.kn = 1e10;
  b.ks = 1e10;
  b.tensile_strength = 1e8;
  b.cohesion = 1e5;  // shear fails at ~8 N
  b.same_body_only = true;
  sc.bonds = {b};
  std::vector<spec::ExplicitSphere> spheres;
  auto add = [&](const Vec3& at, BodyId body, std::uint8_t fixity, const Vec3& v) {
    spec::ExplicitSphere e;
    e.position = at;
    e.radius = radius;
    e.body = body;
    e.fixity = fixity;
    e.velocity = v;
    spheres.push_back(e);
  };
  // 21 loose spheres on the left and 20 on the right, apart from each other, put the count
  // bisection's cut between the pusher (22nd from the left) and the pair.
  for (int i = 0; i < 21; ++i) add(Vec3(0.02 + 0.03 * i, 0.5, 0.5), -1, 0, Vec3::Zero());
  for (int i = 0; i < 20; ++i) add(Vec3(0.78 + 0.03 * i, 0.5, 0.5), -1, 0, Vec3::Zero());
  add(Vec3(x_pair - 2 * radius - 1e-4, 0.5, 0.5), 2, fix_all, Vec3(0.5, 0, 0));  // id 42: the pusher
  add(Vec3(x_pair, 0.5, 0.5), 1, 0, Vec3::Zero());                               // id 43: free
  add(Vec3(x_pair, 0.5 + 2 * radius, 0.5), 1, fix_all, Vec3::Zero());            // id 44: held
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = spec::ExplicitSource{spheres};
  sc.particles = {src};
  sc.domain_lo = Vec3(0.0, 0.0, 0.0);
  sc.domain_hi = Vec3(1.4, 1.0, 1.0);
  sc.skin = 0.2 * radius;
  return sc;
}

struct Logged {
  std::int64_t step = 0;
  ParticleId a = 0, b = 0;
  double load = 0.0;
};

struct Outcome {
  std::vector<Logged> breaks;
  bool pusher_and_pair_apart = false;  ///< the pusher and the free sphere on different ranks
};

Outcome run(MPI_Comm comm, bool with_wall) {
  DecompositionSettings settings;
  settings.method = PartitionMethod::bisection;
  MpiHalo halo(comm, settings);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = 1e-6;
  if (with_wall) sys.walls.emplace_back("far", 0, WallGeometry::plane(Vec3(0, 0, 0.05), Vec3::UnitZ()), 0.0);
  EXPECT_EQ(sys.install_bonds(), 1);
  sys.initialize();
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  double owner[2] = {-1.0, -1.0};  // ranks of spheres 42 and 43
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
    if (sys.particles.id[i] == 42) owner[0] = rank;
    if (sys.particles.id[i] == 43) owner[1] = rank;
  }
  sys.reducer().max(std::span<double>(owner, 2));
  Outcome out;
  out.pusher_and_pair_apart = owner[0] != owner[1];
  for (int n = 0; n < 200; ++n) sys.run(100);  // 20 mm of push: the bond goes well before
  std::vector<Logged> local;
  for (const BreakEvent& e : sys.bonds.breaks) local.push_back(Logged{e.step, e.a, e.b, e.body_load});
  out.breaks = testing::allgather(std::span<const Logged>(local), comm);
  return out;
}

void check(bool with_wall) {
  const Outcome ref = run(MPI_COMM_SELF, with_wall);
  const Outcome par = run(MPI_COMM_WORLD, with_wall);
  ASSERT_ALL_RANKS(ref.breaks.size() == 1);
  const Logged& r = ref.breaks.front();
  EXPECT_ALL_RANKS(r.a == 43 && r.b == 44);
  EXPECT_ALL_RANKS(r.load > 1.0 && r.load < 50.0);  // the push at a shear failure of ~8 N
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size >= 2) {
    EXPECT_ALL_RANKS(par.pusher_and_pair_apart);
  }
  ASSERT_ALL_RANKS(par.breaks.size() == 1);
  const Logged& p = par.breaks.front();
  EXPECT_ALL_RANKS(p.step == r.step);
  // Forces differ only in summation order across ranks.
  EXPECT_ALL_RANKS(std::abs(p.load - r.load) <= 1e-9 * r.load);
}

TEST(BreakLoadRanks, TheLoadOfAPushFromAnotherRankIsRecordedWithAWall) { check(true); }

TEST(BreakLoadRanks, TheLoadOfAPushFromAnotherRankIsRecordedWithoutWalls) { check(false); }

}  // namespace
}  // namespace ballast::mpi
