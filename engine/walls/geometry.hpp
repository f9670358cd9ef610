#pragma once
// Rigid wall surfaces and the closest-point query used for sphere-wall contact detection.
//
// A wall is stored in a local frame fixed to the wall plus a rigid transform (rotation, offset)
// to the world frame, so moving a wall is O(1) and mesh search structures never need rebuilding.
//
// Feature kinds:
//  - plane:      one-sided infinite plane (feature 0);
//  - polygons:   planar convex polygons, two-sided (polygon: feature 0; box: features 0..5);
//  - triangles:  triangle mesh, two-sided facets (feature i = i-th input triangle), binned in a
//                uniform grid so a query only visits facets near the sphere;
//  - revolution: surface of revolution of a polyline profile (rho, z) about the local z axis,
//                two-sided (feature j = j-th profile segment); covers disc, cone and cylinder.
//
// One-contact rule (meshes, boxes, profiles with several segments): every feature within range
// gives a candidate touch at its own closest point, classified as face (interior of the feature),
// edge or vertex (on its boundary). Candidates are ordered by (distance, region, feature): closest
// first, faces before edges before vertices on ties, then lower feature index. A candidate is
// dropped when
//  (a) its point coincides (within 1e-9 of the wall size) with a touch already accepted, or
//  (b) it is an edge/vertex touch whose point lies on another feature that comes earlier in the
//      order: that feature holds a point at least as close, so the boundary point is not a local
//      minimum of the distance to the surface (this removes the spurious edge contacts from the
//      neighbours of a facet a sphere rests on, and edge contacts from the far side of a valley).
// What is left are the local minima of the distance over the union of the features: one touch
// per shared edge or vertex, one per facet interior. The rule is geometric, so it also holds for
// non-conforming meshes (T-junctions) and duplicate facets; no mesh topology is needed.
//
// When a centre lies exactly on a two-sided feature (distance 0) the normal is the feature's
// right-hand normal: polygon/triangle vertex order; for profiles (-dz, drho) of the segment, i.e.
// +axis for a disc, inwards for a cylinder, inwards/up for a cone side, -axis for a cone cap.
//
// query() is const and thread-safe; it uses per-thread scratch storage, so it does not allocate
// once that storage has grown to the largest candidate count seen.

#include "engine/core/types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ballast {

/// One point of a wall surface near a sphere centre.
struct WallTouch {
  Vec3 point;             ///< closest point on the surface, m
  Vec3 normal;            ///< unit vector from `point` towards the sphere centre
  double distance;        ///< |centre - point|, m (>= 0; may be negative for planes only)
  std::uint32_t feature;  ///< stable index of the facet/primitive touched (contact-history keys)
};

/// Rigid surface made of primitive features, with an allocation-free closest-point query.
class WallGeometry {
 public:
  /// One-sided infinite plane through `point`; spheres live on the +normal side. The distance is
  /// signed: a centre behind the plane still reports a contact with normal = +plane normal and a
  /// negative distance, so fast spheres cannot tunnel through. Planes are the only walls that
  /// report negative distances.
  static WallGeometry plane(const Vec3& point, const Vec3& normal);
  /// Planar convex polygon, two-sided. Vertices in order (either orientation; the right-hand
  /// normal of the order is used when a centre lies exactly on the polygon). Throws
  /// std::invalid_argument if it has fewer than 3 vertices, repeated vertices, zero area, or is
  /// not planar or not convex.
  static WallGeometry polygon(std::vector<Vec3> vertices);
  /// Triangle mesh with two-sided facets; feature i is triangle i. Throws std::invalid_argument
  /// for an empty mesh or a degenerate (zero-area) triangle.
  static WallGeometry mesh(std::vector<std::array<Vec3, 3>> triangles);
  /// Faces of the axis-aligned box [lo, hi]: 6 two-sided rectangles with outward orientation,
  /// features 0..5 = -x, +x, -y, +y, -z, +z. Spheres are meant to stay outside (or inside, as a
  /// closed container); a centre past a face gets the contact from the side it is on.
  static WallGeometry box(const Vec3& lo, const Vec3& hi);
  /// Flat two-sided disc of `radius` centred at `center`, perpendicular to `axis`.
  static WallGeometry disc(const Vec3& center, const Vec3& axis, double radius);
  /// Lateral surface of a cone with apex `apex`, opening along `axis` to a base circle of
  /// `radius` at distance `height` from the apex (feature 0); `capped` adds the base disc
  /// (feature 1). Two-sided. With `tip_radius` > 0 the tip is a spherical cap of that radius
  /// tangent to the side (ISRM point-load platens: 60 degrees, 5 mm tip): `apex` is then the
  /// foremost point of the cap, the side keeps the half-angle atan(radius / height), and the
  /// base circle of `radius` comes tip_radius (1 / sin(half-angle) - 1) nearer the apex. The cap
  /// is a polyline of 24 segments in the profile (features 0..23; sag 2.4e-4 tip_radius at 60 deg),
  /// the side and base follow. Throws std::invalid_argument if the cap does not fit the base.
  static WallGeometry cone(const Vec3& apex, const Vec3& axis, double radius, double height,
                           bool capped, double tip_radius = 0.0);
  /// Open lateral surface of a cylinder from `base` to base + height * axis (no caps; add discs
  /// for them). Two-sided.
  static WallGeometry cylinder(const Vec3& base, const Vec3& axis, double radius, double height);

