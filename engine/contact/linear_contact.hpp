#pragma once
// PFC's linear contact model: normal and shear springs, normal and shear dashpots, Coulomb slip.
// Reference: Itasca PFC 5.0 "Linear Model"; Cundall & Strack (1979).
//
// Sign conventions: n points from sphere i to sphere j (or from the wall to the sphere, with the
// wall as i); the overlap is positive in contact; forces are those acting ON j (i gets minus).

#include "engine/contact/contact_effects.hpp"
#include "engine/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballast {

/// Parameters of the linear contact law for one material pair, resolved at set-up.
struct LinearContactLaw {
  bool deformability = false;  ///< stiffness from emod (true) or kn/ks (false)
  double kn = 0.0;             ///< N/m (direct)
  double ks = 0.0;             ///< N/m (direct)
  double emod = 0.0;           ///< effective modulus E*, Pa (deformability)
  double kratio = 1.0;         ///< kn / ks (deformability)
  double beta_n = 0.0;         ///< normal dashpot, fraction of critical
  double beta_s = 0.0;         ///< shear dashpot, fraction of critical
  double gamma_n = 0.0;        ///< normal dashpot per effective mass, 1/s (LAMMPS form)
  double gamma_s = 0.0;        ///< shear dashpot per effective mass, 1/s
  double mu = 0.0;             ///< friction coefficient
  bool no_tension = false;     ///< clamp the total normal force at zero
  ContactEffects effects;      ///< extensions beyond the linear law (all off by default)
  /// false: spheres of the same body (cluster, body >= 0) do not touch; the overlaps of a cluster
  /// template are its shape, not a deformation, and its bonds carry every force inside it.
  bool same_body = true;

  friend bool operator==(const LinearContactLaw&, const LinearContactLaw&) = default;

  /// Whether the law acts between spheres of bodies `body_i` and `body_j` (negative: no body):
  /// under `same_body: false` the mates of one body never touch.
  [[nodiscard]] bool acts_between(BodyId body_i, BodyId body_j) const {
    return same_body || body_i < 0 || body_i != body_j;
  }

  /// Doubles of history per contact: the shear force vector.
  static constexpr int history_size = 3;

  /// Normal stiffness for spheres of radii ri, rj (rj = infinity against a wall), N/m.
  /// Deformability: kn = pi rmin^2 E* / L, L = ri + rj (L = ri at a wall).
  /// Hertz-Mindlin: the tangent stiffness 2 E* a at the reference overlap (a = sqrt(R* delta)).
  [[nodiscard]] double normal_stiffness(double ri, double rj) const {
    if (effects.model == ContactModel::hertz_mindlin) return 2.0 * effects.hertz.e_star * hertz_reference_radius(ri, rj);
    if (!deformability) return kn;
    const double rmin = std::min(ri, rj);
    const double len = std::isinf(rj) ? ri : ri + rj;
    return pi * rmin * rmin * emod / len;
  }
  /// Shear stiffness, N/m.
  /// Hertz-Mindlin: 8 G* a at the reference overlap.
  [[nodiscard]] double shear_stiffness(double ri, double rj) const {
    if (effects.model == ContactModel::hertz_mindlin) return 8.0 * effects.hertz.g_star * hertz_reference_radius(ri, rj);
    if (!deformability) return ks;
    return normal_stiffness(ri, rj) / kratio;
  }
  /// Contact radius a = sqrt(R* delta) at delta = reference_overlap R*, m.
  [[nodiscard]] double hertz_reference_radius(double ri, double rj) const {
    const double r_star = std::isinf(rj) ? ri : ri * rj / (ri + rj);
    return r_star * std::sqrt(effects.hertz.reference_overlap);
  }
};

/// What one contact evaluation produces.
struct ContactResult {
  Vec3 force = Vec3::Zero();  ///< total force on j, N
  double normal_force = 0.0;  ///< normal force (positive = compression), N
  double slip_energy = 0.0;   ///< energy dissipated by slip this step, J
  double dashpot_energy = 0.0;  ///< energy dissipated by the dashpots this step, J
  bool sliding = false;
};

/// Dashpot coefficient beta * 2 sqrt(m k) (the square root is skipped when beta is zero).
inline double critical_part(double beta, double m, double k) {
  return beta > 0.0 ? 2.0 * beta * std::sqrt(m * k) : 0.0;
}

/// Three plain doubles for the hot contact kernel. GCC builds Eigen's two-lane packets from
/// scalars through the stack, and the wide reload after two narrow stores stalls on store
/// forwarding; with plain scalars that cannot happen.
struct Scalar3 {
  double x, y, z;
};

/// What the scalar kernel produces (the same as ContactResult, in plain doubles).
struct ScalarContactResult {
  Scalar3 force;
  double normal_force;
  double slip_energy;
  double dashpot_energy;
  bool sliding;
};

