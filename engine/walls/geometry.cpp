#include "engine/walls/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace ballast {

namespace {

using Vec2 = Eigen::Vector2d;

constexpr double inf = std::numeric_limits<double>::infinity();

/// Where on a feature its closest point lies; the order is the preference on distance ties.
enum Region : std::uint8_t { region_face = 0, region_edge = 1, region_vertex = 2 };

bool finite(const Vec3& v) { return v.allFinite(); }

std::string fmt(const Vec3& v) {
  std::ostringstream s;
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}

/// Closest point of a segment [a, b] to p; sets t in [0, 1].
Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double& t) {
  const Vec3 ab = b - a;
  t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return a + t * ab;
}

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5), with the
/// Voronoi region it falls in.
Region closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& q) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    q = a;
    return region_vertex;
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    q = b;
    return region_vertex;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    q = a + (d1 / (d1 - d3)) * ab;
    return region_edge;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    q = c;
    return region_vertex;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    q = a + (d2 / (d2 - d6)) * ac;
    return region_edge;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    q = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    return region_edge;
  }
  const double denom = 1.0 / (va + vb + vc);
  q = a + ab * (vb * denom) + ac * (vc * denom);
  return region_face;
}

/// Closest point of a 2D segment [a, b] to p, with the region (0: interior, 1: at a, 2: at b).
int closest_on_segment_2d(const Vec2& p, const Vec2& a, const Vec2& b, Vec2& q) {
  const Vec2 ab = b - a;
  const double t = (p - a).dot(ab) / ab.squaredNorm();
  if (t <= 0.0) {
    q = a;
    return 1;
  }
  if (t >= 1.0) {
    q = b;
    return 2;
  }
  q = a + t * ab;
  return 0;
}

/// Rotation taking +z to the unit vector a (avoids Quat::FromTwoVectors, whose SVD fallback is
/// heavy and only needed for the antiparallel case handled here directly).
Quat rotation_from_z(const Vec3& a) {
  if (a.z() < -1.0 + 1e-12) return Quat(0.0, 1.0, 0.0, 0.0);  // half turn about x
  return Quat(1.0 + a.z(), -a.y(), a.x(), 0.0).normalized();
}

Vec3 checked_axis(const Vec3& axis, const char* what) {
  const double n = axis.norm();
  if (!finite(axis) || !(n > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": axis must be a finite non-zero vector, got " +
                                fmt(axis));
  }
  return axis / n;
}

void check_positive(double v, const char* what, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": " + name + " must be finite and > 0, got " +
                                std::to_string(v));
  }
}

}  // namespace

/// A touch in the local frame before the one-contact rule.
struct WallGeometry::Candidate {
  Vec3 point;
  Vec3 normal;
  double distance;
  std::uint32_t feature;
  std::uint8_t region;
  // Bounding sphere of the feature (inflated by the tolerance) so the one-contact rule can skip
  // far-apart pairs without touching the feature data; reach2 = inf means "always test".
  Vec3 centre;
  double reach2;
};

// ---------------------------------------------------------------------------------------------
// Construction

WallGeometry WallGeometry::plane(const Vec3& point, const Vec3& normal) {
  if (!finite(point)) throw std::invalid_argument("plane: point must be finite, got " + fmt(point));
  WallGeometry w;
  w.kind_ = Kind::plane;
  w.plane_normal_ = checked_axis(normal, "plane");
  w.offset_ = point;
  w.finish_setup();
  return w;
}

