#include "engine/neighbor/neighbor_list.hpp"

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/system/serial_halo.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

namespace ballast {
namespace {

using PairSet = std::set<std::pair<ParticleId, ParticleId>>;

// Every pair within ri + rj + skin by brute force over owned spheres, with minimum images.
PairSet brute_force(const Particles& p, const Domain& d, double skin) {
  PairSet out;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::size_t j = i + 1; j < p.n_owned; ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (d.minimum_image(p.x[j] - p.x[i]).squaredNorm() < cut * cut)
        out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

PairSet from_list(const Particles& p, const NeighborList& list) {
  PairSet out;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const ParticleId a = p.id[i];
      const ParticleId b = p.id[list.partner[k]];
      EXPECT_LT(a, b) << "half list must be in ID order";
      EXPECT_TRUE(out.insert({a, b}).second) << "pair listed twice: " << a << " " << b;
    }
  return out;
}

// A box from the origin to `hi`, periodic in x and y or closed.
Domain box(const Vec3& hi, bool periodic) {
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = hi;
  d.periodic = {periodic, periodic, false};
  return d;
}

// Periodic images within `cutoff` as ghosts, as a run's exchange makes them.
void add_ghosts(Particles& p, const Domain& d, double cutoff) {
  SerialHalo halo;
  ContactHistory history(3), wall_history(3);
  BondStore bonds;
  OwnedState owned{history, wall_history, bonds, {}};
  halo.exchange(p, d, cutoff, owned);
}

class NeighborListTest : public ::testing::TestWithParam<bool> {};

TEST_P(NeighborListTest, MatchesBruteForcePolydisperse) {
  const bool periodic = GetParam();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  const Domain d = box(Vec3(10, 8, 6), periodic);
  for (int k = 0; k < 600; ++k)
    p.add(1000 - k, Vec3(10 * u(rng), 8 * u(rng), 6 * u(rng)), 0.1 + 0.4 * u(rng), 1.0, 0);
  const double skin = 0.15;
  add_ghosts(p, d, 2 * 0.5 + skin);
  if (periodic) {
    EXPECT_GT(p.n_ghost, 0u);
  }
  NeighborList list;
  list.build(p, skin);
  const PairSet expected = brute_force(p, d, skin);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(from_list(p, list), expected);
}

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, NeighborListTest, ::testing::Bool());

// Geocell-sized spheres (r = 1 mm) among ballast-sized ones (4-25 mm), as in the chamber: four
// size classes, pairs of every class combination, across periodic images (where the ghost of a
// small sphere must find an owned large one of lower ID).
class NeighborListClassesTest : public ::testing::TestWithParam<bool> {};

TEST_P(NeighborListClassesTest, MatchesBruteForceAcrossSizeClasses) {
  const bool periodic = GetParam();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  const Domain d = box(Vec3(0.2, 0.16, 0.12), periodic);
  for (int k = 0; k < 300; ++k) {
    const Vec3 x(0.2 * u(rng), 0.16 * u(rng), 0.12 * u(rng));
    // IDs shuffled against size, so that either sphere of a mixed pair may hold the lower ID.
    const ParticleId id = static_cast<ParticleId>(7919 * k % 3001);
    if (k % 3 == 0) {
      p.add(id, x, 0.004 + 0.021 * u(rng), 1.0, 0);
    } else {
      p.add(id, x, 0.001, 1.0, 0);
    }
  }
  const double skin = 0.001;
  add_ghosts(p, d, 2 * 0.025 + skin);
  if (periodic) {
    EXPECT_GT(p.n_ghost, 0u);
  }
  NeighborList list;
  list.build(p, skin);
  EXPECT_GE(list.class_count(), 4u);
  const PairSet expected = brute_force(p, d, skin);
  std::size_t small_large = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::size_t j = 0; j < p.n_owned; ++j)
      if (p.radius[i] == 0.001 && p.radius[j] > 0.001 &&
          expected.count({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])}))
        ++small_large;
  EXPECT_GT(small_large, 50u);
  EXPECT_EQ(from_list(p, list), expected);
}

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, NeighborListClassesTest, ::testing::Bool());

// With one size class the list is the plain cell search: partners in cell order, each owner's
// pairs contiguous and every pair once.
TEST(NeighborListClasses, NarrowRadiiMakeOneClass) {
  Particles p;
  for (int k = 0; k < 64; ++k)
    p.add(k, Vec3(0.01 * (k % 4), 0.01 * ((k / 4) % 4), 0.01 * (k / 16)), 0.0051 + 0.0001 * (k % 3), 1.0, 0);
  NeighborList list;
  list.build(p, 0.0005);
  EXPECT_EQ(list.class_count(), 1u);
  // Each sphere of a 4 x 4 x 4 grid at 10 mm touches its 6 face neighbours within the cutoff.
  EXPECT_EQ(list.pair_count(), 3u * 4 * 4 * 3);
}

// Three materials: 0 (clusters: mates of one body never touch), 1 (touches everything, its own
// body included), 2 (no law with material 0). The list must hold exactly the brute-force pairs
// the rules keep, ghosts included; any() says whether a rule set leaves anything out.
class NeighborListExclusionTest : public ::testing::TestWithParam<bool> {};

TEST_P(NeighborListExclusionTest, LeavesOutExactlyTheExcludedPairs) {
  const bool periodic = GetParam();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  const Domain d = box(Vec3(0.2, 0.16, 0.12), periodic);
  for (int k = 0; k < 400; ++k) {
    const Vec3 x(0.2 * u(rng), 0.16 * u(rng), 0.12 * u(rng));
    const auto material = static_cast<MaterialIndex>(k % 3);
    const BodyId body = k % 5 == 0 ? -1 : static_cast<BodyId>((k / 3) % 3);  // few bodies: many mates
    p.add(static_cast<ParticleId>(7919 * k % 4001), x, k % 4 == 0 ? 0.02 : 0.004 + 0.006 * u(rng), 1.0, material, body);
  }
  const double skin = 0.002;
  add_ghosts(p, d, 2 * 0.02 + skin);
  using R = PairExclusion;
  const PairExclusion rules(3, {R::skip_same_body, R::keep, R::skip,  //
                                R::keep, R::keep, R::keep,            //
                                R::skip, R::keep, R::keep});
  EXPECT_TRUE(rules.any());
  EXPECT_FALSE(PairExclusion(3, std::vector<std::uint8_t>(9, R::keep)).any());

  NeighborList list;
  list.set_exclusion(rules);
  list.build(p, skin);
  std::map<ParticleId, std::size_t> index;
  for (std::size_t i = 0; i < p.n_owned; ++i) index[p.id[i]] = i;
  PairSet expected, dropped_same_body, dropped_no_law;
  for (const auto& [a, b] : brute_force(p, d, skin)) {
    const std::size_t i = index[a], j = index[b];
    const int mi = p.material[i], mj = p.material[j];
    const bool mates = p.body[i] >= 0 && p.body[i] == p.body[j];
    if ((mi == 0 && mj == 2) || (mi == 2 && mj == 0)) dropped_no_law.insert({a, b});
    else if (mi == 0 && mj == 0 && mates) dropped_same_body.insert({a, b});
    else expected.insert({a, b});
  }
  EXPECT_GT(dropped_same_body.size(), 20u);
  EXPECT_GT(dropped_no_law.size(), 20u);
  EXPECT_GT(expected.size(), 100u);
  EXPECT_EQ(from_list(p, list), expected);
}

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, NeighborListExclusionTest, ::testing::Bool());

}  // namespace
}  // namespace ballast
