// Closest points, normals and distances of every wall primitive against hand-computed values,
// the one-contact rule on shared edges/vertices, and rigid motion.

#include "engine/walls/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace ballast {
namespace {

constexpr double eps = 1e-12;
constexpr std::uint32_t any_feature = 0xffffffffu;

std::vector<WallTouch> touches(const WallGeometry& w, const Vec3& c, double range) {
  std::vector<WallTouch> out(64);
  const int n = w.query(c, range, out.data(), static_cast<int>(out.size()));
  out.resize(static_cast<std::size_t>(n));
  return out;
}

void expect_vec(const Vec3& got, const Vec3& want, double tol = eps) {
  EXPECT_NEAR(got.x(), want.x(), tol) << "got " << got.transpose() << " want " << want.transpose();
  EXPECT_NEAR(got.y(), want.y(), tol) << "got " << got.transpose() << " want " << want.transpose();
  EXPECT_NEAR(got.z(), want.z(), tol) << "got " << got.transpose() << " want " << want.transpose();
}

/// Checks that the wall gives exactly one touch with the given values.
void expect_one(const WallGeometry& w, const Vec3& c, double range, const Vec3& point,
                double distance, std::uint32_t feature, double tol = eps) {
  const auto t = touches(w, c, range);
  ASSERT_EQ(t.size(), 1u) << "centre " << c.transpose();
  expect_vec(t[0].point, point, tol);
  EXPECT_NEAR(t[0].distance, distance, tol);
  if (feature != any_feature) {
    EXPECT_EQ(t[0].feature, feature);
  }
  EXPECT_LT(t[0].feature, w.feature_count());
  if (distance > 0.0) expect_vec(t[0].normal, (c - point) / distance, 1e-9);
  EXPECT_NEAR(t[0].normal.norm(), 1.0, 1e-12);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

// ------------------------------------------------------------------------------------ plane

TEST(WallPlane, ClosestPointAndSignedDistance) {
  const auto w = WallGeometry::plane(Vec3(0, 0, 1), Vec3(0, 0, 2));
  expect_one(w, Vec3(3, 4, 1.5), 1.0, Vec3(3, 4, 1), 0.5, 0);
  // Behind the plane: still a contact, normal +plane normal, negative distance.
  const auto t = touches(w, Vec3(1, 1, 0.2), 1.0);
  ASSERT_EQ(t.size(), 1u);
  expect_vec(t[0].point, Vec3(1, 1, 1));
  expect_vec(t[0].normal, Vec3(0, 0, 1));
  EXPECT_NEAR(t[0].distance, -0.8, eps);
  EXPECT_TRUE(touches(w, Vec3(0, 0, 3), 1.0).empty());
  EXPECT_TRUE(std::isinf(w.surface_area()));
  EXPECT_TRUE(std::isinf(w.lo().x()) && w.lo().x() < 0);
  EXPECT_TRUE(std::isinf(w.hi().z()) && w.hi().z() > 0);
  EXPECT_EQ(w.feature_count(), 1u);
}

TEST(WallPlane, TiltedPlane) {
  const auto w = WallGeometry::plane(Vec3::Zero(), Vec3(1, 1, 0));
  expect_one(w, Vec3(2, 0, 5), 2.0, Vec3(1, -1, 5), std::sqrt(2.0), 0);
}

TEST(WallPlane, RejectsZeroNormal) {
  EXPECT_THROW(WallGeometry::plane(Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
}

// ---------------------------------------------------------------------------------- polygon

WallGeometry square2() {
  return WallGeometry::polygon({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 2, 0), Vec3(0, 2, 0)});
}

TEST(WallPolygon, InteriorBothSides) {
  const auto w = square2();
  expect_one(w, Vec3(1, 0.5, 0.3), 1.0, Vec3(1, 0.5, 0), 0.3, 0);
  expect_one(w, Vec3(1, 0.5, -0.3), 1.0, Vec3(1, 0.5, 0), 0.3, 0);
  EXPECT_TRUE(touches(w, Vec3(1, 0.5, 0.3), 0.3).empty());  // distance < range is strict
  // A centre on the polygon takes the right-hand normal of the vertex order.
  const auto t = touches(w, Vec3(1, 1, 0), 0.1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].distance, 0.0);
  expect_vec(t[0].normal, Vec3(0, 0, 1));
}

TEST(WallPolygon, EdgeAndVertexRegions) {
  const auto w = square2();
  expect_one(w, Vec3(2.5, 1, 0.4), 1.0, Vec3(2, 1, 0), std::sqrt(0.41), 0);
  expect_one(w, Vec3(2.3, 2.4, 0.0), 1.0, Vec3(2, 2, 0), 0.5, 0);
  expect_one(w, Vec3(-0.3, -0.4, 1.2), 2.0, Vec3(0, 0, 0), 1.3, 0);
  // Just outside an edge: the boundary point, not the projection.
  expect_one(w, Vec3(2.0001, 1, 0.3), 1.0, Vec3(2, 1, 0), std::sqrt(1e-8 + 0.09), 0);
  EXPECT_TRUE(touches(w, Vec3(2.3, 2.4, 0.0), 0.499).empty());
}

TEST(WallPolygon, TiltedHexagon) {
  // Regular hexagon of circumradius 1 in the plane x = 3.
  std::vector<Vec3> v;
  for (int i = 0; i < 6; ++i) {
    const double a = pi / 3.0 * i;
    v.emplace_back(3.0, std::cos(a), std::sin(a));
  }
  const auto w = WallGeometry::polygon(v);
  expect_one(w, Vec3(3.5, 0.2, 0.1), 1.0, Vec3(3, 0.2, 0.1), 0.5, 0);
  // Beyond vertex (3, 1, 0) along +y.
  expect_one(w, Vec3(3.0, 1.5, 0.0), 1.0, Vec3(3, 1, 0), 0.5, 0);
  // Beyond the middle of the edge between angles 0 and 60 degrees.
  const Vec3 mid = 0.5 * (v[0] + v[1]);
  const Vec3 out = Vec3(0, mid.y(), mid.z()).normalized();
  expect_one(w, mid + 0.25 * out + Vec3(0.1, 0, 0), 1.0, mid, std::sqrt(0.0725), 0, 1e-12);
  EXPECT_NEAR(w.surface_area(), 1.5 * std::sqrt(3.0), 1e-12);
}

TEST(WallPolygon, ValidationMessages) {
  EXPECT_NE(error_of([] { WallGeometry::polygon({Vec3(0, 0, 0), Vec3(1, 0, 0)}); })
                .find("at least 3"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              WallGeometry::polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0.1), Vec3(0, 1, 0)});
            }).find("not planar"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              WallGeometry::polygon({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0.5, 0), Vec3(2, 2, 0),
                                     Vec3(0, 2, 0)});
            }).find("not convex"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              WallGeometry::polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)});
            }).find("zero area"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              WallGeometry::polygon({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
            }).find("coincide"),
            std::string::npos);
}

