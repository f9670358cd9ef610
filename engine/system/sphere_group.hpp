#pragma once
// Named sets of spheres (PFC `ball group` / LIGGGHTS `group region`): membership is one bit of the
// per-sphere field Particles::group, so it migrates, reaches ghosts and restarts with the sphere.

#include "engine/core/types.hpp"

#include <cstdint>
#include <string>

namespace ballast {

/// A named sphere group, its prescribed motion and what the rest of the model does to it.
struct SphereGroup {
  static constexpr std::uint32_t max_groups = 32;  ///< bits of Particles::group

  std::string name;
  std::uint32_t bit = 0;            ///< membership is Particles::group & (1u << bit)
  std::int64_t count = 0;           ///< members over all ranks
  std::uint8_t fixity = 0;          ///< FixityBits its motion imposes on the members
  Vec3 velocity = Vec3::Zero();     ///< prescribed velocity of the fixed translation components, m/s
  /// Force the rest of the system exerts on the group (contacts, bonds, walls; not gravity, not
  /// local damping), summed over members and ranks at the last force evaluation, N. Forces
  /// between two members cancel in the sum.
  Vec3 force = Vec3::Zero();
  /// Prescribed displacement of the fixed translation components since the group was defined, m.
  Vec3 displacement = Vec3::Zero();

  [[nodiscard]] std::uint32_t mask() const { return 1u << bit; }
};

}  // namespace ballast
