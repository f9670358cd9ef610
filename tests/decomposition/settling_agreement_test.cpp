// A random packing settling under gravity in a box of plane walls: the decomposed run must be
// reproducible bit for bit on the same rank count, and agree with one rank to roundoff.
//
// Why the 1-rank comparison needs a tolerance: on N ranks a sphere next to a boundary receives
// part of its contact forces through reverse communication, added after the forces computed on
// its own rank, so the force sums are associated differently and differ by ~1 ulp. Colliding
// spheres amplify such differences exponentially (a granular gas is chaotic), so the divergence
// must be measured early. Measured max |dx| against one rank (np = 2 / 3 / 4), once the spheres
// hit the floor and each other: 1000 steps ~1e-16 m, 1500 steps ~1e-13 m, 2000 steps 1.3e-11 /
// 1.3e-10 / 1.8e-11 m, 2500 steps ~2e-7 m, 3000 steps ~5e-5 m (contacts then differ): growth by
// ~1e5 per 1000 steps. At 2000 steps (0.1 s, 1600 contacts) the bound 1e-6 * diameter (1.2e-8 m)
// leaves a factor ~100 and still fails for a real error (a missed or doubled contact force moves
// a sphere by ~1e-6 m within a few steps). The sphere count and IDs are compared exactly.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"
#include "tests/decomposition/open_box.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace ballast::mpi {
namespace {

using testing::world_rank;
using testing::world_size;

using testing::gather_owned;
using testing::SphereSample;

constexpr std::int64_t sphere_count = 1500;
constexpr double r_min = 0.004, r_max = 0.006;  // m
constexpr double dt = 5e-5;                     // s, ~0.2 of the critical step
constexpr std::int64_t compare_steps = 2000;
constexpr std::int64_t settle_steps = 2000;
constexpr double position_tolerance = 1e-6 * 2.0 * r_max;

spec::Scenario scenario(bool overlapping = false) {
  testing::OpenBox box;
  box.seed = 42;
  box.hi = Vec3(0.2, 0.1, 0.14);
  box.r_min = r_min;
  box.r_max = r_max;
  box.count = sphere_count;
  box.overlapping = overlapping;
  box.kn = 1e4;
  box.ks = 5e3;
  box.damping_normal = 0.3;
  return testing::open_box_scenario(box);
}

/// Runs the packing and returns the owned spheres of all ranks after `steps`, by ID.
std::vector<SphereSample> settle(MPI_Comm comm, std::int64_t steps, SystemStats* stats = nullptr) {
  MpiHalo halo(comm);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = dt;
  sys.initialize();
  sys.run(steps);
  if (stats) *stats = sys.stats();
  return gather_owned(sys.particles, comm);
}

bool ids_are_one_to_n(const std::vector<SphereSample>& s) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k].id != static_cast<ParticleId>(k + 1)) return false;
  return static_cast<std::int64_t>(s.size()) == sphere_count;
}


TEST(SettlingAgreement, RerunOnTheSameRanksIsBitIdentical) {
  SystemStats first_stats, second_stats;
  const auto first = settle(MPI_COMM_WORLD, settle_steps, &first_stats);
  const auto second = settle(MPI_COMM_WORLD, settle_steps, &second_stats);
  ASSERT_ALL_RANKS(ids_are_one_to_n(first));
  ASSERT_ALL_RANKS(ids_are_one_to_n(second));
  std::size_t differing = 0;
  for (std::size_t k = 0; k < first.size(); ++k)
    if (std::memcmp(first[k].x, second[k].x, sizeof first[k].x) != 0 ||
        std::memcmp(first[k].v, second[k].v, sizeof first[k].v) != 0)
      ++differing;
  EXPECT_ALL_RANKS(differing == 0);
  EXPECT_ALL_RANKS(first_stats.contacts == second_stats.contacts);
  // It did settle: most spheres rest on others (a packing, not a gas) and nothing left the box.
  EXPECT_ALL_RANKS(first_stats.spheres == sphere_count);
  EXPECT_ALL_RANKS(first_stats.contacts + first_stats.wall_contacts > sphere_count);
  double z_min = 1.0;
  for (const auto& s : first) z_min = std::min(z_min, s.x[2]);
  EXPECT_ALL_RANKS(z_min > 0.0);
  if (world_rank() == 0)
    std::printf("[settle] np=%d rerun after %lld steps: %zu of %zu spheres differ (tol: 0, bitwise); "
                "contacts %lld, wall contacts %lld\n",
                world_size(), static_cast<long long>(settle_steps), differing, first.size(),
                static_cast<long long>(first_stats.contacts), static_cast<long long>(first_stats.wall_contacts));
}