void WallGeometry::add_polygon(const std::vector<Vec3>& v) {
  const std::size_t n = v.size();
  if (n < 3) {
    throw std::invalid_argument("polygon: needs at least 3 vertices, got " + std::to_string(n));
  }
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(v[i])) {
      throw std::invalid_argument("polygon: vertex " + std::to_string(i) + " is not finite");
    }
    centre += v[i];
  }
  centre /= static_cast<double>(n);
  double size = 0.0;
  for (const Vec3& p : v) size = std::max(size, (p - centre).norm());
  // Newell's normal: robust for any planar polygon, twice the area in length.
  Vec3 newell = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    newell += (v[i] - centre).cross(v[(i + 1) % n] - centre);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if ((v[(i + 1) % n] - v[i]).norm() <= 1e-12 * size) {
      throw std::invalid_argument("polygon: vertices " + std::to_string(i) + " and " +
                                  std::to_string((i + 1) % n) + " coincide at " + fmt(v[i]));
    }
  }
  if (!(newell.norm() > 1e-12 * size * size)) {
    throw std::invalid_argument("polygon: zero area (collinear vertices)");
  }
  const Vec3 normal = newell.normalized();
  const double tol = 1e-9 * size;
  for (std::size_t i = 0; i < n; ++i) {
    const double off = (v[i] - centre).dot(normal);
    if (std::abs(off) > tol) {
      std::ostringstream s;
      s << "polygon: not planar, vertex " << i << ' ' << fmt(v[i]) << " is " << off
        << " m off the best-fit plane";
      throw std::invalid_argument(s.str());
    }
  }
  // Convex and simple: every vertex lies on the inner side of every edge.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 e = v[(i + 1) % n] - v[i];
    for (std::size_t j = 0; j < n; ++j) {
      if (e.cross(v[j] - v[i]).dot(normal) < -tol * e.norm()) {
        throw std::invalid_argument("polygon: not convex, vertex " + std::to_string(j) +
                                    " lies outside edge " + std::to_string(i) + "-" +
                                    std::to_string((i + 1) % n));
      }
    }
  }
  polygons_.push_back(Polygon{static_cast<std::uint32_t>(poly_vertices_.size()),
                              static_cast<std::uint32_t>(n), normal});
  poly_vertices_.insert(poly_vertices_.end(), v.begin(), v.end());
}

WallGeometry WallGeometry::polygon(std::vector<Vec3> vertices) {
  WallGeometry w;
  w.kind_ = Kind::polygons;
  w.add_polygon(vertices);
  w.finish_setup();
  return w;
}

WallGeometry WallGeometry::box(const Vec3& lo, const Vec3& hi) {
  if (!finite(lo) || !finite(hi) || !(lo.array() < hi.array()).all()) {
    throw std::invalid_argument("box: need finite lo < hi in every component, got lo " + fmt(lo) +
                                " hi " + fmt(hi));
  }
  const Vec3 d = hi - lo;
  const Vec3 dx(d.x(), 0, 0), dy(0, d.y(), 0), dz(0, 0, d.z());
  // Rectangle p, p+u, p+u+v, p+v has right-hand normal u x v: chosen outward.
  auto rect = [](const Vec3& p, const Vec3& u, const Vec3& v) {
    return std::vector<Vec3>{p, p + u, p + u + v, p + v};
  };
  WallGeometry w;
  w.kind_ = Kind::polygons;
  w.add_polygon(rect(lo, dz, dy));                                   // -x
  w.add_polygon(rect(Vec3(hi.x(), lo.y(), lo.z()), dy, dz));         // +x
  w.add_polygon(rect(lo, dx, dz));                                   // -y
  w.add_polygon(rect(Vec3(lo.x(), hi.y(), lo.z()), dz, dx));         // +y
  w.add_polygon(rect(lo, dy, dx));                                   // -z
  w.add_polygon(rect(Vec3(lo.x(), lo.y(), hi.z()), dx, dy));         // +z
  w.finish_setup();
  return w;
}

WallGeometry WallGeometry::mesh(std::vector<std::array<Vec3, 3>> triangles) {
  if (triangles.empty()) throw std::invalid_argument("mesh: no triangles");
  WallGeometry w;
  w.kind_ = Kind::triangles;
  w.triangles_.reserve(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    if (!finite(t[0]) || !finite(t[1]) || !finite(t[2])) {
      throw std::invalid_argument("mesh: triangle " + std::to_string(i) + " is not finite");
    }
    const Vec3 cr = (t[1] - t[0]).cross(t[2] - t[0]);
    const double longest = std::max({(t[1] - t[0]).squaredNorm(), (t[2] - t[1]).squaredNorm(),
                                     (t[0] - t[2]).squaredNorm()});
    if (!(cr.norm() > 1e-12 * longest)) {
      throw std::invalid_argument("mesh: triangle " + std::to_string(i) + " is degenerate " +
                                  fmt(t[0]) + " " + fmt(t[1]) + " " + fmt(t[2]));
    }
    w.triangles_.push_back(Triangle{t[0], t[1], t[2], cr.normalized(), Vec3::Zero(), 0.0});
  }
  w.finish_setup();
  return w;
}

