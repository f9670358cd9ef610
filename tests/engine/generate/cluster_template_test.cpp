#include "engine/generate/cluster_template.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ballast {
namespace {

// The bodies behind scenarios/templates/template_{1..4}.csv. 002 shows its four shapes only as
// pictures, so the bodies follow its words: axis ratios set elongation and flatness, cutting
// planes (corners and edges) set angularity. Run this test with BALLAST_WRITE_TEMPLATES=1 to
// rewrite the CSVs after changing a body.
constexpr int seed_bonds_per_cluster = 115;  // 110,469 / 960 (002, "Test Set-up")

std::vector<TemplateBody> bodies() {
  const double s3 = 1.0 / std::sqrt(3.0);
  std::vector<TemplateBody> b(4);
  // 1: thin, highly angular. L:I:S = 2.2 : 1 : 0.8, an irregular octahedron inside the ellipsoid:
  // eight faces meeting in sharp corners and edges.
  b[0].name = "template_1";
  b[0].semi_axes = Vec3(1.1, 0.5, 0.4);
  b[0].sphere_count = 44;
  for (int i = 0; i < 8; ++i) {
    const Vec3 n((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    // Tilt each face a little differently so the stone is not symmetric.
    b[0].plane_normals.push_back(
        (n * s3 + Vec3(0.08 * (i % 3) - 0.08, 0.05 * (i % 2), -0.04 * (i % 4 == 1))).normalized());
    b[0].plane_offsets.push_back(0.52 + 0.03 * (i % 3));
  }
  // 2: round, low angularity: near-equal axes, smooth.
  b[1].name = "template_2";
  b[1].semi_axes = Vec3(1.0, 0.93, 0.87);
  // 3: flat, low angularity: L:I:S = 1 : 1 : 0.45 (I a little shorter, so the axes are defined).
  b[2].name = "template_3";
  b[2].semi_axes = Vec3(1.0, 0.94, 0.44);
  // 4: plump, moderately angular: L:I:S = 1.3 : 1 : 0.9, an ellipsoid with its six caps and
  // eight corners cut off: blunt edges and corners.
  b[3].name = "template_4";
  b[3].semi_axes = Vec3(1.0, 0.77, 0.69);
  for (int k = 0; k < 3; ++k)
    for (double sign : {-1.0, 1.0}) {
      Vec3 n = Vec3::Zero();
      n[k] = sign;
      b[3].plane_normals.push_back(n);
      b[3].plane_offsets.push_back(0.76);
    }
  for (int i = 0; i < 8; ++i) {
    const Vec3 n((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    b[3].plane_normals.push_back(n * s3);
    b[3].plane_offsets.push_back(0.66);
  }
  // Bonds: 002 reports 110,469 parallel bonds for its 960 clusters (equal shares of the four
  // templates), 115 per cluster. Each template aims at that, with overlaps of at most 0.8 of the
  // smaller radius (TemplateBody).
  for (auto& t : b) {
    t.target_bonds = seed_bonds_per_cluster;
    t.max_overlap = 0.8;
  }
  return b;
}

const char* const words[4] = {"thin, highly angular", "round, low angularity", "flat, low angularity",
                              "plump, moderately angular"};

std::string template_path(int i) {
  return std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/template_" + std::to_string(i) + ".csv";
}

std::vector<ClusterTemplate> load_all() {
  std::vector<ClusterTemplate> t;
  for (int i = 1; i <= 4; ++i) t.push_back(read_template_csv(template_path(i)));
  return t;
}

// Spheres joined by overlap or contact form one piece: a breadth-first search over that graph.
bool connected(const std::vector<SphereSeed>& s, double gap) {
  std::vector<char> seen(s.size(), 0);
  std::vector<std::size_t> stack{0};
  seen[0] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < s.size(); ++j)
      if (!seen[j] && (s[i].x - s[j].x).norm() <= s[i].radius + s[j].radius + gap) {
        seen[j] = 1;
        ++reached;
        stack.push_back(j);
      }
  }
  return reached == s.size();
}

// Parallel bonds a template carries at a given size with 002's bond gap (2e-5 mm): the pairs whose
// surfaces are within the gap, counted here from the sphere list.
int bond_count(const ClusterTemplate& t, double size, double gap) {
  const auto s = place_cluster(t, size, Vec3::Zero(), Quat::Identity());
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if ((s[i].x - s[j].x).norm() - s[i].radius - s[j].radius <= gap) ++n;
  return n;
}

TEST(ClusterTemplate, GeneratorReproducesTheCommittedFiles) {
  const bool write = std::getenv("BALLAST_WRITE_TEMPLATES") != nullptr;
  const auto b = bodies();
  for (int i = 0; i < 4; ++i) {
    const ClusterTemplate g = generate_template(b[static_cast<std::size_t>(i)]);
    if (write) {
      const ShapeDescriptors d = describe(g);
      std::ostringstream m;
      m.precision(3);
      m << "I/L " << d.elongation << ", S/I " << d.flatness << ", sphericity " << d.sphericity
        << ", angularity " << d.angularity;
      const Vec3 a = b[static_cast<std::size_t>(i)].semi_axes;
      std::ostringstream body;
      body.precision(3);
      body << "body: ellipsoid semi-axes " << a.x() << " : " << a.y() << " : " << a.z() << ", "
           << b[static_cast<std::size_t>(i)].plane_normals.size() << " cutting planes";
      write_template_csv(
          template_path(i + 1), g,
          {"Ballast cluster template " + std::to_string(i + 1) + " (002): " + words[i] + ", " +
               std::to_string(g.spheres.size()) + " spheres, largest:smallest radius 5:1",
           "Units of cluster size: the smallest enclosing sphere has unit diameter, centred at 0", body.str(),
           "measured (engine/generate/cluster_template describe): " + m.str(),
           std::to_string(bond_count(g, 0.051, 2e-8)) +
               " bonds with 002's gap (overlapping pairs; pairs overlap 0.1-0.8 of the smaller radius or stand apart)",
           "generated by tests/engine/generate/cluster_template_test.cpp (BALLAST_WRITE_TEMPLATES=1)"});
    }
    const ClusterTemplate f = read_template_csv(template_path(i + 1));
    ASSERT_EQ(f.spheres.size(), g.spheres.size()) << f.name;
    // The greedy choice is discrete: another compiler or -march may round a grid point the other
    // way and pick a neighbouring candidate, so compare the files with the generator by shape.
    std::size_t same = 0;
    for (std::size_t k = 0; k < f.spheres.size(); ++k)
      if ((f.spheres[k].x - g.spheres[k].x).norm() < 1e-6 &&
          std::abs(f.spheres[k].radius - g.spheres[k].radius) < 1e-6)
        ++same;
    if (same != f.spheres.size())
      std::printf("%s: %zu of %zu spheres as generated here\n", f.name.c_str(), same, f.spheres.size());
    const ShapeDescriptors df = describe(f), dg = describe(g);
    EXPECT_NEAR(df.elongation, dg.elongation, 0.03 * dg.elongation) << f.name;
    EXPECT_NEAR(df.flatness, dg.flatness, 0.03 * dg.flatness) << f.name;
    EXPECT_NEAR(df.sphericity, dg.sphericity, 0.03 * dg.sphericity) << f.name;
    EXPECT_NEAR(df.angularity, dg.angularity, 0.15 * dg.angularity) << f.name;
  }
}

TEST(ClusterTemplate, FilesHaveCountsRatioAndUnitSize) {
  const auto t = load_all();
  const std::size_t counts[4] = {44, 41, 41, 41};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(t[i].name, "template_" + std::to_string(i + 1));
    EXPECT_EQ(t[i].spheres.size(), counts[i]) << t[i].name;
    double lo = 1e9, hi = 0.0;
    for (const auto& s : t[i].spheres) {
      lo = std::min(lo, s.radius);
      hi = std::max(hi, s.radius);
    }
    EXPECT_NEAR(hi / lo, 5.0, 0.05) << t[i].name;
    const SphereSeed e = enclosing_sphere(t[i].spheres);
    EXPECT_NEAR(2.0 * e.radius, 1.0, 1e-3) << t[i].name;
    EXPECT_LT(e.x.norm(), 1e-3) << t[i].name;
  }
}

TEST(ClusterTemplate, SpheresFormOneConnectedCluster) {
  // 002's bond gap is 2e-5 mm; the templates connect by overlap alone (gap 0).
  for (const auto& t : load_all()) EXPECT_TRUE(connected(t.spheres, 0.0)) << t.name;
}

TEST(ClusterTemplate, PairsAreBondedOrClearlyApart) {
  // The generator's pair rules (TemplateBody defaults as used for the files): an overlap depth of
  // 0.1-0.8 of the smaller radius, or a gap of at least 0.02 of it. Checked here on the files.
  for (const auto& t : load_all())
    for (std::size_t i = 0; i < t.spheres.size(); ++i)
      for (std::size_t j = i + 1; j < t.spheres.size(); ++j) {
        const auto& a = t.spheres[i];
        const auto& b = t.spheres[j];
        const double d = (a.radius + b.radius - (a.x - b.x).norm()) / std::min(a.radius, b.radius);
        EXPECT_TRUE((d >= 0.1 - 1e-6 && d <= 0.8 + 1e-6) || d <= -0.02 + 1e-6)
            << t.name << " spheres " << i << ", " << j << ": depth " << d << " of the smaller radius";
      }
}

TEST(ClusterTemplate, BondCountsNearTheSeedClusters) {
  // 002: 110,469 bonds in 960 clusters, 115 per cluster. Band 100-130 (+-13 %) at any size of
  // the chamber's grading and the PLS lumps: the templates keep non-bonded pairs apart by more
  // than the gap, so the count does not depend on size.
  for (const auto& t : load_all())
    for (const double size : {0.02, 0.051, 0.1}) {
      const int n = bond_count(t, size, 2e-8);
      std::printf("%s at %.0f mm: %d bonds (%.2f per sphere)\n", t.name.c_str(), size * 1e3, n,
                  static_cast<double>(n) / static_cast<double>(t.spheres.size()));
      EXPECT_GE(n, 100) << t.name;
      EXPECT_LE(n, 130) << t.name;
      // A tree needs n - 1 bonds: fewer would leave a piece unbonded.
      EXPECT_GE(n, static_cast<int>(t.spheres.size()) - 1) << t.name;
    }
}

TEST(ClusterTemplate, DescriptorsFollowThePaperWords) {
  std::vector<ShapeDescriptors> d;
  for (const auto& t : load_all()) d.push_back(describe(t));
  for (std::size_t i = 0; i < 4; ++i) {
    std::printf("template_%zu  I/L %.3f  S/I %.3f  sphericity %.3f  angularity %.3f\n", i + 1,
                d[i].elongation, d[i].flatness, d[i].sphericity, d[i].angularity);
  }
  // Thin: the most elongated.
  for (std::size_t i : {1u, 2u, 3u}) EXPECT_LT(d[0].elongation, d[i].elongation);
  // Flat: the flattest.
  for (std::size_t i : {0u, 1u, 3u}) EXPECT_LT(d[2].flatness, d[i].flatness);
  // Round: the most spherical.
  for (std::size_t i : {0u, 2u, 3u}) EXPECT_GT(d[1].sphericity, d[i].sphericity);
  // Angularity: thin highly angular > plump moderate > round, flat (low).
  EXPECT_GT(d[0].angularity, d[3].angularity);
  EXPECT_GT(d[3].angularity, d[1].angularity);
  EXPECT_GT(d[3].angularity, d[2].angularity);
}

TEST(ClusterTemplate, ScalingAndRotationKeepDescriptors) {
  const Quat turns[3] = {Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())),
                         Quat(Eigen::AngleAxisd(2.1, Vec3(-1, 0.5, 0.2).normalized())),
                         Quat(Eigen::AngleAxisd(pi / 2, Vec3::UnitZ()))};
  for (const Quat& q : turns) {
    for (const auto& t : load_all()) {
      const ShapeDescriptors d0 = describe(t);
      const ClusterTemplate placed{t.name, place_cluster(t, 0.051, Vec3(1.0, -2.0, 0.5), q)};
      ASSERT_EQ(placed.spheres.size(), t.spheres.size());
      const SphereSeed e = enclosing_sphere(placed.spheres);
      EXPECT_NEAR(2.0 * e.radius, 0.051, 0.051 * 1e-3) << t.name;
      EXPECT_LT((e.x - Vec3(1.0, -2.0, 0.5)).norm(), 1e-4) << t.name;
      const ShapeDescriptors d1 = describe(placed);
      EXPECT_NEAR(d1.elongation, d0.elongation, 0.005 * d0.elongation) << t.name;
      EXPECT_NEAR(d1.flatness, d0.flatness, 0.005 * d0.flatness) << t.name;
      EXPECT_NEAR(d1.sphericity, d0.sphericity, 0.01 * d0.sphericity) << t.name;
      EXPECT_NEAR(d1.angularity, d0.angularity, 0.05 * d0.angularity + 0.002) << t.name;
      EXPECT_NEAR(d1.volume, d0.volume * std::pow(0.051, 3), 0.01 * d1.volume) << t.name;
      // Radii scale together: the ratio stays 5.
      EXPECT_NEAR(placed.spheres[0].radius / t.spheres[0].radius, 0.051, 1e-9) << t.name;
    }
  }
}

