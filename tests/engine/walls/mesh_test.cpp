// Triangle-mesh walls: the one-contact rule on shared edges and vertices, concave valleys, and a
// large mesh (grid search) against brute force.

#include "engine/walls/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace ballast {
namespace {

using Tri = std::array<Vec3, 3>;

std::vector<WallTouch> touches(const WallGeometry& w, const Vec3& c, double range) {
  std::vector<WallTouch> out(64);
  const int n = w.query(c, range, out.data(), static_cast<int>(out.size()));
  out.resize(static_cast<std::size_t>(n));
  return out;
}

/// Unit square z = 0 split along its diagonal (0,0)-(1,1).
std::vector<Tri> flat_square() {
  return {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}};
}

/// Closed unit cube [0,1]^3, two triangles per face.
std::vector<Tri> cube() {
  std::vector<Tri> t;
  auto quad = [&](const Vec3& p, const Vec3& u, const Vec3& v) {
    t.push_back({p, p + u, p + u + v});
    t.push_back({p, p + u + v, p + v});
  };
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  quad(Vec3::Zero(), z, y);
  quad(x, y, z);
  quad(Vec3::Zero(), x, z);
  quad(y, z, x);
  quad(Vec3::Zero(), y, x);
  quad(z, x, y);
  return t;
}

TEST(WallMesh, FlatSquareDiagonalGivesOneTouch) {
  const auto w = WallGeometry::mesh(flat_square());
  EXPECT_EQ(w.feature_count(), 2u);
  EXPECT_NEAR(w.surface_area(), 1.0, 1e-15);
  const auto t = touches(w, Vec3(0.5, 0.5, 0.1), 0.2);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].distance, 0.1, 1e-15);
  EXPECT_NEAR((t[0].point - Vec3(0.5, 0.5, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t[0].normal - Vec3(0, 0, 1)).norm(), 0.0, 1e-12);
}

TEST(WallMesh, FlatSquareInteriorHasNoSpuriousEdgeTouch) {
  const auto w = WallGeometry::mesh(flat_square());
  // Above triangle 0, 0.0707 m (in plane) from the diagonal: the diagonal is within range
  // (0.122 m) of the centre but is not a contact.
  for (const Vec3& c : {Vec3(0.6, 0.5, 0.1), Vec3(0.6, 0.5, -0.1)}) {
    const auto t = touches(w, c, 0.2);
    ASSERT_EQ(t.size(), 1u) << c.transpose();
    EXPECT_EQ(t[0].feature, 0u);
    EXPECT_NEAR(t[0].distance, 0.1, 1e-15);
    EXPECT_NEAR((t[0].point - Vec3(0.6, 0.5, 0)).norm(), 0.0, 1e-15);
  }
  const auto u = touches(w, Vec3(0.3, 0.6, 0.1), 0.2);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].feature, 1u);
}

TEST(WallMesh, SharedVertexGivesOneTouch) {
  const auto w = WallGeometry::mesh(flat_square());
  const auto t = touches(w, Vec3(-0.1, -0.1, 0.1), 0.5);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].point.norm(), 0.0, 1e-15);
  EXPECT_NEAR(t[0].distance, std::sqrt(0.03), 1e-15);
}