WallGeometry WallGeometry::revolution(const Vec3& origin, const Vec3& axis,
                                      std::vector<Vec2> profile) {
  WallGeometry w;
  w.kind_ = Kind::revolution;
  w.offset_ = origin;
  w.orient_ = rotation_from_z(axis);
  w.profile_ = std::move(profile);
  w.finish_setup();
  return w;
}

WallGeometry WallGeometry::disc(const Vec3& center, const Vec3& axis, double radius) {
  if (!finite(center)) throw std::invalid_argument("disc: center must be finite");
  check_positive(radius, "disc", "radius");
  return revolution(center, checked_axis(axis, "disc"), {Vec2(0, 0), Vec2(radius, 0)});
}

WallGeometry WallGeometry::cone(const Vec3& apex, const Vec3& axis, double radius, double height,
                                bool capped, double tip_radius) {
  if (!finite(apex)) throw std::invalid_argument("cone: apex must be finite");
  check_positive(radius, "cone", "radius");
  check_positive(height, "cone", "height");
  if (!(tip_radius >= 0.0) || !std::isfinite(tip_radius))
    throw std::invalid_argument("cone: tip_radius must be finite and >= 0");
  std::vector<Vec2> profile{Vec2(0, 0)};
  double base_z = height;
  if (tip_radius > 0.0) {
    // Cap centre on the axis at tip_radius; it meets the side where the side's normal points
    // at it: polar angle 90 deg - half-angle from the axis.
    const double half = std::atan2(radius, height);
    const double arc = 0.5 * pi - half;
    constexpr int segments = 24;
    for (int k = 1; k <= segments; ++k) {
      const double t = arc * k / segments;
      profile.emplace_back(tip_radius * std::sin(t), tip_radius * (1.0 - std::cos(t)));
    }
    const Vec2 tangent = profile.back();
    if (!(tangent.x() < radius))
      throw std::invalid_argument("cone: tip_radius too large for the base radius");
    base_z = tangent.y() + (radius - tangent.x()) * height / radius;
  }
  profile.emplace_back(radius, base_z);
  if (capped) profile.emplace_back(0, base_z);
  return revolution(apex, checked_axis(axis, "cone"), std::move(profile));
}

WallGeometry WallGeometry::cylinder(const Vec3& base, const Vec3& axis, double radius,
                                    double height) {
  if (!finite(base)) throw std::invalid_argument("cylinder: base must be finite");
  check_positive(radius, "cylinder", "radius");
  check_positive(height, "cylinder", "height");
  return revolution(base, checked_axis(axis, "cylinder"), {Vec2(radius, 0), Vec2(radius, height)});
}

