#pragma once
// The simulation box: bounds and periodicity, minimum-image displacement and wrapping.

#include "engine/core/types.hpp"

#include <array>

namespace ballast {

/// Axis-aligned simulation box. Non-periodic axes only bound the neighbour grid; spheres may
/// leave them (they are then dropped from the grid's outer cells, see NeighborGrid).
struct Domain {
  Vec3 lo{0.0, 0.0, 0.0};
  Vec3 hi{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic{false, false, false};
  /// Delete spheres whose centre leaves the box on a non-periodic axis (at the next neighbour
  /// rebuild, with their bonds), as PFC deletes balls that leave its domain. Off, they fly on.
  bool delete_outside = false;

  /// True if x lies beyond the box on a non-periodic axis.
  [[nodiscard]] bool outside(const Vec3& x) const {
    for (int k = 0; k < 3; ++k)
      if (!periodic[k] && (x[k] < lo[k] || x[k] > hi[k])) return true;
    return false;
  }

  [[nodiscard]] Vec3 length() const { return hi - lo; }
  [[nodiscard]] bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  /// Shortest displacement b - a under the periodic axes.
  [[nodiscard]] Vec3 minimum_image(const Vec3& d) const {
    Vec3 r = d;
    const Vec3 len = length();
    for (int k = 0; k < 3; ++k) {
      if (!periodic[k]) continue;
      if (r[k] > 0.5 * len[k]) r[k] -= len[k];
      else if (r[k] < -0.5 * len[k]) r[k] += len[k];
    }
    return r;
  }

  /// Maps a position back into [lo, hi) along the periodic axes.
  void wrap(Vec3& p) const {
    const Vec3 len = length();
    for (int k = 0; k < 3; ++k) {
      if (!periodic[k]) continue;
      while (p[k] >= hi[k]) p[k] -= len[k];
      while (p[k] < lo[k]) p[k] += len[k];
    }
  }
};

}  // namespace ballast
