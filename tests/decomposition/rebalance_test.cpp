// Load balancing: spheres spread over a tall column fall into a pile at its bottom, so the
// partition built at the start (on the spread spheres) leaves the upper ranks idle. With
// rebalancing on, the halo must repartition and end balanced to its threshold; with it off
// (threshold infinite, so the balance is still measured), the imbalance must stay large.
//
// The column is narrow (4 x 4 coarse cells of 8.7 mm across) and tall, so whole cell layers can
// balance it: by the end the spheres fill the lowest ~0.5 m (mean height 0.45 m -> 0.24 m at
// 2 ranks), ~25 layers per rank at 2 ranks and ~16 at 4, so a layer is a few % of a rank's work,
// below the 10 % threshold. The sphere count grows with the rank count to keep that true.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"
#include "tests/decomposition/open_box.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

namespace ballast::mpi {
namespace {

using testing::world_size;

constexpr double r_min = 0.003, r_max = 0.004;  // m
constexpr double width = 0.04;                  // m, column cross-section width x width
constexpr double height = 0.9;                  // m, the spheres start spread over all of it
constexpr double dt = 2e-5;                     // s, ~0.2 of the critical step
constexpr std::int64_t steps = 8000;            // 0.16 s: the top spheres have fallen ~0.26 m
constexpr double threshold = 1.1;


spec::Scenario scenario(std::int64_t count) {
  testing::OpenBox box;
  box.seed = 7;
  box.hi = Vec3(width, width, height);
  box.r_min = r_min;
  box.r_max = r_max;
  box.count = count;
  box.kn = 5e4;
  box.ks = 2.5e4;
  box.damping_normal = 0.5;
  box.gravity = 20.0;
  return testing::open_box_scenario(box);
}

struct Outcome {
  HaloStats halo;
  double count_imbalance = 1.0;  ///< max / mean owned spheres per rank, measured by the test
  /// max / mean of (owned spheres + their listed pairs) per rank at the end, measured by the test
  /// from the neighbour list (the halo's work measure, which also counts bonds: none here)
  double work_imbalance = 1.0;
  std::int64_t spheres = 0;
  bool ids_unique = false;
  double start_height = 0.0;  ///< mean sphere height at the start, m
  double mean_height = 0.0;   ///< at the end, m
};

double mean_height(const std::vector<testing::SphereSample>& all) {
  double sum = 0.0;
  for (const auto& s : all) sum += s.x[2];
  return all.empty() ? 0.0 : sum / static_cast<double>(all.size());
}

Outcome run(PartitionMethod method, bool rebalance, std::int64_t count) {
  DecompositionSettings settings;
  settings.method = method;
  settings.rebalance_every = 5;
  settings.rebalance_threshold = rebalance ? threshold : std::numeric_limits<double>::infinity();
  MpiHalo halo(MPI_COMM_WORLD, settings);
  System sys;
  build_system(scenario(count), sys);
  sys.set_halo(&halo);
  sys.settings.dt = dt;
  sys.initialize();
  Outcome out;
  out.start_height = mean_height(testing::gather_owned(sys.particles, MPI_COMM_WORLD));
  sys.run(steps);
  out.halo = halo.stats();
  out.spheres = sys.stats().spheres;
  const auto all = testing::gather_owned(sys.particles, MPI_COMM_WORLD);
  out.ids_unique = static_cast<std::int64_t>(all.size()) == count;
  for (std::size_t k = 0; k < all.size(); ++k) out.ids_unique = out.ids_unique && all[k].id == static_cast<ParticleId>(k + 1);
  out.mean_height = mean_height(all);
  const double mine = static_cast<double>(sys.particles.n_owned);
  const double most = sys.reducer().max(mine);
  out.count_imbalance = most / (static_cast<double>(count) / world_size());
  const double work = mine + static_cast<double>(sys.neighbors().pair_count());
  out.work_imbalance = sys.reducer().max(work) / (sys.reducer().sum(work) / world_size());
  return out;
}

void check_method(PartitionMethod method, const char* name) {
  const int ranks = world_size();
  const std::int64_t count = 600 * std::max(ranks, 2);
  const Outcome on = run(method, true, count);
  const Outcome off = run(method, false, count);
  for (const Outcome* o : {&on, &off}) {
    EXPECT_ALL_RANKS(o->spheres == count);
    EXPECT_ALL_RANKS(o->ids_unique);
  }
  // The spheres did fall: their mean height (half the column at the start) dropped by a fifth
  // at least (the pile is deeper at more ranks, since the count grows with them).
  EXPECT_ALL_RANKS(on.mean_height < 0.8 * on.start_height);
  if (ranks >= 2) {
    EXPECT_ALL_RANKS(on.halo.repartitions >= 1);
    EXPECT_ALL_RANKS(on.halo.imbalance <= threshold);
    // Measured independently at the very end: the spheres have moved for up to 5 exchanges
    // (~25 steps) since the last balance check, hence 0.02 of slack.
    EXPECT_ALL_RANKS(on.work_imbalance <= threshold + 0.02);
    EXPECT_ALL_RANKS(off.halo.repartitions == 0);
    EXPECT_ALL_RANKS(off.halo.imbalance > threshold);
    EXPECT_ALL_RANKS(off.halo.imbalance > on.halo.imbalance);
  } else {
    EXPECT_ALL_RANKS(on.halo.imbalance == 1.0);  // one rank is always balanced
  }
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
    std::printf("[rebalance] np=%d %s, %lld spheres: on: %lld repartitions, imbalance %.3f (tol <= %.2f), "
                "end work imbalance %.3f (tol <= %.2f), owned-count imbalance %.3f; off: imbalance %.3f, end work %.3f, owned-count %.3f; mean height %.3f -> %.3f m\n",
                ranks, name, static_cast<long long>(count), static_cast<long long>(on.halo.repartitions),
                on.halo.imbalance, threshold, on.work_imbalance, threshold + 0.02, on.count_imbalance, off.halo.imbalance, off.work_imbalance, off.count_imbalance, on.start_height,
                on.mean_height);
}

TEST(Rebalance, BisectionFollowsThePileToTheBottom) { check_method(PartitionMethod::bisection, "bisection"); }

TEST(Rebalance, MetisFollowsThePileToTheBottom) { check_method(PartitionMethod::metis, "metis"); }

}  // namespace
}  // namespace ballast::mpi