void WallGeometry::finish_setup() {
  rot_ = orient_.toRotationMatrix();
  double size = 0.0;
  switch (kind_) {
    case Kind::plane:
      area_ = inf;
      size = 1.0;
      break;
    case Kind::polygons: {
      // Local origin at the centre of the bounds keeps local coordinates small (precision).
      Vec3 lo = poly_vertices_[0], hi = lo;
      for (const Vec3& p : poly_vertices_) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const Vec3 centre = 0.5 * (lo + hi);
      for (Vec3& p : poly_vertices_) p -= centre;
      offset_ = centre;
      size = (hi - lo).norm();
      area_ = 0.0;
      for (const Polygon& poly : polygons_) {
        Vec3 s = Vec3::Zero();
        for (std::uint32_t i = 0; i < poly.count; ++i) {
          s += poly_vertices_[poly.first + i].cross(
              poly_vertices_[poly.first + (i + 1) % poly.count]);
        }
        area_ += 0.5 * std::abs(s.dot(poly.normal));
      }
      break;
    }
    case Kind::triangles: {
      Vec3 lo = triangles_[0].a, hi = lo;
      for (const Triangle& t : triangles_) {
        lo = lo.cwiseMin(t.a).cwiseMin(t.b).cwiseMin(t.c);
        hi = hi.cwiseMax(t.a).cwiseMax(t.b).cwiseMax(t.c);
      }
      const Vec3 centre = 0.5 * (lo + hi);
      area_ = 0.0;
      for (Triangle& t : triangles_) {
        t.a -= centre;
        t.b -= centre;
        t.c -= centre;
        area_ += 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
        t.centre = (t.a + t.b + t.c) / 3.0;
        t.radius = std::sqrt(std::max({(t.a - t.centre).squaredNorm(),
                                       (t.b - t.centre).squaredNorm(),
                                       (t.c - t.centre).squaredNorm()}));
      }
      offset_ = centre;
      size = (hi - lo).norm();
      build_grid();
      break;
    }
    case Kind::revolution:
      area_ = 0.0;
      for (std::size_t i = 0; i + 1 < profile_.size(); ++i) {
        const Vec2& p = profile_[i];
        const Vec2& q = profile_[i + 1];
        area_ += pi * (p.x() + q.x()) * (q - p).norm();  // frustum lateral area
        size = std::max({size, p.norm(), q.norm()});
      }
      break;
  }
  tol_ = 1e-9 * std::max(size, 1e-6);
  refresh_bounds();
}

void WallGeometry::build_grid() {
  const std::size_t n = triangles_.size();
  Vec3 lo = Vec3::Constant(inf), hi = Vec3::Constant(-inf);
  double mean_extent = 0.0;
  for (const Triangle& t : triangles_) {
    const Vec3 tlo = t.a.cwiseMin(t.b).cwiseMin(t.c);
    const Vec3 thi = t.a.cwiseMax(t.b).cwiseMax(t.c);
    lo = lo.cwiseMin(tlo);
    hi = hi.cwiseMax(thi);
    mean_extent += (thi - tlo).maxCoeff();
  }
  mean_extent /= static_cast<double>(n);
  // Cells about the size of a facet, but never more than ~8 cells per facet in total.
  double h = std::max(mean_extent, 1e-9 * (hi - lo).maxCoeff());
  const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
  constexpr int max_dim = 65535;  // cell coordinates are stored as 16 bits
  std::array<int, 3> dims{};
  for (;;) {
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) {
      dims[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / h)));
      cells *= dims[k];
    }
    if (cells <= max_cells && std::max({dims[0], dims[1], dims[2]}) <= max_dim) break;
    h *= 1.25;
  }
  Grid& g = grid_;
  g.origin = lo;
  g.inv_cell = 1.0 / h;
  g.dims = dims;
  auto cell_of = [&](const Vec3& p) {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      c[k] = std::clamp(static_cast<int>(std::floor((p[k] - lo[k]) * g.inv_cell)), 0, dims[k] - 1);
    }
    return c;
  };
  const std::size_t cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  auto index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i;
  };
  g.cell_start.assign(cells + 1, 0);
  std::vector<std::array<int, 3>> tri_lo(n), tri_hi(n);
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& tr = triangles_[t];
    tri_lo[t] = cell_of(tr.a.cwiseMin(tr.b).cwiseMin(tr.c));
    tri_hi[t] = cell_of(tr.a.cwiseMax(tr.b).cwiseMax(tr.c));
    for (int k = tri_lo[t][2]; k <= tri_hi[t][2]; ++k)
      for (int j = tri_lo[t][1]; j <= tri_hi[t][1]; ++j)
        for (int i = tri_lo[t][0]; i <= tri_hi[t][0]; ++i) ++g.cell_start[index(i, j, k) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.items.resize(g.cell_start[cells]);
  std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t t = 0; t < n; ++t) {
    const GridItem item{static_cast<std::uint32_t>(t),
                        {static_cast<std::uint16_t>(tri_lo[t][0]),
                         static_cast<std::uint16_t>(tri_lo[t][1]),
                         static_cast<std::uint16_t>(tri_lo[t][2])}};
    for (int k = tri_lo[t][2]; k <= tri_hi[t][2]; ++k)
      for (int j = tri_lo[t][1]; j <= tri_hi[t][1]; ++j)
        for (int i = tri_lo[t][0]; i <= tri_hi[t][0]; ++i) g.items[fill[index(i, j, k)]++] = item;
  }
}