TEST(WallMesh, CubeCornerEdgeFace) {
  const auto w = WallGeometry::mesh(cube());
  EXPECT_EQ(w.feature_count(), 12u);
  EXPECT_NEAR(w.surface_area(), 6.0, 1e-14);
  // Corner (1,1,1) is shared by 6 triangles.
  auto t = touches(w, Vec3(1.1, 1.2, 1.3), 0.5);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR((t[0].point - Vec3(1, 1, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(t[0].distance, std::sqrt(0.14), 1e-15);
  // Corner (0,0,0) too, with both diagonals of some faces meeting there.
  t = touches(w, Vec3(-0.1, -0.1, -0.1), 0.5);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].point.norm(), 0.0, 1e-15);
  // Edge x = 1, z = 1, at y = 0.3.
  t = touches(w, Vec3(1.3, 0.3, 1.4), 0.6);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR((t[0].point - Vec3(1, 0.3, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t[0].normal - Vec3(0.6, 0, 0.8)).norm(), 0.0, 1e-12);
  // Face near an edge: the neighbour face's edge point is not a second contact.
  t = touches(w, Vec3(0.9, 0.5, 1.1), 0.2);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR((t[0].point - Vec3(0.9, 0.5, 1)).norm(), 0.0, 1e-15);
  EXPECT_GE(t[0].feature, 10u);  // one of the +z triangles
}

TEST(WallMesh, ConcaveValley) {
  // V-shaped valley z = |x|, x in [-1, 1], y in [0, 1], two triangles per side.
  std::vector<Tri> v;
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    v.push_back({a, b, c});
    v.push_back({a, c, d});
  };
  quad(Vec3(-1, 0, 1), Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(-1, 1, 1));
  quad(Vec3(0, 0, 0), Vec3(1, 0, 1), Vec3(1, 1, 1), Vec3(0, 1, 0));
  const auto w = WallGeometry::mesh(v);
  // In the valley both sides are genuine contacts (two face touches).
  auto t = touches(w, Vec3(0, 0.5, 0.5), 0.4);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[0].distance, std::sqrt(0.125), 1e-15);
  EXPECT_NEAR(t[1].distance, std::sqrt(0.125), 1e-15);
  // Up the right slope: the left side's closest point is the valley line, which lies on the
  // right side too, closer points exist there: one contact.
  t = touches(w, Vec3(0.8, 0.5, 0.6), 1.1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].distance, 0.2 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR((t[0].point - Vec3(0.7, 0.5, 0.7)).norm(), 0.0, 1e-15);
}

TEST(WallMesh, DuplicateFacetGivesOneTouch) {
  auto tris = flat_square();
  tris.push_back(tris[0]);  // STL files sometimes repeat facets
  const auto w = WallGeometry::mesh(tris);
  const auto t = touches(w, Vec3(0.7, 0.2, 0.1), 0.2);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].feature, 0u);  // the lower index wins the tie
}

TEST(WallMesh, NonConformingJunction) {
  // Big triangle on the left; its right edge x = 1 is split by two triangles on the right whose
  // shared vertex (1, 0.5, 0) is not a vertex of the big one (a T-junction).
  const std::vector<Tri> tris{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
                              {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(1, 0.5, 0)},
                              {Vec3(1, 0.5, 0), Vec3(2, 0, 0), Vec3(2, 1, 0)},
                              {Vec3(1, 0.5, 0), Vec3(2, 1, 0), Vec3(1, 1, 0)}};
  const auto w = WallGeometry::mesh(tris);
  // Above the big triangle near the junction vertex: the right triangles' boundary points
  // (vertex (1, 0.5, 0) and points of x = 1) lie on the big triangle.
  auto t = touches(w, Vec3(0.95, 0.5, 0.05), 0.2);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].feature, 0u);
  // Right above the junction vertex: one touch.
  t = touches(w, Vec3(1, 0.5, 0.05), 0.2);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR((t[0].point - Vec3(1, 0.5, 0)).norm(), 0.0, 1e-15);
}

TEST(WallMesh, RejectsDegenerateAndEmpty) {
  EXPECT_THROW(WallGeometry::mesh({}), std::invalid_argument);
  EXPECT_THROW(WallGeometry::mesh({{Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)}}),
               std::invalid_argument);
}

// --------------------------------------------------------------------- large mesh vs brute force

/// Independent closest point on a triangle: projection + barycentric test, else nearest edge.
/// Sets `interior` when the closest point is strictly inside.
Vec3 brute_closest(const Vec3& p, const Tri& t, bool& interior) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  const Vec3 q = p - (p - t[0]).dot(n) * n;
  const double a = (t[1] - q).cross(t[2] - q).dot(n);
  const double b = (t[2] - q).cross(t[0] - q).dot(n);
  const double c = (t[0] - q).cross(t[1] - q).dot(n);
  interior = a > 0 && b > 0 && c > 0;
  if (a >= 0 && b >= 0 && c >= 0) return q;
  Vec3 best = t[0];
  for (int i = 0; i < 3; ++i) {
    const Vec3& s = t[i];
    const Vec3& e = t[(i + 1) % 3];
    const double u = std::clamp((p - s).dot(e - s) / (e - s).squaredNorm(), 0.0, 1.0);
    const Vec3 r = s + u * (e - s);
    if ((p - r).squaredNorm() < (p - best).squaredNorm()) best = r;
  }
  return best;
}

