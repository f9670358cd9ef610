#include "engine/neighbor/neighbor_list.hpp"

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/system/serial_halo.hpp"

#include <gtest/gtest.h>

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

class NeighborListTest : public ::testing::TestWithParam<bool> {};

TEST_P(NeighborListTest, MatchesBruteForcePolydisperse) {
  const bool periodic = GetParam();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Particles p;
  Domain d;
  d.lo = Vec3(0, 0, 0);
  d.hi = Vec3(10, 8, 6);
  d.periodic = {periodic, periodic, false};
  for (int k = 0; k < 600; ++k)
    p.add(1000 - k, Vec3(10 * u(rng), 8 * u(rng), 6 * u(rng)), 0.1 + 0.4 * u(rng), 1.0, 0);
  const double skin = 0.15;
  SerialHalo halo;
  ContactHistory history(3), wall_history(3);
  BondStore bonds;
  OwnedState owned{history, wall_history, bonds, {}};
  halo.exchange(p, d, 2 * 0.5 + skin, owned);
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

}  // namespace
}  // namespace ballast