// ---------------------------------------------------------------------------------------------
// Motion and bounds

void WallGeometry::translate(const Vec3& d) {
  offset_ += d;
  lo_ += d;
  hi_ += d;
}

void WallGeometry::rotate_about(const Vec3& center, const Quat& q) {
  const Quat u = q.normalized();
  orient_ = (u * orient_).normalized();
  rot_ = orient_.toRotationMatrix();
  offset_ = u * (offset_ - center) + center;
  refresh_bounds();
}

void WallGeometry::refresh_bounds() {
  lo_ = Vec3::Constant(inf);
  hi_ = Vec3::Constant(-inf);
  auto grow = [this](const Vec3& local) {
    const Vec3 p = to_world_point(local);
    lo_ = lo_.cwiseMin(p);
    hi_ = hi_.cwiseMax(p);
  };
  switch (kind_) {
    case Kind::plane:
      lo_ = Vec3::Constant(-inf);
      hi_ = Vec3::Constant(inf);
      break;
    case Kind::polygons:
      for (const Vec3& p : poly_vertices_) grow(p);
      break;
    case Kind::triangles:
      for (const Triangle& t : triangles_) {
        grow(t.a);
        grow(t.b);
        grow(t.c);
      }
      break;
    case Kind::revolution: {
      // The extent of a circle of radius rho along x_k is rho * |(e1_k, e2_k)| with e1, e2 the
      // world images of the local x and y axes (not sqrt(1 - a_k^2): that cancels badly). It is
      // linear in (rho, z), so the profile vertices bound the whole surface exactly.
      const Vec3 a = rot_.col(2);
      const Vec3 half =
          (rot_.col(0).cwiseAbs2() + rot_.col(1).cwiseAbs2()).cwiseSqrt();
      for (const Vec2& p : profile_) {
        const Vec3 c = offset_ + p.y() * a;
        lo_ = lo_.cwiseMin(c - p.x() * half);
        hi_ = hi_.cwiseMax(c + p.x() * half);
      }
      break;
    }
  }
}

Vec3 WallGeometry::lo() const { return lo_; }
Vec3 WallGeometry::hi() const { return hi_; }
double WallGeometry::surface_area() const { return area_; }

