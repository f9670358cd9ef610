#pragma once
// Closed regions that a specimen fills: the "surface description" of PFC's material genesis
// (a box, a cylinder, or a closed STL mesh of a CAD outline).

#include "engine/core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace ballast {

/// A closed region of space with an inside test, its volume and bounding box.
class SpecimenRegion {
 public:
  /// Axis-aligned box [lo, hi].
  static SpecimenRegion box(const Vec3& lo, const Vec3& hi);
  /// Solid cylinder of `radius` from `base` along `axis` (normalised here) for `height`.
  static SpecimenRegion cylinder(const Vec3& base, const Vec3& axis, double radius, double height);
  /// The inside of a closed, consistently oriented or not, triangle mesh (inside by ray parity).
  static SpecimenRegion mesh(std::vector<std::array<Vec3, 3>> triangles);
  /// A closed STL mesh read with read_stl (scale, then offset).
  static SpecimenRegion stl(const std::string& path, double scale = 1.0, const Vec3& offset = Vec3::Zero());

  /// Whether point x lies inside (boundary points count as inside for box and cylinder).
  [[nodiscard]] bool contains(const Vec3& x) const;
  /// Enclosed volume, m^3 (divergence theorem for a mesh).
  [[nodiscard]] double volume() const;
  [[nodiscard]] const Vec3& lo() const { return lo_; }
  [[nodiscard]] const Vec3& hi() const { return hi_; }

 private:
  enum class Kind { box, cylinder, mesh };
  Kind kind_ = Kind::box;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
  Vec3 base_ = Vec3::Zero(), axis_ = Vec3::UnitZ();
  double radius_ = 0.0, height_ = 0.0;
  std::vector<std::array<Vec3, 3>> triangles_;
};

}  // namespace ballast
