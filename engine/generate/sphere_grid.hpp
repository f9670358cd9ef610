#pragma once
// Hash grid of spheres for the overlap checks of random sequential addition (packings, cluster
// assemblies, spheres added by a stage around the ones already in place).

#include "engine/generate/packing.hpp"

#include <cmath>
#include <cstdint>
#include <span>
#include <unordered_map>

namespace ballast {

/// Spheres hashed by cell; a query looks at the 27 cells around a point, so the cell must be at
/// least the largest sum of two radii that is ever checked.
class SphereGrid {
 public:
  SphereGrid(const Vec3& origin, double cell) : origin_(origin), cell_(cell) {}
  /// Files sphere `index` (of the list later passed to overlaps) at centre `x`.
  void insert(std::size_t index, const Vec3& x) { cells_.emplace(key(x, 0, 0, 0), index); }
  /// True if `s` overlaps (centre distance below the radius sum) a filed sphere of `spheres`.
  [[nodiscard]] bool overlaps(std::span<const SphereSeed> spheres, const SphereSeed& s) const {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto range = cells_.equal_range(key(s.x, dx, dy, dz));
          for (auto it = range.first; it != range.second; ++it) {
            const SphereSeed& o = spheres[it->second];
            const double rs = o.radius + s.radius;
            if ((o.x - s.x).squaredNorm() < rs * rs) return true;
          }
        }
    return false;
  }

 private:
  [[nodiscard]] std::int64_t key(const Vec3& x, int dx, int dy, int dz) const {
    const auto c = [&](int k, int d) { return static_cast<std::int64_t>(std::floor((x[k] - origin_[k]) / cell_)) + d; };
    return (c(2, dz) * 1048576 + c(1, dy)) * 1048576 + c(0, dx);
  }
  Vec3 origin_;
  double cell_;
  std::unordered_multimap<std::int64_t, std::size_t> cells_;
};

}  // namespace ballast