TEST(ClusterTemplate, DescriptorsOfASingleSphere) {
  const ClusterTemplate one{"one", {{Vec3(0.3, 0, 0), 0.5}}};
  const ShapeDescriptors d = describe(one);
  EXPECT_NEAR(d.sphericity, 1.0, 1e-3);
  EXPECT_NEAR(d.elongation, 1.0, 1e-9);
  EXPECT_NEAR(d.volume, 4.0 / 3.0 * pi * 0.125, 1e-3);
  EXPECT_LT(d.angularity, 1e-3);
}

void expect_read_error(const std::string& text, const std::string& needle) {
  const std::string path = testing::TempDir() + "bad_template.csv";
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    read_template_csv(path);
    ADD_FAILURE() << "no error for: " << text;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(ClusterTemplate, ReadErrorsNameFileAndLine) {
  expect_read_error("# c\nx,y,z,r\n0,0,0,1\n0,0,1\n", ":4:");
  expect_read_error("x,y,z,r\n0,0,0,-1\n", ":2:");
  expect_read_error("x,y,radius\n", ":1:");
  expect_read_error("0,0,0,1 junk\n", ":1:");
  expect_read_error("# only comments\n", "no spheres");
  EXPECT_THROW(read_template_csv("/nonexistent/template.csv"), std::runtime_error);
}

}  // namespace
}  // namespace ballast