/// Bumpy height field over [0, 2]^2 with n x n quads (2 n^2 triangles).
std::vector<Tri> terrain(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<double> z(static_cast<std::size_t>((n + 1) * (n + 1)));
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = 2.0 * i / n, y = 2.0 * j / n;
      z[static_cast<std::size_t>(j * (n + 1) + i)] =
          0.2 * std::sin(3.0 * x) * std::cos(2.0 * y) + jitter(rng);
    }
  }
  auto vtx = [&](int i, int j) {
    return Vec3(2.0 * i / n, 2.0 * j / n, z[static_cast<std::size_t>(j * (n + 1) + i)]);
  };
  std::vector<Tri> t;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      t.push_back({vtx(i, j), vtx(i + 1, j), vtx(i + 1, j + 1)});
      t.push_back({vtx(i, j), vtx(i + 1, j + 1), vtx(i, j + 1)});
    }
  }
  return t;
}

TEST(WallMesh, LargeMeshMatchesBruteForce) {
  const auto tris = terrain(50);  // 5000 facets
  ASSERT_EQ(tris.size(), 5000u);
  auto w = WallGeometry::mesh(tris);
  // Move it and compare in the moved frame: the grid stays in the local frame.
  const Vec3 shift(10.0, -3.0, 0.5), pivot(1.0, 1.0, 0.0);
  const Quat rot(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  w.rotate_about(pivot, rot);
  w.translate(shift);
  auto moved = [&](const Vec3& x) { return Vec3(rot * (x - pivot) + pivot + shift); };

  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(-0.2, 2.2), uz(-0.5, 0.6), ur(0.02, 0.25);
  int hits = 0, multi = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 c(ux(rng), ux(rng), uz(rng));
    const double range = ur(rng);
    double best = std::numeric_limits<double>::infinity();
    std::vector<double> dist(tris.size());
    std::vector<bool> interior(tris.size());
    for (std::size_t f = 0; f < tris.size(); ++f) {
      bool in = false;
      dist[f] = (c - brute_closest(c, tris[f], in)).norm();
      interior[f] = in;
      best = std::min(best, dist[f]);
    }
    const auto t = touches(w, moved(c), range);
    ASSERT_EQ(t.empty(), !(best < range)) << "centre " << c.transpose() << " best " << best;
    if (t.empty()) continue;
    ++hits;
    multi += t.size() > 1 ? 1 : 0;
    EXPECT_NEAR(t[0].distance, best, 1e-12);
    for (const WallTouch& x : t) {
      ASSERT_LT(x.feature, tris.size());
      EXPECT_NEAR(x.distance, dist[x.feature], 1e-12);
      EXPECT_LT(x.distance, range);
      EXPECT_NEAR((moved(c) - x.point).norm(), x.distance, 1e-12);
      EXPECT_NEAR(x.normal.norm(), 1.0, 1e-12);
    }
    // Every facet whose closest point is strictly interior (a genuine local minimum) is reported.
    for (std::size_t f = 0; f < tris.size(); ++f) {
      if (!interior[f] || !(dist[f] < range - 1e-12)) continue;
      const bool found = std::any_of(t.begin(), t.end(), [&](const WallTouch& x) {
        return x.feature == f;
      });
      EXPECT_TRUE(found) << "facet " << f << " at " << dist[f] << " missing for " << c.transpose();
    }
  }
  EXPECT_GT(hits, 300);  // the sample really exercises the mesh
  EXPECT_GT(multi, 0);
}

}  // namespace
}  // namespace ballast
