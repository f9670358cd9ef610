#pragma once
// Linear parallel bond (Potyondy & Cundall 2004, "A bonded-particle model for rock", IJRMMS 41;
// PFC 5.0 "Linear Parallel Bond Model"). A bonded interface of radius rbar = lambda min(R1, R2)
// on the contact plane carries force and moment, in parallel with the linear contact.
//
// Conventions as in linear_contact.hpp: n points from i to j, quantities are those acting on j.
// The bond normal force `fn` is positive in TENSION (so sigma = fn / A + ...).

#include "engine/core/types.hpp"

#include <cmath>
#include <cstdint>

namespace ballast {

/// Parameters of the parallel bond for one material pair, resolved at set-up.
struct ParallelBondLaw {
  double gap = 0.0;                ///< install when the surface gap <= gap, m
  double radius_multiplier = 1.0;  ///< lambda
  bool deformability = false;      ///< stiffness from emod (true) or kn/ks (false)
  double kn = 0.0;                 ///< normal stiffness per area, Pa/m
  double ks = 0.0;                 ///< shear stiffness per area, Pa/m
  double emod = 0.0;               ///< E*_bar, Pa: kbar_n = E*_bar / (R1 + R2)
  double kratio = 1.0;             ///< kbar_n / kbar_s
  double tensile_strength = 0.0;   ///< sigma_c, Pa
  double cohesion = 0.0;           ///< c, Pa
  double friction_angle = 0.0;     ///< phi, rad
  double moment_factor = 1.0;      ///< beta
  bool same_body_only = true;
  double psc_rate = 0.0;       ///< stress corrosion beta1, m/s (0 = off; stress_corrosion.hpp)
  double psc_exponent = 0.0;   ///< stress corrosion beta2
  double psc_threshold = 1.0;  ///< stress corrosion threshold sigma_a / sigma_c
  /// The linear contact of a bonded pair counts overlap from the installation on (PFC's
  /// incremental linear mode): spheres that overlap when bonded (cluster templates) carry no
  /// contact force for that overlap, before or after the bond breaks.
  bool incremental_contact = false;
  double damping_normal = 0.0;  ///< bond dashpot, fraction of critical (0 = off; bond_effects.cpp)
  double damping_shear = 0.0;   ///< bond dashpot, fraction of critical
  // Non-linear normal response (engine/bond/nonlinear_bond.hpp); the linear bond when off.
  double yield_stress = 0.0;     ///< elasto-plastic: axial yield stress, Pa (0 = elastic)
  double hardening_ratio = 0.0;  ///< post-yield / elastic tangent, [0, 1] (1 = elastic)
  double crack_density = 0.0;    ///< crack closure: compressive stiffness lost when open, [0, 1)
  double closure_strain = 0.0;   ///< crack closure: strain scale of the closure, > 0 (0 = off)

  [[nodiscard]] double normal_stiffness(double ri, double rj) const {
    return deformability ? emod / (ri + rj) : kn;
  }
  [[nodiscard]] double shear_stiffness(double ri, double rj) const {
    return deformability ? normal_stiffness(ri, rj) / kratio : ks;
  }
};

/// Section and strength of one installed bond (copied per bond so strengths may vary). The
/// section constants the update needs (A, I, J and the stiffness products) are computed where
/// they are used, not stored: the bond loop streams every bond's record each step, and seven
/// stored constants were 56 of its 128 bytes.
struct BondSection {
  double radius = 0.0;  ///< rbar, m
  double kn = 0.0;      ///< Pa/m
  double ks = 0.0;      ///< Pa/m
  double sigma_c = 0.0;
  double cohesion = 0.0;
  double tan_phi = 0.0;
  double beta = 1.0;
  // Incremental contact (ParallelBondLaw::incremental_contact): the overlap at installation and
  // the pair's contact stiffness; the bond cancels contact_kn min(overlap, overlap0), broken or not.
  double overlap0 = 0.0;    ///< m (0: absolute contact)
  double contact_kn = 0.0;  ///< N/m

  // A = pi rbar^2, I = pi rbar^4 / 4, J = pi rbar^4 / 2. The SIMD batch (bond_batch.hpp) repeats
  // these expressions operation for operation, so both loops see the same bits.
  [[nodiscard]] double area() const { return pi * radius * radius; }
  [[nodiscard]] double inertia() const { return 0.25 * pi * radius * radius * radius * radius; }
  [[nodiscard]] double polar() const { return 0.5 * pi * radius * radius * radius * radius; }
  [[nodiscard]] double kn_area() const { return kn * area(); }
  [[nodiscard]] double ks_area() const { return ks * area(); }
  [[nodiscard]] double ks_polar() const { return ks * polar(); }
  [[nodiscard]] double kn_inertia() const { return kn * inertia(); }
  [[nodiscard]] double inv_area() const { return 1.0 / area(); }
  [[nodiscard]] double r_over_inertia() const { return radius / inertia(); }
  [[nodiscard]] double r_over_polar() const { return radius / polar(); }

