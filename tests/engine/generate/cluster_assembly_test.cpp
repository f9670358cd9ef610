// Cluster assemblies: template counts and shares, the grading of the generated set against the
// target (002 Table 8, initial), no overlap between clusters, everything in the box, determinism.
#include "engine/generate/cluster_assembly.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

std::vector<ClusterTemplate> templates() {
  std::vector<ClusterTemplate> t;
  for (int k = 1; k <= 4; ++k)
    t.push_back(read_template_csv(std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/template_" +
                                  std::to_string(k) + ".csv"));
  return t;
}

// 002 Table 8, initial grading: 26.5 mm 0 %, 37.5 mm 25 %, 53 mm 90 %, 58 mm 100 % passing.
std::vector<GradingPoint> table8() { return {{0.0265, 0.0}, {0.0375, 25.0}, {0.053, 90.0}, {0.058, 100.0}}; }

ClusterAssemblyRequest request(std::int64_t count, const Vec3& hi) {
  ClusterAssemblyRequest r;
  r.templates = templates();
  r.grading = table8();
  r.lo = Vec3::Zero();
  r.hi = hi;
  r.count = count;
  return r;
}

std::vector<int> counts_of(const ClusterAssembly& a) {
  std::vector<int> n(4, 0);
  for (const auto& c : a.clusters) ++n[static_cast<std::size_t>(c.template_index)];
  return n;
}

TEST(ClusterAssembly, EqualSharesGiveEqualCounts) {
  std::mt19937_64 rng(3);
  const ClusterAssembly a = generate_cluster_assembly(request(40, Vec3(0.5, 0.5, 0.5)), rng);
  EXPECT_EQ(counts_of(a), (std::vector<int>{10, 10, 10, 10}));
  std::size_t spheres = 0;
  for (const auto& c : a.clusters) spheres += c.sphere_count;
  EXPECT_EQ(spheres, 10u * (44 + 41 + 41 + 41));
  EXPECT_EQ(a.spheres.size(), spheres);
}

TEST(ClusterAssembly, GivenSharesRoundByLargestRemainder) {
  auto r = request(10, Vec3(0.4, 0.4, 0.4));
  r.shares = {1.0, 1.0, 2.0, 0.0};  // 2.5, 2.5, 5, 0
  std::mt19937_64 rng(5);
  const auto n = counts_of(generate_cluster_assembly(r, rng));
  EXPECT_EQ(n[2], 5);
  EXPECT_EQ(n[3], 0);
  EXPECT_EQ(n[0] + n[1], 5);
  EXPECT_LE(std::abs(n[0] - n[1]), 1);
}

TEST(ClusterAssembly, GradingOfTheSetMatchesTheTargetByMass) {
  // 600 clusters, sparse, so placement never jams; the mass fractions have a sampling spread of
  // about 2 points, so 6 points of tolerance.
  std::mt19937_64 rng(11);
  const ClusterAssembly a = generate_cluster_assembly(request(600, Vec3(1.2, 1.2, 1.2)), rng);
  const auto passing = percent_passing(a, {0.0265, 0.0375, 0.053, 0.058 + 1e-9});
  EXPECT_NEAR(passing[0], 0.0, 1e-12);
  EXPECT_NEAR(passing[1], 25.0, 6.0);
  EXPECT_NEAR(passing[2], 90.0, 4.0);
  EXPECT_NEAR(passing[3], 100.0, 1e-12);
  // Each template on its own follows the grading too (sizes do not depend on the template).
  for (int t = 0; t < 4; ++t) {
    ClusterAssembly one;
    for (const auto& c : a.clusters)
      if (c.template_index == t) one.clusters.push_back(c);
    EXPECT_NEAR(percent_passing(one, {0.0375})[0], 25.0, 10.0) << "template " << t + 1;
  }
}

TEST(ClusterAssembly, SizeMeasureRelatesGradedAndEnclosingSizes) {
  const auto t = templates();
  for (const auto measure : {ClusterSizeMeasure::enclosing, ClusterSizeMeasure::volume, ClusterSizeMeasure::sieve}) {
    auto r = request(8, Vec3(0.4, 0.4, 0.4));
    r.measure = measure;
    std::mt19937_64 rng(2);
    for (const auto& c : generate_cluster_assembly(r, rng).clusters) {
      const auto& tt = t[static_cast<std::size_t>(c.template_index)];
      EXPECT_NEAR(c.graded_size, c.size * size_measure_per_enclosing(tt, measure), 1e-12);
      // Independent of the enclosing size: the equal-volume diameter from the cluster volume.
      if (measure == ClusterSizeMeasure::volume) {
        EXPECT_NEAR(std::cbrt(6.0 * c.volume / pi), c.graded_size, 1e-12);
      }
    }
  }
  // A stone's sieve size (intermediate extent) and equal-volume diameter are below its length.
  for (const auto& tt : t) {
    EXPECT_LT(size_measure_per_enclosing(tt, ClusterSizeMeasure::sieve), 1.0);
    EXPECT_LT(size_measure_per_enclosing(tt, ClusterSizeMeasure::volume), 1.0);
  }
}

