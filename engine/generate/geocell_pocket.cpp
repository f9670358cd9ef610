#include "engine/generate/geocell_pocket.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ballast {
namespace {

// Samples of the first quadrant: a few tens of micrometres apart on a pocket of 0.1 m, so the
// polyline lies within a nanometre of the curve.
constexpr int quadrant_samples = 8192;

[[noreturn]] void reject(const std::string& what) { throw std::invalid_argument("geocell pocket: " + what); }

void check(const GeocellPocketRequest& q, double spacing) {
  const double r = q.sphere_radius;
  if (!(r > 0.0)) reject("sphere_radius must be positive");
  if (!(q.height >= 2.0 * r)) reject("height must hold at least one sphere (>= 2 sphere_radius)");
  if (!(std::min(q.length, q.width) >= 10.0 * r)) reject("length and width must be at least 10 sphere radii");
  if (!(q.shape_exponent >= 1.0)) reject("shape_exponent must be >= 1 (below 1 the outline is concave)");
  if (!(q.wall_thickness >= 2.0 * r)) reject("wall_thickness must be >= 2 sphere_radius (a monolayer)");
  if (!(q.junction_thickness >= q.wall_thickness)) reject("junction_thickness must be >= wall_thickness");
  if (!(q.junction_length >= 0.0)) reject("junction_length must be >= 0");
  if (!(spacing > 2.0 * r / std::sqrt(3.0) && spacing < 2.0 * r))
    reject("spacing must lie in (2 r / sqrt(3), 2 r): neighbours overlap, second neighbours do not");
}

}  // namespace

PocketOutline::PocketOutline(double a, double b, double p) : a_(a), b_(b), p_(p) {
  // |x/a|^p + |y/b|^p = 1 as x = a cos(t)^(2/p), y = b sin(t)^(2/p), t in [0, pi/2].
  arc_.reserve(quadrant_samples + 1);
  pts_.reserve(quadrant_samples + 1);
  for (int k = 0; k <= quadrant_samples; ++k) {
    const double t = 0.5 * pi * k / quadrant_samples;
    const Vec2 x(k == quadrant_samples ? 0.0 : a * std::pow(std::cos(t), 2.0 / p),
                 k == 0 ? 0.0 : b * std::pow(std::sin(t), 2.0 / p));
    arc_.push_back(pts_.empty() ? 0.0 : arc_.back() + (x - pts_.back()).norm());
    pts_.push_back(x);
  }
  quarter_ = arc_.back();
}

Vec2 PocketOutline::quadrant_point(double s) const {
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - arc_.begin()), 1, arc_.size() - 1);
  const double f = std::clamp((s - arc_[k - 1]) / (arc_[k] - arc_[k - 1]), 0.0, 1.0);
  return (1.0 - f) * pts_[k - 1] + f * pts_[k];
}

Vec2 PocketOutline::point(double s) const {
  const double period = perimeter();
  s = std::fmod(s, period);
  if (s < 0.0) s += period;
  const int q = std::min(3, static_cast<int>(s / quarter_));
  const double u = s - q * quarter_;
  // The other quadrants mirror the first, so all four junctions and walls are alike.
  switch (q) {
    case 0: return quadrant_point(u);
    case 1: {
      const Vec2 m = quadrant_point(quarter_ - u);
      return {-m.x(), m.y()};
    }
    case 2: return -quadrant_point(u);
    default: {
      const Vec2 m = quadrant_point(quarter_ - u);
      return {m.x(), -m.y()};
    }
  }
}

Vec2 PocketOutline::normal(double s) const {
  // Gradient of |x/a|^p + |y/b|^p (at the axis points it is along that axis).
  const Vec2 x = point(s);
  auto component = [&](double v, double half) {
    const double sign = v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
    return sign * p_ / half * std::pow(std::abs(v) / half, p_ - 1.0);
  };
  return Vec2(component(x.x(), a_), component(x.y(), b_)).normalized();
}

GeocellPocket generate_geocell_pocket(const GeocellPocketRequest& q) {
  const double r = q.sphere_radius;
  const double s0 = q.spacing > 0.0 ? q.spacing : 1.9 * r;
  check(q, s0);
  const PocketOutline outline(0.5 * q.length, 0.5 * q.width, q.shape_exponent);
  const double perimeter = outline.perimeter();
  const double quarter = 0.25 * perimeter;
  if (!(q.junction_length < quarter)) reject("junction_length must be below a quarter of the outline");

  GeocellPocket pocket;
  pocket.perimeter = perimeter;
  // A multiple of four per ring keeps the four quadrants identical.
  pocket.per_row = 4 * std::max<std::int64_t>(1, std::llround(perimeter / (4.0 * s0)));
  pocket.spacing = perimeter / static_cast<double>(pocket.per_row);
  // Rings sqrt(3)/2 s apart (hexagonal), squeezed slightly so the first and last ring sit r above
  // the bottom edge and r below the top edge.
  const double span = q.height - 2.0 * r;
  const double h0 = 0.5 * std::sqrt(3.0) * s0;
  pocket.rows = span > 0.0 ? static_cast<std::int64_t>(std::ceil(span / h0 - 1e-9)) + 1 : 1;
  const double h = pocket.rows > 1 ? span / static_cast<double>(pocket.rows - 1) : 0.0;
  pocket.junction_layers = 1 + std::max<std::int64_t>(0, std::llround((q.junction_thickness - 2.0 * r) / s0));

  auto in_junction = [&](double s) {
    const double u = std::fmod(s, quarter);
    return std::min(u, quarter - u) <= 0.5 * q.junction_length + 1e-9 * perimeter;
  };
  const std::size_t wall_count = static_cast<std::size_t>(pocket.rows * pocket.per_row);
  pocket.spheres.reserve(wall_count);
  pocket.junction.reserve(wall_count);
  std::vector<std::size_t> seam;  // wall spheres in a junction zone, to stack the seam layers on
  for (std::int64_t row = 0; row < pocket.rows; ++row) {
    const double z = q.center.z() + r + static_cast<double>(row) * h;
    const double shift = (row % 2 == 1) ? 0.5 * pocket.spacing : 0.0;
    for (std::int64_t k = 0; k < pocket.per_row; ++k) {
      const double s = static_cast<double>(k) * pocket.spacing + shift;
      const Vec2 x = outline.point(s);
      const bool junction = in_junction(s);
      if (junction) seam.push_back(pocket.spheres.size());
      pocket.spheres.push_back({Vec3(q.center.x() + x.x(), q.center.y() + x.y(), z), r});
      pocket.junction.push_back(junction ? 1 : 0);
    }
  }
  // The seam's extra layers lie on the outside (the welded strip of the neighbouring cell), one
  // spacing apart, each sphere over its twin in the wall, so the inside face stays smooth.
  for (std::int64_t layer = 1; layer < pocket.junction_layers; ++layer) {
    for (std::size_t i : seam) {
      const std::size_t row = i / static_cast<std::size_t>(pocket.per_row);
      const std::size_t k = i % static_cast<std::size_t>(pocket.per_row);
      const double s = static_cast<double>(k) * pocket.spacing + (row % 2 == 1 ? 0.5 * pocket.spacing : 0.0);
      const Vec2 n = outline.normal(s);
      const Vec3 x = pocket.spheres[i].x + static_cast<double>(layer) * s0 * Vec3(n.x(), n.y(), 0.0);
      pocket.spheres.push_back({x, r});
      pocket.junction.push_back(1);
    }
  }
  return pocket;
}

}  // namespace ballast