TEST(SettlingAgreement, OneRankAndManyRanksAgreeToRoundoff) {
  SystemStats one_stats, many_stats;
  // Every rank runs the 1-rank reference itself: nothing to broadcast.
  const auto one = settle(MPI_COMM_SELF, compare_steps, &one_stats);
  const auto many = settle(MPI_COMM_WORLD, compare_steps, &many_stats);
  ASSERT_ALL_RANKS(ids_are_one_to_n(one));
  ASSERT_ALL_RANKS(ids_are_one_to_n(many));
  const double worst = testing::max_position_difference(one, many);
  EXPECT_ALL_RANKS(worst < position_tolerance);
  EXPECT_ALL_RANKS(many_stats.spheres == one_stats.spheres);
  // The spheres were moving and colliding by then, so the agreement is not trivial.
  EXPECT_ALL_RANKS(one_stats.contacts + one_stats.wall_contacts > 100);
  if (world_rank() == 0)
    std::printf("[settle] np=%d vs 1 rank after %lld steps: max |dx| = %.3e m (tol %.1e m = 1e-6 d); "
                "contacts %lld / %lld, wall contacts %lld / %lld\n",
                world_size(), static_cast<long long>(compare_steps), worst, position_tolerance,
                static_cast<long long>(many_stats.contacts), static_cast<long long>(one_stats.contacts),
                static_cast<long long>(many_stats.wall_contacts), static_cast<long long>(one_stats.wall_contacts));
}

/// Inertial mass and moment of every sphere after density scaling, by ID.
struct ScaledMass {
  ParticleId id = 0;
  double mass = 0.0, inertia = 0.0;
  double physical_mass = 0.0;
};

std::vector<ScaledMass> scaled_masses(MPI_Comm comm) {
  MpiHalo halo(comm);
  System sys;
  build_system(scenario(true), sys);
  sys.set_halo(&halo);
  sys.prepare();
  // A target step 10x the physical critical one: most spheres with contacts get heavier.
  sys.scale_inertia_for_step(10.0 * sys.critical_timestep(), 0.8);
  std::vector<ScaledMass> local;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    local.push_back(ScaledMass{sys.particles.id[i], 1.0 / sys.particles.inv_mass[i], 1.0 / sys.particles.inv_inertia[i],
                               sys.particles.mass[i]});
  auto all = testing::allgather(std::span<const ScaledMass>(local), comm);
  std::sort(all.begin(), all.end(), [](const ScaledMass& a, const ScaledMass& b) { return a.id < b.id; });
  return all;
}

// Density scaling sizes each sphere's inertia from the stiffness of all its contacts and bonds.
// A contact with a lower-ID partner on another rank is evaluated there, so its stiffness must be
// reverse-communicated like a force; otherwise spheres next to a rank boundary come out lighter
// than on one rank (they did, before System::sphere_stiffness reverse-summed its ghost entries:
// by up to 67 % at 2 and 3 ranks). The stiffness sums now differ only in order: 1e-12 relative.
TEST(SettlingAgreement, DensityScalingDoesNotDependOnTheDecomposition) {
  const auto one = scaled_masses(MPI_COMM_SELF);
  const auto many = scaled_masses(MPI_COMM_WORLD);
  ASSERT_ALL_RANKS(one.size() == static_cast<std::size_t>(sphere_count) && many.size() == one.size());
  double worst = 0.0;
  std::size_t scaled = 0;
  bool ids_match = true;
  for (std::size_t k = 0; k < one.size(); ++k) {
    ids_match = ids_match && one[k].id == many[k].id;
    worst = std::max(worst, std::abs(many[k].mass / one[k].mass - 1.0));
    worst = std::max(worst, std::abs(many[k].inertia / one[k].inertia - 1.0));
    if (one[k].mass > 1.5 * one[k].physical_mass) ++scaled;
  }
  EXPECT_ALL_RANKS(scaled > static_cast<std::size_t>(sphere_count) / 2);  // the scaling did act
  EXPECT_ALL_RANKS(ids_match);
  EXPECT_ALL_RANKS(worst <= 1e-12);
  if (world_rank() == 0)
    std::printf("[settle] np=%d density scaling vs 1 rank: max relative difference of inertial mass and "
                "inertia %.3e (tol 1e-12), %zu of %zu spheres scaled\n",
                world_size(), worst, scaled, one.size());
}

}  // namespace
}  // namespace ballast::mpi