std::size_t WallGeometry::feature_count() const {
  switch (kind_) {
    case Kind::plane: return 1;
    case Kind::polygons: return polygons_.size();
    case Kind::triangles: return triangles_.size();
    case Kind::revolution: return profile_.size() - 1;
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Query

void WallGeometry::collect(const Vec3& c, double range, std::vector<Candidate>& cand) const {
  const double range2 = range * range;
  // Two-sided flat features: the normal points to the centre, or along the feature normal when
  // the centre lies on the feature.
  auto push = [&](const Vec3& q, double d2, const Vec3& fallback, std::uint32_t f, Region r,
                  const Vec3& centre = Vec3::Zero(), double reach2 = inf) {
    const double d = std::sqrt(d2);
    const Vec3 n = d > 0.0 ? Vec3((c - q) / d) : fallback;
    cand.push_back(Candidate{q, n, d, f, r, centre, reach2});
  };
  switch (kind_) {
    case Kind::plane:
      break;
    case Kind::polygons:
      for (std::uint32_t f = 0; f < polygons_.size(); ++f) {
        const Polygon& poly = polygons_[f];
        const Vec3* v = poly_vertices_.data() + poly.first;
        const double h = (c - v[0]).dot(poly.normal);
        if (h * h >= range2) continue;
        const Vec3 proj = c - h * poly.normal;
        bool inside = true;
        for (std::uint32_t i = 0; i < poly.count && inside; ++i) {
          const Vec3& a = v[i];
          const Vec3& b = v[(i + 1) % poly.count];
          inside = (b - a).cross(proj - a).dot(poly.normal) >= 0.0;
        }
        if (inside) {
          push(proj, h * h, poly.normal, f, region_face);
          continue;
        }
        // Outside: the closest point is on the boundary (convexity), on the nearest edge.
        double best = inf, best_t = 0.0;
        Vec3 best_q = v[0];
        for (std::uint32_t i = 0; i < poly.count; ++i) {
          double t = 0.0;
          const Vec3 q = closest_on_segment(c, v[i], v[(i + 1) % poly.count], t);
          const double d2 = (c - q).squaredNorm();
          if (d2 < best) {
            best = d2;
            best_q = q;
            best_t = t;
          }
        }
        if (best < range2) {
          push(best_q, best, poly.normal, f,
               (best_t <= 0.0 || best_t >= 1.0) ? region_vertex : region_edge);
        }
      }
      break;
    case Kind::triangles: {
      const Grid& g = grid_;
      std::array<int, 3> qlo{}, qhi{};
      for (int k = 0; k < 3; ++k) {
        const double lo = (c[k] - range - g.origin[k]) * g.inv_cell;
        const double hi = (c[k] + range - g.origin[k]) * g.inv_cell;
        if (hi < 0.0 || lo >= g.dims[k]) return;
        qlo[k] = std::max(0, static_cast<int>(std::floor(lo)));
        qhi[k] = std::min(g.dims[k] - 1, static_cast<int>(std::floor(hi)));
      }
      for (int k = qlo[2]; k <= qhi[2]; ++k) {
        for (int j = qlo[1]; j <= qhi[1]; ++j) {
          const std::size_t row = (static_cast<std::size_t>(k) * g.dims[1] + j) * g.dims[0];
          for (int i = qlo[0]; i <= qhi[0]; ++i) {
            const std::size_t cell = row + i;
            for (std::uint32_t s = g.cell_start[cell]; s < g.cell_start[cell + 1]; ++s) {
              const GridItem& item = g.items[s];
              const std::uint32_t t = item.tri;
              // A facet spans several cells: visit it only in the first cell of the overlap.
              const std::array<int, 3> tl{item.lo[0], item.lo[1], item.lo[2]};
              if (i != std::max(tl[0], qlo[0]) || j != std::max(tl[1], qlo[1]) ||
                  k != std::max(tl[2], qlo[2])) {
                continue;
              }
              const Triangle& tr = triangles_[t];
              const double h = (c - tr.a).dot(tr.normal);
              if (h * h >= range2) continue;
              const double far = tr.radius + range;
              if ((c - tr.centre).squaredNorm() >= far * far) continue;
              Vec3 q;
              const Region r = closest_on_triangle(c, tr.a, tr.b, tr.c, q);
              const double d2 = (c - q).squaredNorm();
              if (d2 < range2) {
                const double reach = tr.radius + tol_;
                push(q, d2, tr.normal, t, r, tr.centre, reach * reach);
              }
            }
          }
        }
      }
      break;
    }
    case Kind::revolution: {
      const double rho = std::hypot(c.x(), c.y());
      // On the axis every meridian is closest: pick the local x one (any is exact).
      const Vec3 e_rho = rho > 0.0 ? Vec3(c.x() / rho, c.y() / rho, 0.0) : Vec3::UnitX();
      const Vec2 p(rho, c.z());
      for (std::size_t s = 0; s + 1 < profile_.size(); ++s) {
        const Vec2& a = profile_[s];
        const Vec2& b = profile_[s + 1];
        Vec2 q;
        const int where = closest_on_segment_2d(p, a, b, q);
        const double d2 = (p - q).squaredNorm();
        if (d2 >= range2) continue;
        Region r = region_face;
        if (where != 0) {
          // An end on the axis is the apex of a cone (vertex) or the centre of a flat disc
          // (interior point); an end off the axis is a rim circle (edge).
          const Vec2& end = where == 1 ? a : b;
          r = end.x() > 0.0 ? region_edge : (a.y() == b.y() ? region_face : region_vertex);
        }
        const Vec2 t = (b - a).normalized();
        const Vec3 fallback = -t.y() * e_rho + t.x() * Vec3::UnitZ();  // right-hand profile normal
        push(q.x() * e_rho + q.y() * Vec3::UnitZ(), d2, fallback, static_cast<std::uint32_t>(s), r);
      }
      break;
    }
  }
}

bool WallGeometry::on_feature(std::uint32_t f, const Vec3& p) const {
  const double tol2 = tol_ * tol_;
  switch (kind_) {
    case Kind::plane:
      return true;
    case Kind::polygons: {
      const Polygon& poly = polygons_[f];
      const Vec3* v = poly_vertices_.data() + poly.first;
      if (std::abs((p - v[0]).dot(poly.normal)) > tol_) return false;
      for (std::uint32_t i = 0; i < poly.count; ++i) {
        const Vec3& a = v[i];
        const Vec3 e = v[(i + 1) % poly.count] - a;
        if (e.cross(p - a).dot(poly.normal) < -tol_ * e.norm()) return false;
      }
      return true;
    }
    case Kind::triangles: {
      const Triangle& t = triangles_[f];
      if (std::abs((p - t.a).dot(t.normal)) > tol_) return false;
      Vec3 q;
      closest_on_triangle(p, t.a, t.b, t.c, q);
      return (p - q).squaredNorm() <= tol2;
    }
    case Kind::revolution: {
      Vec2 q;
      const Vec2 p2(std::hypot(p.x(), p.y()), p.z());
      closest_on_segment_2d(p2, profile_[f], profile_[f + 1], q);
      return (p2 - q).squaredNorm() <= tol2;
    }
  }
  return false;
}

int WallGeometry::query(const Vec3& c, double range, WallTouch* out, int max_out) const {
  if (max_out <= 0) return 0;
  if (kind_ == Kind::plane) {
    const Vec3 n = rot_ * plane_normal_;
    const double d = (c - offset_).dot(n);  // signed: behind the plane is still a contact
    if (!(d < range)) return 0;
    out[0] = WallTouch{c - d * n, n, d, 0};
    return 1;
  }
  // Cheap rejection on the world bounds before any per-feature work.
  if ((c.array() + range < lo_.array()).any() || (c.array() - range > hi_.array()).any()) return 0;

  // Per-thread scratch: no allocation once it has grown to the largest candidate count.
  thread_local std::vector<Candidate> cand;
  cand.clear();
  collect(rot_.transpose() * (c - offset_), range, cand);
  if (cand.empty()) return 0;

  // Total order (distance, region, feature): deterministic, faces first on ties. Indices are
  // sorted, not the (large) candidates.
  thread_local std::vector<std::uint32_t> order;
  order.resize(cand.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Candidate& x = cand[a];
    const Candidate& y = cand[b];
    if (x.distance != y.distance) return x.distance < y.distance;
    if (x.region != y.region) return x.region < y.region;
    return x.feature < y.feature;
  });
  const double tol2 = tol_ * tol_;
  int written = 0;
  for (std::size_t i = 0; i < order.size() && written < max_out; ++i) {
    const Candidate& t = cand[order[i]];
    bool keep = true;
    // (a) the same point as an accepted touch (duplicate facets, shared edges/vertices).
    for (int j = 0; j < written && keep; ++j) {
      keep = (cand[order[static_cast<std::size_t>(j)]].point - t.point).squaredNorm() > tol2;
    }
    // (b) a boundary point lying on an earlier (at least as close) feature is no local minimum.
    if (t.region != region_face) {
      for (std::size_t j = 0; j < i && keep; ++j) {
        const Candidate& e = cand[order[j]];
        if (e.feature == t.feature || (t.point - e.centre).squaredNorm() > e.reach2) continue;
        keep = !on_feature(e.feature, t.point);
      }
    }
    if (!keep) continue;
    out[written] = WallTouch{to_world_point(t.point), rot_ * t.normal, t.distance, t.feature};
    // Keep accepted touches at the front; cand[0..i] stays the same set, which is all (b) needs.
    std::swap(order[static_cast<std::size_t>(written)], order[i]);
    ++written;
  }
  return written;
}

}  // namespace ballast
