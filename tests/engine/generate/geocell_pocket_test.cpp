// Geocell pocket (seed 002, "Geocell"): the plan outline against closed forms, the spheres on the
// wall's mid-surface, the junction zones at the four corners, the seed's sphere count and bonds
// per sphere (31,551 spheres, 90,747 bonds), and determinism.

#include "engine/generate/geocell_pocket.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ballast {
namespace {

// Seed 002: 375 (L, x) x 255 (W, y) x 100 (D, z) mm, 2 mm spheres, wall 2.1 mm, junction 4 mm.
constexpr double length = 0.375, width = 0.255, height = 0.100;
constexpr double a = 0.5 * length, b = 0.5 * width;
constexpr double radius = 1.0e-3, wall = 2.1e-3, seam = 4.0e-3, seam_length = 10.5e-3;
constexpr double seed_spheres = 31551.0, seed_bonds = 90747.0;
const Vec3 center(0.225, 0.175, 0.0);

GeocellPocketRequest seed_pocket(double p = 1.5) {
  GeocellPocketRequest q;
  q.center = center;
  q.length = length;
  q.width = width;
  q.height = height;
  q.sphere_radius = radius;
  q.wall_thickness = wall;
  q.junction_length = seam_length;
  q.junction_thickness = seam;
  q.shape_exponent = p;
  return q;
}

// Distance of a plan point (relative to the centre) from |x/a|^p + |y/b|^p = 1, to first order:
// |F| / |grad F|, exact enough for points micrometres from the curve.
double implicit_distance(const Vec2& x, double p) {
  const double f = std::pow(std::abs(x.x()) / a, p) + std::pow(std::abs(x.y()) / b, p) - 1.0;
  const Vec2 g(p / a * std::pow(std::abs(x.x()) / a, p - 1.0), p / b * std::pow(std::abs(x.y()) / b, p - 1.0));
  return std::abs(f) / g.norm();
}

// The outline sampled by its explicit branches y(x) and x(y), independent of PocketOutline.
std::vector<Vec2> dense_outline(double p) {
  std::vector<Vec2> pts;
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const double other = std::pow(1.0 - std::pow(u, p), 1.0 / p);
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) {
        pts.emplace_back(sx * a * u, sy * b * other);
        pts.emplace_back(sx * a * other, sy * b * u);
      }
  }
  return pts;
}

// Signed distance (positive outside) of a plan point from the dense outline.
double outline_distance(const std::vector<Vec2>& outline, const Vec2& x, double p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : outline) best = std::min(best, (q - x).squaredNorm());
  const double f = std::pow(std::abs(x.x()) / a, p) + std::pow(std::abs(x.y()) / b, p) - 1.0;
  return f > 0.0 ? std::sqrt(best) : -std::sqrt(best);
}

TEST(GeocellOutline, PerimeterMatchesTheDiamondAndTheEllipse) {
  // p = 1: four straight sides of length sqrt(a^2 + b^2).
  EXPECT_NEAR(PocketOutline(a, b, 1.0).perimeter(), 4.0 * std::hypot(a, b), 1e-9);
  // p = 2: Ramanujan's second approximation (relative error ~ h^5 / 2^17 here, below 1e-9).
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  const double ramanujan = pi * (a + b) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h)));
  EXPECT_NEAR(PocketOutline(a, b, 2.0).perimeter(), ramanujan, 1e-8);
}

TEST(GeocellOutline, InsideTheBoxAndTouchingItAtTheFourJunctions) {
  const PocketOutline o(a, b, 1.5);
  const double quarter = 0.25 * o.perimeter();
  for (int k = 0; k < 4000; ++k) {
    const Vec2 x = o.point(o.perimeter() * k / 4000.0);
    EXPECT_LE(std::abs(x.x()), a * (1.0 + 1e-12));
    EXPECT_LE(std::abs(x.y()), b * (1.0 + 1e-12));
    EXPECT_LT(implicit_distance(x, 1.5), 1e-8);
  }
  const Vec2 junctions[4] = {{a, 0.0}, {0.0, b}, {-a, 0.0}, {0.0, -b}};
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT((o.point(j * quarter) - junctions[j]).norm(), 1e-12) << "junction " << j;
    // The outward normal there points along the axis, away from the centre.
    EXPECT_GT(o.normal(j * quarter).dot(junctions[j].normalized()), 1.0 - 1e-9) << "junction " << j;
  }
}

