#include "engine/core/id_map.hpp"
#include "engine/core/particles.hpp"

#include <gtest/gtest.h>

#include <set>

namespace ballast {
namespace {

TEST(Particles, AddSetsPhysicalMassAndInertia) {
  Particles p;
  const double m = sphere_mass(2500.0, 0.01);
  p.add(7, Vec3(1, 2, 3), 0.01, m, 0, 4);
  ASSERT_EQ(p.n_owned, 1u);
  EXPECT_DOUBLE_EQ(p.mass[0], 2500.0 * 4.0 / 3.0 * pi * 1e-6);
  EXPECT_DOUBLE_EQ(p.inertia[0], 0.4 * m * 1e-4);
  EXPECT_DOUBLE_EQ(p.inv_mass[0], 1.0 / m);
  EXPECT_EQ(p.body[0], 4);
  EXPECT_EQ(p.id[0], 7);
}

TEST(Particles, PermuteMovesEveryFieldTogether) {
  Particles p;
  for (int k = 0; k < 5; ++k) {
    p.add(100 + k, Vec3(k, 0, 0), 1.0 + k, 2.0 + k, k, 10 + k);
    p.v[static_cast<std::size_t>(k)] = Vec3(0, k, 0);
    p.fixity[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(k);
  }
  const std::vector<std::size_t> order{4, 2, 0, 1, 3};
  Particles scratch;
  p.permute_owned(order, scratch);
  for (std::size_t k = 0; k < 5; ++k) {
    const auto o = static_cast<double>(order[k]);
    EXPECT_EQ(p.id[k], 100 + static_cast<ParticleId>(order[k]));
    EXPECT_DOUBLE_EQ(p.x[k].x(), o);
    EXPECT_DOUBLE_EQ(p.v[k].y(), o);
    EXPECT_DOUBLE_EQ(p.radius[k], 1.0 + o);
    EXPECT_DOUBLE_EQ(p.mass[k], 2.0 + o);
    EXPECT_EQ(p.material[k], static_cast<MaterialIndex>(order[k]));
    EXPECT_EQ(p.body[k], 10 + static_cast<BodyId>(order[k]));
    EXPECT_EQ(p.fixity[k], order[k]);
  }
}

TEST(Particles, FieldTableNamesEveryFieldOnce) {
  std::set<std::string_view> names;
  Particles p;
  std::size_t visited = 0;
  p.for_each_field([&](const FieldInfo& info, auto&) {
    names.insert(info.name);
    ++visited;
  });
  EXPECT_EQ(visited, Particles::fields().size());
  EXPECT_EQ(names.size(), visited);
}

TEST(IdMap, FindsInsertedAndKeepsFirstDuplicate) {
  IdMap map;
  map.reset(1000);
  for (std::int64_t k = 0; k < 1000; ++k) map.insert(k * 7919, k);
  map.insert(7919, 999999);  // a ghost image of ID 7919: the owned entry wins
  for (std::int64_t k = 0; k < 1000; ++k) EXPECT_EQ(map.find(k * 7919), k);
  EXPECT_EQ(map.find(3), IdMap::npos);
}

}  // namespace
}  // namespace ballast
