#pragma once
// A single geocell pocket of bonded small spheres (seed 002, "Geocell"): a closed wall of height
// H around a superellipse plan outline |x/a|^p + |y/b|^p = 1 (a = length / 2 along x,
// b = width / 2 along y; p = 1 a diamond, p = 2 an ellipse), with four junctions (welded seams)
// where the outline crosses the axes. The wall is a near-hexagonal monolayer of equal spheres on
// its mid-surface; in the junction zones extra layers stacked on the outside give the seam its
// thickness. No randomness: the same request gives the same spheres, on every rank.

#include "engine/generate/packing.hpp"

#include <cstdint>
#include <vector>

namespace ballast {

/// Plan (x, y) vector.
using Vec2 = Eigen::Vector2d;

/// Dimensions of a geocell pocket (SI units).
struct GeocellPocketRequest {
  Vec3 center = Vec3::Zero();       ///< plan centre x, y; z = bottom edge of the wall
  double length = 0.0;              ///< extent along x, m
  double width = 0.0;               ///< extent along y, m
  double height = 0.0;              ///< wall height along z, m
  double sphere_radius = 0.0;       ///< m
  double wall_thickness = 0.0;      ///< cell wall, m (>= 2 sphere_radius: a monolayer)
  double junction_length = 0.0;     ///< extent of each junction zone along the wall, m
  double junction_thickness = 0.0;  ///< seam thickness, m; layers = 1 + round((t_j - 2 r) / spacing)
  double shape_exponent = 1.5;      ///< p of the plan outline
  double spacing = 0.0;             ///< centre distance of neighbours in the wall, m (0: 1.9 r)
};

/// The plan outline of a pocket, parametrised by arc length from the junction at (+a, 0),
/// counter-clockwise; the four junctions lie at 0, P/4, P/2 and 3P/4.
class PocketOutline {
 public:
  PocketOutline(double a, double b, double p);
  [[nodiscard]] double perimeter() const { return 4.0 * quarter_; }
  /// Point of the outline (relative to the plan centre) at arc length s (any real s, periodic).
  [[nodiscard]] Vec2 point(double s) const;
  /// Unit outward normal at arc length s.
  [[nodiscard]] Vec2 normal(double s) const;

 private:
  double a_, b_, p_;
  std::vector<double> arc_;  ///< arc length of the first quadrant at the table's parameters
  std::vector<Vec2> pts_;    ///< first-quadrant points, from (a, 0) to (0, b)
  double quarter_ = 0.0;
  [[nodiscard]] Vec2 quadrant_point(double s) const;
};

/// The spheres of a pocket; `junction[i]` marks the spheres of the junction zones.
struct GeocellPocket {
  std::vector<SphereSeed> spheres;
  std::vector<std::uint8_t> junction;
  double perimeter = 0.0;       ///< of the mid-surface outline, m
  double spacing = 0.0;         ///< centre distance along the rows as built, m
  std::int64_t rows = 0;        ///< rings of spheres up the wall
  std::int64_t per_row = 0;     ///< spheres per ring
  std::int64_t junction_layers = 0;  ///< layers in the junction zones (1 = the wall layer only)
};

/// Builds the pocket; throws std::invalid_argument naming the dimension that does not fit.
GeocellPocket generate_geocell_pocket(const GeocellPocketRequest& request);

}  // namespace ballast