  /// Appends (up to max_out) the surface points within `range` of centre c (distance < range),
  /// closest first, after the one-contact rule above; returns how many were written.
  int query(const Vec3& c, double range, WallTouch* out, int max_out) const;

  /// Rigid translation of the whole wall, O(1).
  void translate(const Vec3& d);
  /// World offset of the local frame; with lo() and hi() the placement a snapshot records.
  [[nodiscard]] const Vec3& offset() const { return offset_; }
  /// Puts the wall exactly where a snapshot recorded it (restart).
  void restore_placement(const Vec3& offset, const Vec3& lo, const Vec3& hi) {
    offset_ = offset;
    lo_ = lo;
    hi_ = hi;
  }
  /// Rigid rotation by q about `center`; O(1) for the query, O(vertices) to refresh the bounds.
  void rotate_about(const Vec3& center, const Quat& q);

  /// Current axis-aligned bounds in the world frame (+-inf for planes).
  Vec3 lo() const;
  /// Current axis-aligned bounds in the world frame (+-inf for planes).
  Vec3 hi() const;
  /// Number of features (facets/primitives); WallTouch::feature is below this.
  std::size_t feature_count() const;
  /// Area of the surface, m^2 (planes: +inf).
  double surface_area() const;

  /// Which kind of primitive a wall is made of.
  enum class Kind : std::uint8_t { plane, polygons, triangles, revolution };
  Kind kind() const { return kind_; }

 private:
  /// Planar convex polygon in the local frame.
  struct Polygon {
    std::uint32_t first;  ///< index of the first vertex in poly_vertices_
    std::uint32_t count;  ///< number of vertices
    Vec3 normal;          ///< unit right-hand normal of the vertex order
  };
  /// Triangle in the local frame with precomputed data for the closest-point routine.
  struct Triangle {
    Vec3 a, b, c;
    Vec3 normal;  ///< unit right-hand normal
    Vec3 centre;    ///< centroid, for the bounding sphere
    double radius;  ///< bounding-sphere radius about `centre`
  };
  /// Entry of a grid cell: a triangle and the first cell of its bounding box (stored here so the
  /// "visit each facet once" test needs no second memory access).
  struct GridItem {
    std::uint32_t tri;
    std::array<std::uint16_t, 3> lo;
  };
  /// Uniform grid over the local bounds of a triangle mesh, cells stored in CSR form.
  struct Grid {
    Vec3 origin = Vec3::Zero();
    double inv_cell = 1.0;
    std::array<int, 3> dims{1, 1, 1};
    std::vector<std::uint32_t> cell_start;  ///< size cells + 1
    std::vector<GridItem> items;
  };
  struct Candidate;

  WallGeometry() = default;

  static WallGeometry revolution(const Vec3& origin, const Vec3& axis,
                                 std::vector<Eigen::Vector2d> profile);
  void add_polygon(const std::vector<Vec3>& vertices);
  void finish_setup();
  void build_grid();
  void refresh_bounds();
  void collect(const Vec3& c, double range, std::vector<Candidate>& cand) const;
  bool on_feature(std::uint32_t f, const Vec3& p) const;
  Vec3 to_world_point(const Vec3& p) const { return rot_ * p + offset_; }

  Kind kind_ = Kind::plane;
  // Local -> world: x_world = rot_ * x_local + offset_.
  Quat orient_ = Quat::Identity();
  Mat3 rot_ = Mat3::Identity();
  Vec3 offset_ = Vec3::Zero();
  Vec3 lo_ = Vec3::Zero();
  Vec3 hi_ = Vec3::Zero();
  double tol_ = 1e-12;  ///< length below which two points are the same point

  double area_ = 0.0;

  Vec3 plane_normal_ = Vec3::UnitZ();  ///< local normal of a plane through the local origin

  std::vector<Vec3> poly_vertices_;
  std::vector<Polygon> polygons_;

  std::vector<Triangle> triangles_;
  Grid grid_;

  std::vector<Eigen::Vector2d> profile_;  ///< (rho, z) polyline, rho >= 0
};

}  // namespace ballast