TEST(GeocellPocket, SpheresLieOnTheMidSurfaceInsideTheBox) {
  const GeocellPocket g = generate_geocell_pocket(seed_pocket());
  const auto outline = dense_outline(1.5);
  std::size_t wall_spheres = 0, outer = 0;
  for (std::size_t i = 0; i < g.spheres.size(); ++i) {
    const Vec3 x = g.spheres[i].x - center;
    EXPECT_DOUBLE_EQ(g.spheres[i].radius, radius);
    // Bottom ring on the floor, top ring under the top edge.
    EXPECT_GE(x.z(), radius - 1e-12);
    EXPECT_LE(x.z(), height - radius + 1e-12);
    const Vec2 plan(x.x(), x.y());
    if (implicit_distance(plan, 1.5) < 1e-7) {
      ++wall_spheres;
      EXPECT_LE(std::abs(x.x()), a + 1e-12);
      EXPECT_LE(std::abs(x.y()), b + 1e-12);
      continue;
    }
    // Off the mid-surface: only the seam's outer layer, outside the wall, within the 4 mm seam
    // whose inner face is the wall's (the sphere's outer side at most seam - wall / 2 out).
    ++outer;
    EXPECT_TRUE(g.junction[i]) << "sphere " << i << " is off the mid-surface but not in a junction";
    const double d = outline_distance(outline, plan, 1.5);
    EXPECT_GT(d, wall / 2.0) << "sphere " << i;
    EXPECT_LE(d + radius, seam - wall / 2.0 + 1e-6) << "sphere " << i;
  }
  EXPECT_EQ(wall_spheres, static_cast<std::size_t>(g.rows * g.per_row));
  EXPECT_EQ(g.junction_layers, 2);
  EXPECT_GT(outer, 0u);
}

TEST(GeocellPocket, JunctionSpheresOnlyNearTheFourCorners) {
  const GeocellPocket g = generate_geocell_pocket(seed_pocket());
  const Vec2 corners[4] = {{a, 0.0}, {0.0, b}, {-a, 0.0}, {0.0, -b}};
  std::size_t count[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < g.spheres.size(); ++i) {
    const Vec2 plan = (g.spheres[i].x - center).head<2>();
    double nearest = std::numeric_limits<double>::infinity();
    int which = 0;
    for (int j = 0; j < 4; ++j) {
      const double d = (plan - corners[j]).norm();
      if (d < nearest) {
        nearest = d;
        which = j;
      }
    }
    if (!g.junction[i]) {
      // Outside the zones: more than half a zone length along the wall (the chord is shorter
      // than the arc by less than a spacing here).
      EXPECT_GT(nearest, 0.5 * seam_length - g.spacing) << "sphere " << i;
      continue;
    }
    // In a zone: within half a zone length of a corner along the wall, plus the seam thickness.
    EXPECT_LE(nearest, std::hypot(0.5 * seam_length, seam)) << "sphere " << i;
    ++count[which];
  }
  // Four equal zones (the quadrants mirror each other), each about zone length x height of wall
  // in two layers.
  const double per_zone = 2.0 * seam_length * height / (0.5 * std::sqrt(3.0) * g.spacing * g.spacing);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(count[j], count[0]);
    EXPECT_NEAR(static_cast<double>(count[j]), per_zone, 0.2 * per_zone) << "corner " << j;
  }
}

TEST(GeocellPocket, SameRequestSameSpheres) {
  const GeocellPocket g1 = generate_geocell_pocket(seed_pocket());
  const GeocellPocket g2 = generate_geocell_pocket(seed_pocket());
  ASSERT_EQ(g1.spheres.size(), g2.spheres.size());
  for (std::size_t i = 0; i < g1.spheres.size(); ++i) {
    EXPECT_EQ(g1.spheres[i].x, g2.spheres[i].x);
    EXPECT_EQ(g1.junction[i], g2.junction[i]);
  }
}