// -------------------------------------------------------------------------------------- box

TEST(WallBox, FacesEdgesCorners) {
  const auto w = WallGeometry::box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  EXPECT_EQ(w.feature_count(), 6u);
  EXPECT_NEAR(w.surface_area(), 22.0, 1e-12);
  expect_vec(w.lo(), Vec3(0, 0, 0));
  expect_vec(w.hi(), Vec3(1, 2, 3));
  expect_one(w, Vec3(0.5, 1, 3.2), 0.5, Vec3(0.5, 1, 3), 0.2, 5);
  expect_one(w, Vec3(-0.1, 1, 1.5), 0.5, Vec3(0, 1, 1.5), 0.1, 0);
  expect_one(w, Vec3(0.5, 2.25, 1.5), 0.5, Vec3(0.5, 2, 1.5), 0.25, 3);
  // Edge x = 1, y = 2: one touch although two faces reach it.
  expect_one(w, Vec3(1.3, 2.4, 1.5), 1.0, Vec3(1, 2, 1.5), 0.5, any_feature);
  // Corner: one touch although three faces reach it.
  expect_one(w, Vec3(-0.2, -0.2, -0.1), 0.5, Vec3(0, 0, 0), 0.3, any_feature);
  // Face near an edge: the neighbour's edge point is not a second contact.
  expect_one(w, Vec3(0.9, 1, 3.1), 0.2, Vec3(0.9, 1, 3), 0.1, 5);
}

