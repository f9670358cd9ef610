#pragma once
// PFC's linear contact model: normal and shear springs, normal and shear dashpots, Coulomb slip.
// Reference: Itasca PFC 5.0 "Linear Model"; Cundall & Strack (1979).
//
// Sign conventions: n points from sphere i to sphere j (or from the wall to the sphere, with the
// wall as i); the overlap is positive in contact; forces are those acting ON j (i gets minus).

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

  /// Doubles of history per contact: the shear force vector.
  static constexpr int history_size = 3;

  /// Normal stiffness for spheres of radii ri, rj (rj = infinity against a wall), N/m.
  /// Deformability: kn = pi rmin^2 E* / L, L = ri + rj (L = ri at a wall).
  [[nodiscard]] double normal_stiffness(double ri, double rj) const {
    if (!deformability) return kn;
    const double rmin = std::min(ri, rj);
    const double len = std::isinf(rj) ? ri : ri + rj;
    return pi * rmin * rmin * emod / len;
  }
  /// Shear stiffness, N/m.
  [[nodiscard]] double shear_stiffness(double ri, double rj) const {
    if (!deformability) return ks;
    return normal_stiffness(ri, rj) / kratio;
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

/// Evaluates the linear law. `shear` is the contact's shear-force history (force on j, N): it is
/// first rotated into the current contact plane (keeping its magnitude), then incremented by
/// -ks * v_t * dt, then limited by mu times the normal spring force. The shear dashpot is
/// inactive while sliding (PFC's rule).
[[gnu::always_inline]] inline ContactResult evaluate_linear(const LinearContactLaw& law, const Vec3& n, double overlap,
                                     const Vec3& v_rel, double m_eff, double kn, double ks,
                                     double dt, Vec3& shear) {
  ContactResult out;
  const double vn = v_rel.dot(n);
  const Vec3 vt = v_rel - vn * n;

  // Normal: spring plus dashpot; critical damping coefficient 2 sqrt(m k).
  const double fn_spring = kn * overlap;
  const double cn = critical_part(law.beta_n, m_eff, kn) + m_eff * law.gamma_n;
  double fn_dash = -cn * vn;
  if (law.no_tension && fn_spring + fn_dash < 0.0) fn_dash = -fn_spring;
  const double fn = fn_spring + fn_dash;

  // Shear: rotate the spring into the new plane, increment, slip.
  const double old_mag2 = shear.squaredNorm();
  shear -= shear.dot(n) * n;
  if (old_mag2 > 0.0) {
    const double new_mag2 = shear.squaredNorm();
    if (new_mag2 > 0.0) shear *= std::sqrt(old_mag2 / new_mag2);
  }
  const Vec3 shear_old = shear;
  shear -= ks * dt * vt;
  const double limit = law.mu * std::max(fn_spring, 0.0);
  const double mag2 = shear.squaredNorm();
  Vec3 fs_dash = Vec3::Zero();
  if (mag2 > limit * limit) {
    out.sliding = true;
    shear *= (mag2 > 0.0) ? limit / std::sqrt(mag2) : 0.0;
    // Work of the relative motion not stored in the spring went into slip.
    const double work = -0.5 * (shear_old + shear).dot(vt) * dt;
    const double stored = (shear.squaredNorm() - shear_old.squaredNorm()) / (2.0 * ks);
    out.slip_energy = std::max(work - stored, 0.0);
  } else {
    const double cs = critical_part(law.beta_s, m_eff, ks) + m_eff * law.gamma_s;
    fs_dash = -cs * vt;
  }

  out.force = fn * n + shear + fs_dash;
  out.normal_force = fn;
  out.dashpot_energy = -(fn_dash * vn + fs_dash.dot(vt)) * dt;
  return out;
}

}  // namespace ballast
