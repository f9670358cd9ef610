#pragma once
// Non-linear normal responses of the parallel bond (engine/effects/README.md), each a normal
// update for evaluate_parallel_bond_with(); shear, twist and bending stay linear.
//
// Elasto-plastic bond (`nonlinear_bond`): 1D plasticity of the axial force with linear kinematic
// hardening (Simo & Hughes 1998, "Computational Inelasticity", sec. 1.3). Elastic stiffness
// k = kbar A, yield force F_y = sigma_y A, post-yield tangent h k, so the hardening modulus is
// H = k h / (1 - h) per unit plastic displacement and the back force Q = H u_p. The trial force
// F + k du returns to |F - Q| = F_y when it leaves it (exact in 1D for linear hardening):
// loading beyond yield follows the bilinear curve, unloading is elastic with slope k (a
// permanent set u_p at zero force), yield in reverse at Q - F_y (Bauschinger). Failure is still
// the bond's strength check at sigma_c.
//
// Crack closure (`crack_closure`): in compression (normal displacement u < 0, strain
// eps = -u / L, L = R1 + R2) open micro-cracks lower the stiffness to
//   kbar_eff = kbar (1 - d0 exp(-eps / eps_c)),
// Walsh's (1965) closing cracks as a mean field: a fraction d0 of the stiffness is lost to cracks
// whose closure strains are spread exponentially with mean eps_c. Integrated exactly per step,
// F(u) = k (u + R(u)), R(u) = d0 L eps_c (1 - exp(min(u, 0) / (L eps_c))): a non-linear elastic
// law, the same path in loading and unloading, the linear bond in tension.

#include "engine/bond/parallel_bond.hpp"

#include <algorithm>
#include <cmath>

namespace ballast {

/// The non-linear normal parameters of one bond law (all zero: the linear bond).
struct NonlinearBondParams {
  double yield_stress = 0.0;     ///< Pa, 0 = no yield
  double hardening_ratio = 0.0;  ///< post-yield tangent / elastic, [0, 1]
  double crack_density = 0.0;    ///< d0, [0, 1)
  double closure_strain = 0.0;   ///< eps_c, 0 = cracks closed
  [[nodiscard]] bool plastic() const { return yield_stress > 0.0 && hardening_ratio < 1.0; }
  [[nodiscard]] bool cracked() const { return crack_density > 0.0 && closure_strain > 0.0; }
  [[nodiscard]] bool on() const { return plastic() || cracked(); }
  static NonlinearBondParams of(const ParallelBondLaw& l) {
    return {l.yield_stress, l.hardening_ratio, l.crack_density, l.closure_strain};
  }
};

/// Elasto-plastic normal force after the increment vn dt (tension positive); updates st.up.
inline double plastic_normal_force(const NonlinearBondParams& p, const BondSection& s, double fn, double vn,
                                   double dt, BondState& st) {
  const double k = s.kn_area();
  const double trial = fn + k * vn * dt;
  st.un += vn * dt;
  const double hk = k * p.hardening_ratio / (1.0 - p.hardening_ratio);  // H, N/m
  const double relative = trial - hk * st.up;
  const double excess = std::abs(relative) - p.yield_stress * s.area();
  if (!(excess > 0.0)) return trial;
  const double flow = std::copysign(excess / (k + hk), relative);
  st.up += flow;
  return trial - k * flow;
}

/// Work into the plastic displacement from up0 to up1 along the yield surface |F - Q| = F_y,
/// the integral of (H u_p +- F_y) du_p: dissipated plus stored in the hardening, J.
inline double plastic_work(const NonlinearBondParams& p, const BondSection& s, double up0, double up1) {
  const double hk = s.kn_area() * p.hardening_ratio / (1.0 - p.hardening_ratio);
  return 0.5 * hk * (up1 * up1 - up0 * up0) + p.yield_stress * s.area() * std::abs(up1 - up0);
}

/// The crack-closure term R(u) of F = k (u + R(u)), m.
inline double crack_closure_offset(const NonlinearBondParams& p, double length, double u) {
  if (!(u < 0.0)) return 0.0;
  const double uc = p.closure_strain * length;
  return p.crack_density * uc * -std::expm1(u / uc);
}

/// Crack-closure normal force after the increment vn dt (tension positive); updates st.un.
inline double crack_closure_normal_force(const NonlinearBondParams& p, const BondSection& s, double length,
                                         double fn, double vn, double dt, BondState& st) {
  const double u0 = st.un;
  const double u1 = u0 + vn * dt;
  st.un = u1;
  if (!(u0 < 0.0) && !(u1 < 0.0)) return fn + s.kn_area() * vn * dt;  // tension: the linear bond
  return fn + s.kn_area() * (vn * dt + crack_closure_offset(p, length, u1) - crack_closure_offset(p, length, u0));
}

/// Strain energy of a crack-closure bond, J: bond_strain_energy() with the normal part replaced,
/// in compression, by the integral of F = k (u + R(u)), k (u^2 / 2 + d0 uc (u - uc (exp(u/uc) - 1))).
inline double crack_closure_strain_energy(const NonlinearBondParams& p, const BondSection& s, double length,
                                          const BondState& st) {
  const double all = bond_strain_energy(s, st);
  const double u = st.un;
  if (!(u < 0.0)) return all;
  const double uc = p.closure_strain * length;
  const double normal = s.kn_area() * (0.5 * u * u + p.crack_density * uc * (u - uc * std::expm1(u / uc)));
  return all - 0.5 * st.fn * st.fn / s.kn_area() + normal;
}

}  // namespace ballast
