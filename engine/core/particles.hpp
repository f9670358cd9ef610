#pragma once
// Structure-of-arrays storage of spheres: owned spheres first [0, n_owned), ghosts after.

#include "engine/core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace ballast {

/// Bit flags that freeze degrees of freedom of a sphere.
enum FixityBits : std::uint8_t {
  fix_none = 0,
  fix_vx = 1 << 0,
  fix_vy = 1 << 1,
  fix_vz = 1 << 2,
  fix_wx = 1 << 3,
  fix_wy = 1 << 4,
  fix_wz = 1 << 5,
  fix_translation = fix_vx | fix_vy | fix_vz,
  fix_rotation = fix_wx | fix_wy | fix_wz,
  fix_all = fix_translation | fix_rotation,
};

/// How a per-sphere field travels: to ghosts every step, with a migrating sphere, into restarts.
enum FieldUse : std::uint8_t {
  use_ghost = 1 << 0,    ///< copied to ghost images each step (the force loop reads it)
  use_ghost_build = 1 << 1,  ///< copied to ghosts when they are built (constant between rebuilds)
  use_migrate = 1 << 2,  ///< travels with an owned sphere to another rank
  use_restart = 1 << 3,  ///< written to snapshots and read back on restart
  use_reverse = 1 << 4,  ///< ghost contributions are added back to the owner (forces)
};

/// Description of one per-sphere field, so communication and I/O cannot miss one.
struct FieldInfo {
  std::string_view name;
  int components;      ///< doubles (or integers) per sphere
  std::uint8_t uses;   ///< FieldUse bits
};

/// Sphere data in structure-of-arrays form.
///
/// `inv_mass` and `inv_inertia` are the *inertial* values used by the integrator; they differ from
/// 1/mass when density scaling is on. `mass` is the gravitational mass. Fixed degrees of freedom
/// are handled by the integrator through `fixity`, not by zero inverse masses.
class Particles {
 public:
  std::vector<ParticleId> id;
  std::vector<Vec3> x;       ///< position, m
  std::vector<Vec3> v;       ///< velocity, m/s
  std::vector<Vec3> w;       ///< angular velocity, rad/s
  std::vector<Vec3> f;       ///< force, N
  std::vector<Vec3> t;       ///< torque, N m
  std::vector<double> radius;       ///< m
  std::vector<double> mass;         ///< gravitational mass, kg
  std::vector<double> inertia;      ///< moment of inertia 2/5 m r^2, kg m^2
  std::vector<double> inv_mass;     ///< 1 / inertial mass, 1/kg
  std::vector<double> inv_inertia;  ///< 1 / inertial moment, 1/(kg m^2)
  std::vector<MaterialIndex> material;
  std::vector<BodyId> body;
  std::vector<std::uint8_t> fixity;  ///< FixityBits
  std::vector<std::uint32_t> group;  ///< bit k set: member of sphere group k (System::groups)

  std::size_t n_owned = 0;  ///< spheres this rank integrates
  std::size_t n_ghost = 0;  ///< images of spheres owned elsewhere (or periodic images)

  [[nodiscard]] std::size_t size() const { return n_owned + n_ghost; }

  /// Appends an owned sphere; the caller guarantees `id` is unique. Only valid without ghosts.
  std::size_t add(ParticleId pid, const Vec3& pos, double r, double m, MaterialIndex mat,
                  BodyId b = -1);

  /// Resizes every field to `n` entries (keeps the first min(n, size()) entries).
  void resize(std::size_t n);
  /// Reserves capacity in every field so that growing up to `n` does not allocate.
  void reserve(std::size_t n);
  /// Removes all ghosts.
  void drop_ghosts();
  /// Copies every field of entry `from` into entry `to`.
  void copy_entry(std::size_t from, std::size_t to);
  /// Reorders the owned spheres: new entry k is old entry order[k]. `scratch` avoids allocation
  /// once it has grown.
  void permute_owned(std::span<const std::size_t> order, Particles& scratch);

  /// Appends every field of `part`'s owned spheres after this object's owned spheres (reading
  /// rank files back into one set); ghosts of this object are dropped.
  void append_owned(Particles& part);

  /// Resets inverse masses to the physical values (no density scaling).
  void reset_inertial_masses();

  /// The table of per-sphere fields with how each travels.
  static std::span<const FieldInfo> fields();

  /// Calls `visit(info, vector)` for every field vector of this object, in `fields()` order.
  template <class Visitor>
  void for_each_field(Visitor&& visit);
};

template <class Visitor>
void Particles::for_each_field(Visitor&& visit) {
  const auto table = fields();
  visit(table[0], id);
  visit(table[1], x);
  visit(table[2], v);
  visit(table[3], w);
  visit(table[4], f);
  visit(table[5], t);
  visit(table[6], radius);
  visit(table[7], mass);
  visit(table[8], inertia);
  visit(table[9], inv_mass);
  visit(table[10], inv_inertia);
  visit(table[11], material);
  visit(table[12], body);
  visit(table[13], fixity);
  visit(table[14], group);
}

/// Moment of inertia of a solid sphere, kg m^2.
inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }
/// Mass of a solid sphere of density `rho`, kg.
inline double sphere_mass(double rho, double r) { return rho * 4.0 / 3.0 * pi * r * r * r; }

}  // namespace ballast