TEST(WallBox, InsideCornerGivesThreeFacesClosestFirst) {
  const auto w = WallGeometry::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const auto t = touches(w, Vec3(0.1, 0.15, 0.05), 0.2);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].feature, 4u);  // -z at 0.05
  EXPECT_EQ(t[1].feature, 0u);  // -x at 0.1
  EXPECT_EQ(t[2].feature, 2u);  // -y at 0.15
  expect_vec(t[0].normal, Vec3(0, 0, 1));
  // max_out keeps the closest ones.
  WallTouch two[2];
  EXPECT_EQ(w.query(Vec3(0.1, 0.15, 0.05), 0.2, two, 2), 2);
  EXPECT_EQ(two[1].feature, 0u);
}

TEST(WallBox, RejectsInvertedBounds) {
  EXPECT_THROW(WallGeometry::box(Vec3(0, 0, 0), Vec3(1, -1, 1)), std::invalid_argument);
}

// ------------------------------------------------------------------------------------- disc

TEST(WallDisc, FaceRimAndAxis) {
  const auto w = WallGeometry::disc(Vec3(1, 1, 1), Vec3(0, 0, 3), 0.5);
  EXPECT_EQ(w.feature_count(), 1u);
  EXPECT_NEAR(w.surface_area(), pi * 0.25, 1e-12);
  expect_one(w, Vec3(1.2, 1.1, 1.3), 1.0, Vec3(1.2, 1.1, 1), 0.3, 0);
  expect_one(w, Vec3(1.2, 1.1, 0.6), 1.0, Vec3(1.2, 1.1, 1), 0.4, 0);
  expect_one(w, Vec3(1.8, 1, 1.4), 1.0, Vec3(1.5, 1, 1), 0.5, 0);
  expect_one(w, Vec3(1, 1, 0.7), 1.0, Vec3(1, 1, 1), 0.3, 0);  // on the axis
  expect_vec(w.lo(), Vec3(0.5, 0.5, 1));
  expect_vec(w.hi(), Vec3(1.5, 1.5, 1));
  // A centre on the disc takes the axis as normal.
  const auto t = touches(w, Vec3(1.1, 1, 1), 0.1);
  ASSERT_EQ(t.size(), 1u);
  expect_vec(t[0].normal, Vec3(0, 0, 1));
}

TEST(WallDisc, TiltedAxis) {
  const auto w = WallGeometry::disc(Vec3(0, 0, 0), Vec3(1, 1, 0), 1.0);
  const Vec3 a = Vec3(1, 1, 0).normalized();
  expect_one(w, 0.4 * a + Vec3(0, 0, 0.3), 1.0, Vec3(0, 0, 0.3), 0.4, 0);
  expect_one(w, Vec3(0, 0, 1.5), 1.0, Vec3(0, 0, 1), 0.5, 0);  // rim
  const double s = std::sqrt(0.5);
  expect_vec(w.lo(), Vec3(-s, -s, -1));
  expect_vec(w.hi(), Vec3(s, s, 1));
}

// ------------------------------------------------------------------------------------- cone