TEST(ClusterAssembly, NoOverlapBetweenClustersAndAllInsideTheBox) {
  // Dense enough that many placements are refused: 120 clusters in 0.3 x 0.25 x 0.3 m.
  std::mt19937_64 rng(7);
  const Vec3 hi(0.3, 0.25, 0.3);
  const ClusterAssembly a = generate_cluster_assembly(request(120, hi), rng);
  std::vector<int> owner(a.spheres.size());
  for (std::size_t c = 0; c < a.clusters.size(); ++c)
    for (std::size_t i = 0; i < a.clusters[c].sphere_count; ++i) owner[a.clusters[c].first_sphere + i] = static_cast<int>(c);
  int overlaps = 0, outside = 0;
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    const auto& s = a.spheres[i];
    for (int k = 0; k < 3; ++k)
      if (s.x[k] - s.radius < -1e-12 || s.x[k] + s.radius > hi[k] + 1e-12) ++outside;
    for (std::size_t j = i + 1; j < a.spheres.size(); ++j)
      if (owner[i] != owner[j] && (a.spheres[j].x - s.x).norm() < s.radius + a.spheres[j].radius) ++overlaps;
  }
  EXPECT_EQ(overlaps, 0);
  EXPECT_EQ(outside, 0);
  // Within a cluster the spheres overlap (that is what the bonds join).
  const auto& c0 = a.clusters[0];
  int inner = 0;
  for (std::size_t i = c0.first_sphere; i < c0.first_sphere + c0.sphere_count; ++i)
    for (std::size_t j = i + 1; j < c0.first_sphere + c0.sphere_count; ++j)
      if ((a.spheres[j].x - a.spheres[i].x).norm() < a.spheres[i].radius + a.spheres[j].radius) ++inner;
  EXPECT_GE(inner, static_cast<int>(c0.sphere_count) - 1);
}

TEST(ClusterAssembly, PorosityTargetFillsTheBoxToThatSolidVolume) {
  auto r = request(1, Vec3(0.3, 0.3, 0.3));
  r.count.reset();
  r.porosity = 0.8;
  std::mt19937_64 rng(13);
  const ClusterAssembly a = generate_cluster_assembly(r, rng);
  double solid = 0.0;
  for (const auto& c : a.clusters) solid += c.volume;
  const double target = 0.2 * 0.027;
  EXPECT_GE(solid, target);
  // Stops at the first cluster past the target: the excess is below that (last drawn) cluster's
  // volume, so below the largest volume. (The clusters are sorted by enclosing size, and at one
  // size the templates differ in volume, so the first one need not be the most voluminous.)
  double largest = 0.0;
  for (const auto& c : a.clusters) largest = std::max(largest, c.volume);
  EXPECT_LT(solid - target, largest);
}

TEST(ClusterAssembly, SameSeedSameAssemblyOtherSeedAnother) {
  const auto r = request(30, Vec3(0.3, 0.3, 0.3));
  std::mt19937_64 g1(21), g2(21), g3(22);
  const auto a = generate_cluster_assembly(r, g1);
  const auto b = generate_cluster_assembly(r, g2);
  const auto c = generate_cluster_assembly(r, g3);
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  for (std::size_t i = 0; i < a.spheres.size(); ++i) {
    EXPECT_EQ(a.spheres[i].x, b.spheres[i].x);
    EXPECT_EQ(a.spheres[i].radius, b.spheres[i].radius);
  }
  EXPECT_NE(a.spheres.front().x, c.spheres.front().x);
}

TEST(ClusterAssembly, JamsWithAMessage) {
  auto r = request(60, Vec3(0.12, 0.12, 0.12));
  r.max_attempts = 2000;
  std::mt19937_64 rng(1);
  EXPECT_THROW((void)generate_cluster_assembly(r, rng), std::runtime_error);
}

}  // namespace
}  // namespace ballast