  static BondSection make(double radius, double kn, double ks, double sigma_c, double cohesion,
                          double tan_phi, double beta) {
    return BondSection{radius, kn, ks, sigma_c, cohesion, tan_phi, beta};
  }
};

/// Accumulated state of a bond: forces and moments on j, in the current contact plane.
struct BondState {
  double fn = 0.0;             ///< normal force, tension positive, N
  Vec3 fs = Vec3::Zero();      ///< shear force on j, N
  double mt = 0.0;             ///< twisting moment on j about n, N m
  Vec3 mb = Vec3::Zero();      ///< bending moment on j, N m
  // Kept only by the non-linear normal laws (engine/bond/nonlinear_bond.hpp), else zero.
  double un = 0.0;             ///< normal displacement since installation, tension positive, m
  double up = 0.0;             ///< plastic part of un, m
};

/// How a bond failed.
enum class BondFailure : std::uint8_t { none = 0, tension = 1, shear = 2 };

/// Result of one bond update.
struct BondResult {
  Vec3 force = Vec3::Zero();   ///< force on j, N
  Vec3 moment = Vec3::Zero();  ///< moment on j (not counting the force's lever arm), N m
  double sigma = 0.0;          ///< maximum normal stress on the bond periphery, Pa
  double tau = 0.0;            ///< maximum shear stress, Pa
  BondFailure failure = BondFailure::none;
};

/// Keeps a vector in the plane normal to n with its magnitude (the plane rotates each step).
/// A step turns the plane by a tiny angle, so the rescale 1 / sqrt(1 - x), x = (v.n)^2 / |v|^2,
/// is taken from its series (error below 1e-16 for x < 1e-5); larger turns use the square root.
/// The series keeps the root and a division off the bond update's critical path.
inline void rotate_into_plane(Vec3& v, const Vec3& n) {
  const double old2 = v.squaredNorm();
  if (old2 == 0.0) return;
  const double along = v.dot(n);
  v -= along * n;
  const double x = along * along / old2;
  if (x < 1e-5) {
    v *= 1.0 + x * (0.5 + x * (0.375 + x * 0.3125));
    return;
  }
  const double new2 = v.squaredNorm();
  if (new2 > 0.0) v *= std::sqrt(old2 / new2);
}

/// Whether a bond in state st fails (tension before shear), decided without square roots:
///   tension  fn/A + beta |Mb| rbar / I >= sigma_c,
///   shear    |Fs|/A + beta |Mt| rbar / J >= c - (fn/A) tan(phi),
/// each as "the room left for the norm term is gone, or the squared norm term fills it".
[[gnu::always_inline]] inline BondFailure parallel_bond_failure(const BondSection& s, const BondState& st) {
  const double normal_stress = st.fn * s.inv_area();
  const double tension_room = s.sigma_c - normal_stress;
  const double bending = s.beta * s.r_over_inertia();
  if (tension_room <= 0.0 || bending * bending * st.mb.squaredNorm() >= tension_room * tension_room)
    return BondFailure::tension;
  const double shear_room = s.cohesion - normal_stress * s.tan_phi - s.beta * std::abs(st.mt) * s.r_over_polar();
  if (shear_room <= 0.0 || st.fs.squaredNorm() * (s.inv_area() * s.inv_area()) >= shear_room * shear_room)
    return BondFailure::shear;
  return BondFailure::none;
}

/// The peak normal and shear stresses on the bond's periphery, Pa (sigma, tau of the criteria).
inline void parallel_bond_stresses(const BondSection& s, const BondState& st, double& sigma, double& tau) {
  sigma = st.fn * s.inv_area() + s.beta * st.mb.norm() * s.r_over_inertia();
  tau = st.fs.norm() * s.inv_area() + s.beta * std::abs(st.mt) * s.r_over_polar();
}

/// Advances the bond by one step from the relative velocity at the contact point `v_rel` and
/// relative angular velocity `w_rel` (both of j minus i), then checks strength
/// (parallel_bond_failure). `normal(fn, vn, dt, st)` returns the new normal force (the linear
/// bond: fn + kbar A vn dt). sigma and tau are filled when `stresses` is set or the bond fails.
template <class NormalUpdate>
[[gnu::always_inline]] inline BondResult evaluate_parallel_bond_with(const BondSection& s, const Vec3& n,
                                                                     const Vec3& v_rel, const Vec3& w_rel, double dt,
                                                                     BondState& st, NormalUpdate&& normal,
                                                                     bool stresses = true) {
  rotate_into_plane(st.fs, n);
  rotate_into_plane(st.mb, n);

  const double vn = v_rel.dot(n);
  const Vec3 vt = v_rel - vn * n;
  const double wn = w_rel.dot(n);
  const Vec3 wb = w_rel - wn * n;

  st.fn = normal(st.fn, vn, dt, st);  // separating (vn > 0) builds tension
  st.fs -= (s.ks_area() * dt) * vt;
  st.mt -= s.ks_polar() * wn * dt;
  st.mb -= (s.kn_inertia() * dt) * wb;

  BondResult out;
  out.force = -st.fn * n + st.fs;
  out.moment = st.mt * n + st.mb;
  out.failure = parallel_bond_failure(s, st);
  if (stresses || out.failure != BondFailure::none) parallel_bond_stresses(s, st, out.sigma, out.tau);
  return out;
}

/// The linear parallel bond: evaluate_parallel_bond_with() with the linear normal increment.
[[gnu::always_inline]] inline BondResult evaluate_parallel_bond(const BondSection& s, const Vec3& n,
                                                                const Vec3& v_rel, const Vec3& w_rel,
                                                                double dt, BondState& st, bool stresses = true) {
  const auto linear = [&s](double fn, double vn, double h, BondState&) { return fn + s.kn_area() * vn * h; };
  return evaluate_parallel_bond_with(s, n, v_rel, w_rel, dt, st, linear, stresses);
}

/// Strain energy stored in a bond, J.
inline double bond_strain_energy(const BondSection& s, const BondState& st) {
  const double a = s.area();
  return 0.5 * (st.fn * st.fn / (s.kn * a) + st.fs.squaredNorm() / (s.ks * a) +
                st.mt * st.mt / (s.ks * s.polar()) + st.mb.squaredNorm() / (s.kn * s.inertia()));
}

}  // namespace ballast