TEST(WallCone, SideApexAndBaseRim) {
  // Apex at the origin, opening along +z, 45 degree half angle, base at z = 1.
  const auto w = WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, true);
  EXPECT_EQ(w.feature_count(), 2u);
  EXPECT_NEAR(w.surface_area(), pi * std::sqrt(2.0) + pi, 1e-12);
  expect_one(w, Vec3(1, 0, 0), 1.0, Vec3(0.5, 0, 0.5), std::sqrt(0.5), 0);
  expect_one(w, Vec3(0, -1, 0), 1.0, Vec3(0, -0.5, 0.5), std::sqrt(0.5), 0);
  expect_one(w, Vec3(0, 0, -0.5), 1.0, Vec3(0, 0, 0), 0.5, 0);             // apex
  expect_one(w, Vec3(0.1, 0, -0.5), 1.0, Vec3(0, 0, 0), std::sqrt(0.26), 0);
  // Base rim: side and cap meet there, one touch.
  expect_one(w, Vec3(1.3, 0, 1.4), 1.0, Vec3(1, 0, 1), 0.5, 0);
  expect_one(w, Vec3(0.2, 0.3, 1.25), 0.3, Vec3(0.2, 0.3, 1), 0.25, 1);  // cap
}

TEST(WallCone, OutsideNearRimHasNoSpuriousCapEdge) {
  const auto w = WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, true);
  // Closest to the side (interior point); the rim point of the cap is farther and lies on the side.
  expect_one(w, Vec3(1.2, 0, 0.5), 0.6, Vec3(0.85, 0, 0.85), std::sqrt(2.0) * 0.35, 0);
}

TEST(WallCone, InsideCornerTouchesSideAndCap) {
  const auto w = WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, true);
  const auto t = touches(w, Vec3(0.8, 0, 0.9), 0.2);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].feature, 0u);
  expect_vec(t[0].point, Vec3(0.85, 0, 0.85));
  EXPECT_NEAR(t[0].distance, 0.1 / std::sqrt(2.0), eps);
  EXPECT_EQ(t[1].feature, 1u);
  expect_vec(t[1].point, Vec3(0.8, 0, 1));
  expect_vec(t[1].normal, Vec3(0, 0, -1));
}

TEST(WallCone, CentreOnAxisInside) {
  const auto w = WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, false);
  const auto t = touches(w, Vec3(0, 0, 0.5), 0.5);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].distance, std::sqrt(0.125), eps);
  const Vec3 p = t[0].point;
  EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.25, eps);  // some meridian, on the cone
  EXPECT_NEAR(p.z(), 0.25, eps);
  EXPECT_NEAR(t[0].normal.norm(), 1.0, eps);
  expect_vec(t[0].normal, (Vec3(0, 0, 0.5) - p) / t[0].distance);
  // Tiny offsets from the axis stay exact.
  const auto u = touches(w, Vec3(1e-300, 0, 0.5), 0.5);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NEAR(u[0].distance, std::sqrt(0.125), eps);
}

TEST(WallCone, TiltedAxis) {
  const auto w = WallGeometry::cone(Vec3(1, 2, 3), Vec3(0, 2, 0), 1.0, 1.0, false);
  expect_one(w, Vec3(2, 2, 3), 1.0, Vec3(1.5, 2.5, 3), std::sqrt(0.5), 0);
  expect_vec(w.lo(), Vec3(0, 2, 2));
  expect_vec(w.hi(), Vec3(2, 3, 4));
}