/// Evaluates the linear law. `shear` is the contact's shear-force history (force on j, N, three
/// doubles): it is first rotated into the current contact plane (keeping its magnitude), then
/// incremented by -ks * v_t * dt, then limited by mu times the normal spring force. The shear
/// dashpot is inactive while sliding (PFC's rule).
[[gnu::always_inline]] inline ScalarContactResult evaluate_linear_scalar(
    const LinearContactLaw& law, const Scalar3& n, double overlap, const Scalar3& v_rel, double m_eff,
    double kn, double ks, double dt, double* shear) {
  ScalarContactResult out{};
  const double vn = v_rel.x * n.x + v_rel.y * n.y + v_rel.z * n.z;
  const double vtx = v_rel.x - vn * n.x;
  const double vty = v_rel.y - vn * n.y;
  const double vtz = v_rel.z - vn * n.z;

  // Normal: spring plus dashpot; critical damping coefficient 2 sqrt(m k).
  const double fn_spring = kn * overlap;
  const double cn = critical_part(law.beta_n, m_eff, kn) + m_eff * law.gamma_n;
  double fn_dash = -cn * vn;
  if (law.no_tension && fn_spring + fn_dash < 0.0) fn_dash = -fn_spring;
  const double fn = fn_spring + fn_dash;

  // Shear: rotate the spring into the new plane, increment, slip.
  double sx = shear[0], sy = shear[1], sz = shear[2];
  const double old_mag2 = sx * sx + sy * sy + sz * sz;
  const double sn = sx * n.x + sy * n.y + sz * n.z;
  sx -= sn * n.x;
  sy -= sn * n.y;
  sz -= sn * n.z;
  if (old_mag2 > 0.0) {
    const double new_mag2 = sx * sx + sy * sy + sz * sz;
    if (new_mag2 > 0.0) {
      const double keep = std::sqrt(old_mag2 / new_mag2);
      sx *= keep;
      sy *= keep;
      sz *= keep;
    }
  }
  const double ox = sx, oy = sy, oz = sz;
  const double ks_dt = ks * dt;
  sx -= ks_dt * vtx;
  sy -= ks_dt * vty;
  sz -= ks_dt * vtz;
  const double limit = law.mu * std::max(fn_spring, 0.0);
  const double mag2 = sx * sx + sy * sy + sz * sz;
  // Sliding or not is computed without a branch: in a flowing packing it is unpredictable, and
  // a mispredict stops the next contacts from overlapping with this one. Both outcomes are
  // evaluated and the right one selected; the selected values are those of the branchy form.
  const bool sliding = mag2 > limit * limit;
  const double slide_scale = (mag2 > 0.0) ? limit / std::sqrt(mag2) : 0.0;
  const double scale = sliding ? slide_scale : 1.0;
  sx *= scale;
  sy *= scale;
  sz *= scale;
  // Work of the relative motion not stored in the spring went into slip.
  const double work = -0.5 * ((ox + sx) * vtx + (oy + sy) * vty + (oz + sz) * vtz) * dt;
  const double stored = ((sx * sx + sy * sy + sz * sz) - (ox * ox + oy * oy + oz * oz)) / (2.0 * ks);
  out.sliding = sliding;
  out.slip_energy = sliding ? std::max(work - stored, 0.0) : 0.0;
  // The shear dashpot acts only while sticking.
  const double cs = sliding ? 0.0 : critical_part(law.beta_s, m_eff, ks) + m_eff * law.gamma_s;
  const double dx = -cs * vtx;  // shear dashpot force
  const double dy = -cs * vty;
  const double dz = -cs * vtz;

  shear[0] = sx;
  shear[1] = sy;
  shear[2] = sz;
  out.force = Scalar3{fn * n.x + sx + dx, fn * n.y + sy + dy, fn * n.z + sz + dz};
  out.normal_force = fn;
  out.dashpot_energy = -(fn_dash * vn + (dx * vtx + dy * vty + dz * vtz)) * dt;
  return out;
}

/// evaluate_linear_scalar() on Eigen vectors (walls, tests).
inline ContactResult evaluate_linear(const LinearContactLaw& law, const Vec3& n, double overlap,
                                     const Vec3& v_rel, double m_eff, double kn, double ks,
                                     double dt, Vec3& shear) {
  const ScalarContactResult r =
      evaluate_linear_scalar(law, Scalar3{n[0], n[1], n[2]}, overlap, Scalar3{v_rel[0], v_rel[1], v_rel[2]},
                             m_eff, kn, ks, dt, shear.data());
  ContactResult out;
  out.force = Vec3(r.force.x, r.force.y, r.force.z);
  out.normal_force = r.normal_force;
  out.slip_energy = r.slip_energy;
  out.dashpot_energy = r.dashpot_energy;
  out.sliding = r.sliding;
  return out;
}

}  // namespace ballast
