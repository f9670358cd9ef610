// Spheres added by a stage (`add_particles`) on N ranks: every rank generates the same spheres from
// the gathered spheres in place, rank 0 appends them and the rebuild sends each to its owner. What
// was added must be identical, ID for ID and bit for bit, to a 1-rank run, with no sphere lost or
// owned twice; the run then goes on to agree with 1 rank to roundoff.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace ballast::mpi {
namespace {

using testing::world_rank;
using testing::world_size;

const std::string templates = std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/";

/// 300 falling spheres in an open box; the second stage adds 150 pebbles and 3 clusters around them.
spec::Scenario scenario() {
  const std::string text =
      "name: staged_mpi\n"
      "seed: 11\n"
      "domain: {lo: [0, 0, 0], hi: [0.2, 0.1, 0.14]}\n"
      "gravity: [0, 0, -9.81]\n"
      "timestep: {safety: 0.3}\n"
      "materials: [{name: rock, density: 2600}, {name: steel, density: 0}]\n"
      "contacts:\n"
      "  - {materials: [rock, rock], kn: 1.0e4, friction: 0.5, damping_normal: 0.3, same_body: false}\n"
      "  - {materials: [rock, steel], kn: 1.0e4, friction: 0.5, damping_normal: 0.3}\n"
      "bonds: [{materials: [rock, rock], gap: 2.0e-8, kn: 1.0e9, tensile_strength: 1.0e7, cohesion: 1.0e7}]\n"
      "particles:\n"
      "  - {type: random, material: rock, lo: [0, 0, 0], hi: [0.2, 0.1, 0.07], radius_min: 0.004,\n"
      "     radius_max: 0.006, count: 300}\n"
      "walls:\n"
      "  - {name: floor, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"
      "  - {name: x0, material: steel, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}\n"
      "  - {name: x1, material: steel, type: plane, point: [0.2, 0.1, 0.14], normal: [-1, 0, 0]}\n"
      "  - {name: y0, material: steel, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}\n"
      "  - {name: y1, material: steel, type: plane, point: [0.2, 0.1, 0.14], normal: [0, -1, 0]}\n"
      "stages:\n"
      "  - {name: fall, steps: 20}\n"
      "  - name: add\n"
      "    steps: 30\n"
      "    install_bonds: true\n"
      "    add_particles:\n"
      "      - {type: random, material: rock, lo: [0, 0, 0], hi: [0.2, 0.1, 0.14], radius_min: 0.003,\n"
      "         radius_max: 0.005, count: 150}\n"
      "      - {type: clusters, material: rock, templates: [" + templates + "template_2.csv],\n"
      "         psd: [{size: 0.025, passing: 0}, {size: 0.03, passing: 100}], lo: [0, 0, 0.07],\n"
      "         hi: [0.2, 0.1, 0.14], count: 3}\n";
  return io::parse_scenario(text, "staged_mpi.yaml");
}

/// A sphere as the comparison sees it (plain numbers, trivially copyable).
struct Added {
  ParticleId id = 0;
  double x[3] = {0.0, 0.0, 0.0};
  double r = 0.0;
  BodyId body = -1;
};

std::vector<Added> gather(const System& sys, MPI_Comm comm) {
  const Particles& p = sys.particles;
  std::vector<Added> local(p.n_owned);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    local[i].id = p.id[i];
    for (int k = 0; k < 3; ++k) local[i].x[k] = p.x[i][k];
    local[i].r = p.radius[i];
    local[i].body = p.body[i];
  }
  auto all = testing::allgather(std::span<const Added>(local), comm);
  std::sort(all.begin(), all.end(), [](const Added& a, const Added& b) { return a.id < b.id; });
  return all;
}

/// The spheres of every rank when the adding stage has started, and at the end of the run.
struct Seen {
  std::vector<Added> at_add, at_end;
  std::int64_t bonds = 0;
};

Seen run(MPI_Comm comm) {
  const spec::Scenario sc = scenario();
  MpiHalo halo(comm);
  System sys;
  build_system(sc, sys);
  sys.set_halo(&halo);
  class Observer : public RunObserver {
   public:
    Observer(MPI_Comm c, Seen& s) : comm_(c), seen_(s) {}
    void stage_started(const System& system, const StageProgress& progress) override {
      if (progress.index == 1) seen_.at_add = gather(system, comm_);
    }

   private:
    MPI_Comm comm_;
    Seen& seen_;
  };
  Seen seen;
  Observer observer(comm, seen);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  runner.run(observer);
  seen.at_end = gather(sys, comm);
  seen.bonds = sys.reducer().sum(static_cast<std::int64_t>(sys.bonds.size()));
  return seen;
}

bool ids_unique(const std::vector<Added>& s) {
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k].id == s[k - 1].id) return false;
  return true;
}

TEST(StageAddition, WhatIsAddedDoesNotDependOnTheRankCount) {
  // Every rank runs the 1-rank reference itself.
  const Seen one = run(MPI_COMM_SELF);
  const Seen many = run(MPI_COMM_WORLD);
  ASSERT_ALL_RANKS(one.at_add.size() == many.at_add.size());
  ASSERT_ALL_RANKS(one.at_add.size() == 300u + 150u + 3u * 41u);  // template 2: 41 spheres
  EXPECT_ALL_RANKS(ids_unique(many.at_add));
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.at_add.size(); ++k) {
    const Added& a = one.at_add[k];
    const Added& b = many.at_add[k];
    if (a.id != b.id || a.r != b.r || a.body != b.body || std::memcmp(a.x, b.x, sizeof a.x) != 0) ++differ;
  }
  EXPECT_ALL_RANKS(differ == 0);
  // The run went on with the new spheres on their owners: none lost, none owned twice, and the
  // new clusters' bonds counted once.
  ASSERT_ALL_RANKS(many.at_end.size() == one.at_end.size());
  EXPECT_ALL_RANKS(ids_unique(many.at_end));
  EXPECT_ALL_RANKS(many.bonds == one.bonds);
  EXPECT_ALL_RANKS(one.bonds > 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < one.at_end.size(); ++k)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(one.at_end[k].x[c] - many.at_end[k].x[c]));
  EXPECT_ALL_RANKS(worst < 1e-9);
  if (world_rank() == 0)
    std::printf("[stage addition] np=%d: %zu spheres after the addition, %zu differ from 1 rank (tol: 0, bitwise); "
                "30 steps later max |dx| = %.3e m; %lld bonds\n",
                world_size(), many.at_add.size(), differ, worst, static_cast<long long>(many.bonds));
}

}  // namespace
}  // namespace ballast::mpi