TEST(WallCone, RoundedTipIsASphericalCapTangentToTheSide) {
  // ISRM platen shape: 60 degree cone (half-angle 30), spherical tip of radius R. The apex is the
  // cap's foremost point; the cap centre sits R behind it on the axis.
  const double half = pi / 6.0, height = 2.0, radius = height * std::tan(half), r_tip = 0.5;
  const auto w = WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), radius, height, true, r_tip);
  EXPECT_EQ(w.feature_count(), 26u);  // 24 cap segments, side, base
  const Vec3 cap(0, 0, r_tip);
  // Straight ahead of the tip: the apex, exactly.
  expect_one(w, Vec3(0, 0, -1.0), 1.5, Vec3(0, 0, 0), 1.0, any_feature);
  // 20 and 45 degrees off the axis: the true sphere, to the polyline's half-segment angle of
  // 1.25 deg (distance within (1 - cos 1.25 deg) x max(R, distance) = 2.4e-4, normal 0.022).
  for (const double a : {20.0 * pi / 180.0, 45.0 * pi / 180.0}) {
    const Vec3 u(std::sin(a), 0, -std::cos(a));
    const auto t = touches(w, cap + (r_tip + 1.0) * u, 1.5);
    ASSERT_EQ(t.size(), 1u) << a;
    EXPECT_NEAR(t[0].distance, 1.0, 2.4e-4) << a;
    expect_vec(t[0].normal, u, 0.022);
  }
  // The side is tangent to the cap at polar angle 60 degrees: a point 0.3 off the side.
  const Vec3 tangent(r_tip * std::cos(half), 0, r_tip * (1.0 - std::sin(half)));
  const Vec3 along(std::sin(half), 0, std::cos(half)), out(std::cos(half), 0, -std::sin(half));
  const Vec3 on_side = tangent + 1.0 * along;
  expect_one(w, on_side + 0.3 * out, 0.5, on_side, 0.3, 24u, 1e-12);
  // Its base circle keeps the radius and comes R (1 / sin(half) - 1) = R nearer the apex.
  expect_one(w, Vec3(0.2, 0, height - r_tip + 0.25), 0.3, Vec3(0.2, 0, height - r_tip), 0.25, 25u, 1e-12);
  EXPECT_EQ(error_of([] { WallGeometry::cone(Vec3::Zero(), Vec3::UnitZ(), 0.1, 1.0, false, 1.0); }),
            "cone: tip_radius too large for the base radius");
  EXPECT_THROW(WallGeometry::cone(Vec3::Zero(), Vec3::UnitZ(), 1.0, 1.0, false, -0.1), std::invalid_argument);
}

// --------------------------------------------------------------------------------- cylinder

TEST(WallCylinder, SideInsideOutsideRim) {
  const auto w = WallGeometry::cylinder(Vec3(0, 0, 0), Vec3(0, 0, 2), 1.0, 2.0);
  EXPECT_EQ(w.feature_count(), 1u);
  EXPECT_NEAR(w.surface_area(), 4.0 * pi, 1e-12);
  expect_one(w, Vec3(0.5, 0, 1), 1.0, Vec3(1, 0, 1), 0.5, 0);
  expect_one(w, Vec3(0, 1.5, 0.5), 1.0, Vec3(0, 1, 0.5), 0.5, 0);
  expect_one(w, Vec3(0.3, 0.4, 0.5), 1.0, Vec3(0.6, 0.8, 0.5), 0.5, 0);
  expect_one(w, Vec3(1.3, 0, 2.4), 1.0, Vec3(1, 0, 2), 0.5, 0);  // open rim
  expect_vec(w.lo(), Vec3(-1, -1, 0));
  expect_vec(w.hi(), Vec3(1, 1, 2));
  // On the axis every point of a circle is closest; one touch at the right distance.
  const auto t = touches(w, Vec3(0, 0, 1), 1.1);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].distance, 1.0, eps);
  EXPECT_NEAR(t[0].point.z(), 1.0, eps);
  EXPECT_TRUE(touches(w, Vec3(0, 0, 1), 1.0).empty());
}

TEST(WallCylinder, TiltedBounds) {
  const auto w = WallGeometry::cylinder(Vec3(0, 0, 0), Vec3(1, 0, 0), 1.0, 2.0);
  expect_vec(w.lo(), Vec3(0, -1, -1));
  expect_vec(w.hi(), Vec3(2, 1, 1));
  expect_one(w, Vec3(1, 0, 1.25), 1.0, Vec3(1, 0, 1), 0.25, 0);
}