TEST(GeocellPocket, RejectsDimensionsThatDoNotFit) {
  auto q = seed_pocket();
  q.wall_thickness = 1.5e-3;  // thinner than one sphere
  EXPECT_THROW(generate_geocell_pocket(q), std::invalid_argument);
  q = seed_pocket();
  q.spacing = 2.0e-3;  // touching only: bonds at gap 0 would depend on round-off
  EXPECT_THROW(generate_geocell_pocket(q), std::invalid_argument);
  q = seed_pocket(0.8);  // concave star
  EXPECT_THROW(generate_geocell_pocket(q), std::invalid_argument);
  q = seed_pocket();
  q.junction_length = 0.3;  // zones would overlap
  EXPECT_THROW(generate_geocell_pocket(q), std::invalid_argument);
}

// The pocket through the scenario builder: one body, junction material in the zones, and the
// bonds installed at gap 0 by the cell-wall and junction laws.
spec::Scenario pocket_scenario() {
  spec::Scenario sc;
  sc.name = "pocket";
  sc.domain_lo = Vec3(0.0, 0.0, -0.01);
  sc.domain_hi = Vec3(0.45, 0.35, 0.12);
  sc.materials = {{"wall", 950.0}, {"seam", 950.0}};
  const std::pair<const char*, const char*> pairs[] = {{"wall", "wall"}, {"wall", "seam"}, {"seam", "seam"}};
  for (const auto& [ma, mb] : pairs) {
    spec::Contact c;
    c.material_a = ma;
    c.material_b = mb;
    c.emod = 1.5e6;
    c.friction = 0.18;
    sc.contacts.push_back(c);
    spec::Bond bond;
    bond.material_a = ma;
    bond.material_b = mb;
    bond.emod = std::string(mb) == "wall" ? 5.3e7 : 4.6e6;
    bond.tensile_strength = 8.7e6;
    bond.cohesion = 3.98e7;
    sc.bonds.push_back(bond);  // same_body_only: the pocket is one body
  }
  spec::GeocellPocketSource g;
  const auto q = seed_pocket();
  g.junction_material = "seam";
  g.center = q.center;
  g.length = q.length;
  g.width = q.width;
  g.height = q.height;
  g.sphere_radius = q.sphere_radius;
  g.wall_thickness = q.wall_thickness;
  g.junction_length = q.junction_length;
  g.junction_thickness = q.junction_thickness;
  g.shape_exponent = q.shape_exponent;
  spec::ParticleSource src;
  src.material = "wall";
  src.kind = g;
  sc.particles.push_back(src);
  return sc;
}

TEST(GeocellPocket, SeedSphereCountAndBondsPerSphere) {
  System sys;
  build_system(pocket_scenario(), sys);
  const std::size_t n = sys.particles.n_owned;
  EXPECT_NEAR(static_cast<double>(n), seed_spheres, 0.15 * seed_spheres);
  const BodyId body = sys.particles.body[0];
  EXPECT_GE(body, 0);
  std::size_t seam_spheres = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(sys.particles.body[i], body);
    seam_spheres += sys.particles.material[i] == 1 ? 1 : 0;
  }
  const GeocellPocket g = generate_geocell_pocket(seed_pocket());
  EXPECT_EQ(seam_spheres, static_cast<std::size_t>(std::count(g.junction.begin(), g.junction.end(), 1)));
  const double bonds = static_cast<double>(sys.install_bonds());
  const double per_sphere = bonds / static_cast<double>(n);
  EXPECT_NEAR(per_sphere, seed_bonds / seed_spheres, 0.15 * seed_bonds / seed_spheres);
  // A hexagonal monolayer has three bonds per sphere inside, two on the bottom and top rings
  // (each ring loses two of its six neighbours); the seam's outer layer adds its own ring
  // bonds and one to its twin. Independent count from the lattice's ring structure:
  const double rings = static_cast<double>(g.rows), per_ring = static_cast<double>(g.per_row);
  const double monolayer = per_ring * (3.0 * rings - 2.0);
  const double outer = static_cast<double>(g.spheres.size()) - rings * per_ring;
  EXPECT_GE(bonds, monolayer + outer);
  EXPECT_LE(bonds, monolayer + 4.0 * outer);
}

}  // namespace
}  // namespace ballast
