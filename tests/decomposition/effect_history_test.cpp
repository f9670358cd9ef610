// Effect history (rolling and twisting moments, the Mindlin contact radius) travels with its
// contact: a settling packing with Hertz-Mindlin contacts and rolling resistance must agree
// between one rank and many to roundoff, as the plain packing does (settling_agreement_test.cpp,
// whose tolerance argument applies unchanged). The many-rank run uses twice the Verlet skin, so
// the two runs rebuild their lists at different steps: a history slot lost on migration or on a
// rebuild resets a rolling moment of up to mu_r Rbar F_n at different times in the two runs,
// which moves spheres by far more than the tolerance (checked by dropping the restore: 8e-3 m).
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

constexpr std::int64_t sphere_count = 800;
constexpr double r_min = 0.004, r_max = 0.006;  // m
constexpr double dt = 2e-5;                     // s
constexpr std::int64_t steps = 3000;
constexpr double position_tolerance = 1e-6 * 2.0 * r_max;

spec::Scenario scenario() {
  testing::OpenBox box;
  box.seed = 7;
  box.hi = Vec3(0.12, 0.08, 0.14);
  box.r_min = r_min;
  box.r_max = r_max;
  box.count = sphere_count;
  box.kn = 1e4;
  box.gravity = 100.0;  // m/s^2: the spheres land and pile within the run
  box.ks = 5e3;
  spec::Scenario sc = testing::open_box_scenario(box);
  for (spec::Contact& c : sc.contacts) {
    c.kn.reset();
    c.ks.reset();
    c.model = spec::Contact::Model::hertz_mindlin;
    c.youngs_modulus = {1e7, c.material_b == "steel" ? 2e8 : 1e7};
    c.poisson = {0.25, 0.3};
    c.hertz_damping = spec::Contact::HertzDamping::restitution;
    c.restitution = 0.5;
    c.rolling_friction = 0.2;
    c.twisting_friction = 0.1;
  }
  return sc;
}

struct Result {
  std::vector<testing::SphereSample> spheres;
  std::int64_t rebuilds = 0;
  std::int64_t rolling_pairs = 0;  ///< pairs with a nonzero rolling moment at the end (all ranks)
  std::int64_t contacts = 0;
};

Result settle(MPI_Comm comm, double skin_factor) {
  MpiHalo halo(comm);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = dt;
  sys.settings.skin *= skin_factor;
  sys.initialize();
  sys.run(steps);
  Result out;
  out.spheres = testing::gather_owned(sys.particles, comm);
  out.rebuilds = sys.rebuild_count();
  std::int64_t rolling = 0;
  for (std::size_t k = 0; k < sys.neighbors().pair_count(); ++k) {
    const double* h = sys.pair_effect_history(k);
    if (h != nullptr && (h[ContactEffects::slot_roll] != 0.0 || h[ContactEffects::slot_roll + 1] != 0.0)) ++rolling;
  }
  out.rolling_pairs = sys.reducer().sum(rolling);
  out.contacts = sys.stats().contacts;
  return out;
}

TEST(EffectHistory, RollingHistoryMigratesAndSurvivesRebuilds) {
  const Result one = settle(MPI_COMM_SELF, 1.0);
  const Result many = settle(MPI_COMM_WORLD, 2.0);
  ASSERT_ALL_RANKS(one.spheres.size() == static_cast<std::size_t>(sphere_count));
  ASSERT_ALL_RANKS(many.spheres.size() == one.spheres.size());
  const double worst = testing::max_position_difference(one.spheres, many.spheres);
  // Sanity: the effect acted on many contacts, and the lists were rebuilt many times.
  EXPECT_ALL_RANKS(one.rolling_pairs > sphere_count / 4);
  EXPECT_ALL_RANKS(one.rebuilds > 10 && many.rebuilds != one.rebuilds);
  EXPECT_ALL_RANKS(worst < position_tolerance);
  if (world_rank() == 0)
    std::printf("[effect history] np=%d vs 1 rank after %lld steps: max |dx| = %.3e m (tol %.1e m); "
                "%lld / %lld rebuilds, %lld contacts, %lld with a rolling moment\n",
                world_size(), static_cast<long long>(steps), worst, position_tolerance,
                static_cast<long long>(many.rebuilds), static_cast<long long>(one.rebuilds), static_cast<long long>(many.contacts),
                static_cast<long long>(many.rolling_pairs));
}

}  // namespace
}  // namespace ballast::mpi