TEST(WallRevolution, ValidatesArguments) {
  EXPECT_THROW(WallGeometry::cylinder(Vec3::Zero(), Vec3::Zero(), 1, 1), std::invalid_argument);
  EXPECT_THROW(WallGeometry::cone(Vec3::Zero(), Vec3::UnitZ(), 1, -1, true), std::invalid_argument);
  EXPECT_THROW(WallGeometry::disc(Vec3::Zero(), Vec3::UnitZ(), 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------- rigid motion

TEST(WallMotion, TranslateMovesEveryKind) {
  const Vec3 d(0.3, -1.2, 2.5);
  const Vec3 c(1.3, 0.1, 1.4);
  std::vector<WallGeometry> walls{
      WallGeometry::plane(Vec3(0, 0, 1), Vec3(0, 0, 1)),
      WallGeometry::box(Vec3(0, 0, 0), Vec3(1, 1, 1)),
      WallGeometry::cone(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 1.0, true),
      WallGeometry::mesh({{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 2)}}),
  };
  for (auto& w : walls) {
    const auto before = touches(w, c, 1.0);
    const Vec3 lo = w.lo();
    ASSERT_FALSE(before.empty());
    w.translate(d);
    w.translate(Vec3::Zero());
    const auto after = touches(w, c + d, 1.0);
    ASSERT_EQ(after.size(), before.size());
    for (std::size_t i = 0; i < after.size(); ++i) {
      expect_vec(after[i].point, before[i].point + d, 1e-12);
      expect_vec(after[i].normal, before[i].normal, 1e-12);
      EXPECT_NEAR(after[i].distance, before[i].distance, 1e-12);
      EXPECT_EQ(after[i].feature, before[i].feature);
    }
    if (std::isfinite(lo.x())) expect_vec(w.lo(), lo + d, 1e-12);
    // The old place is empty now (except the infinite plane, which still reaches c).
    if (w.kind() != WallGeometry::Kind::plane) {
      EXPECT_TRUE(touches(w, c, 1.0).empty());
    }
  }
}

TEST(WallMotion, RotateAbout) {
  auto w = WallGeometry::box(Vec3(0, 0, 0), Vec3(2, 1, 1));
  // Quarter turn about z through the origin: the box becomes [-1, 0] x [0, 2] x [0, 1].
  w.rotate_about(Vec3::Zero(), Quat(Eigen::AngleAxisd(pi / 2, Vec3::UnitZ())));
  expect_vec(w.lo(), Vec3(-1, 0, 0), 1e-12);
  expect_vec(w.hi(), Vec3(0, 2, 1), 1e-12);
  const auto t = touches(w, Vec3(-0.5, 2.3, 0.5), 0.5);
  ASSERT_EQ(t.size(), 1u);
  expect_vec(t[0].point, Vec3(-0.5, 2, 0.5), 1e-12);
  expect_vec(t[0].normal, Vec3(0, 1, 0), 1e-12);
  EXPECT_EQ(t[0].feature, 1u);  // the former +x face

  auto p = WallGeometry::plane(Vec3(0, 0, 1), Vec3(0, 0, 1));
  p.rotate_about(Vec3(0, 0, 0), Quat(Eigen::AngleAxisd(pi / 2, Vec3::UnitX())));
  // +z normal becomes -y, the point (0, 0, 1) becomes (0, -1, 0).
  const auto u = touches(p, Vec3(3, -1.5, 2), 1.0);
  ASSERT_EQ(u.size(), 1u);
  expect_vec(u[0].normal, Vec3(0, -1, 0), 1e-12);
  EXPECT_NEAR(u[0].distance, 0.5, 1e-12);

  auto c = WallGeometry::cylinder(Vec3(0, 0, 0), Vec3(0, 0, 1), 1.0, 2.0);
  c.rotate_about(Vec3(0, 0, 1), Quat(Eigen::AngleAxisd(pi / 2, Vec3::UnitY())));
  // Axis now along +x through (−1, 0, 1) .. (1, 0, 1).
  expect_vec(c.lo(), Vec3(-1, -1, 0), 1e-12);
  expect_vec(c.hi(), Vec3(1, 1, 2), 1e-12);
  const auto v = touches(c, Vec3(0.5, 0, 1.25), 1.0);
  ASSERT_EQ(v.size(), 1u);
  expect_vec(v[0].point, Vec3(0.5, 0, 2), 1e-12);
}

}  // namespace
}  // namespace ballast
