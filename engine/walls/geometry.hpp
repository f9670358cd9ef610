#pragma once
// PLACEHOLDER until the walls branch lands (plane only), same API.
#include "engine/core/types.hpp"
#include <array>
#include <cstdint>
#include <limits>
#include <vector>
namespace ballast {
struct WallTouch {
  Vec3 point; Vec3 normal; double distance; std::uint32_t feature;
};
class WallGeometry {
 public:
  static WallGeometry plane(const Vec3& point, const Vec3& normal) { WallGeometry g; g.p_ = point; g.n_ = normal.normalized(); return g; }
  static WallGeometry polygon(std::vector<Vec3>) { throw 1; }
  static WallGeometry mesh(std::vector<std::array<Vec3,3>>) { throw 1; }
  static WallGeometry box(const Vec3&, const Vec3&) { throw 1; }
  static WallGeometry disc(const Vec3&, const Vec3&, double) { throw 1; }
  static WallGeometry cone(const Vec3&, const Vec3&, double, double, bool) { throw 1; }
  static WallGeometry cylinder(const Vec3&, const Vec3&, double, double) { throw 1; }
  int query(const Vec3& c, double range, WallTouch* out, int max_out) const {
    const double d = (c - p_).dot(n_);
    if (d >= range || max_out < 1) return 0;
    out[0] = WallTouch{c - d * n_, n_, d, 0};
    return 1;
  }
  void translate(const Vec3& d) { p_ += d; }
  Vec3 lo() const { return Vec3::Constant(-std::numeric_limits<double>::infinity()); }
  Vec3 hi() const { return Vec3::Constant(std::numeric_limits<double>::infinity()); }
  std::size_t feature_count() const { return 1; }
  double surface_area() const { return std::numeric_limits<double>::infinity(); }
 private:
  Vec3 p_ = Vec3::Zero(); Vec3 n_ = Vec3::UnitZ();
};
}
