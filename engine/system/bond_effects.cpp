// Effects on installed parallel bonds: stress corrosion (engine/bond/stress_corrosion.hpp), bond
// dashpots (viscous bond) and the non-linear normal laws (engine/bond/nonlinear_bond.hpp). Called
// from compute_bonds() only when some bond law uses them.
#include "engine/bond/nonlinear_bond.hpp"
#include "engine/bond/stress_corrosion.hpp"
#include "engine/system/system.hpp"

#include <cmath>

namespace ballast {

void System::corrode_bond(std::size_t k, double sigma, double dt) {
  const auto i = static_cast<std::size_t>(bonds.ia[k]);
  const auto j = static_cast<std::size_t>(bonds.ib[k]);
  const ParallelBondLaw* law = laws.bond(particles.material[i], particles.material[j]);
  if (law == nullptr || !(law->psc_rate > 0.0)) return;
  const StressCorrosionParams psc{law->psc_rate, law->psc_exponent, law->psc_threshold};
  BondSection& s = bonds.section[k];
  const double r = corroded_radius(psc, s, sigma, dt);
  if (r == s.radius) return;
  // A vanished section keeps a tiny radius: its stress then exceeds any strength and the next
  // step breaks it through the ordinary strength check (and the break log).
  const double radius = r > 0.0 ? r : 1e-6 * s.radius;
  s.radius = radius;  // the section's constants follow from the radius
}

Vec3 System::bond_dashpot(std::size_t k, const Vec3& n, const Vec3& v_rel, double dt) {
  const auto i = static_cast<std::size_t>(bonds.ia[k]);
  const auto j = static_cast<std::size_t>(bonds.ib[k]);
  const ParallelBondLaw* law = laws.bond(particles.material[i], particles.material[j]);
  if (law == nullptr) return Vec3::Zero();
  // Kelvin-Voigt dashpots across the bond, c = 2 beta sqrt(m* k) with the bond's own stiffness
  // k = kbar A (normal) or kbar_s A (shear), m* the contact effective mass of the pair. They act
  // on the velocities only: the bond's stresses and strength checks use its elastic forces.
  const BondSection& s = bonds.section[k];
  const double m = effective_mass(contact_inv_mass_[i] + contact_inv_mass_[j], i, j);
  const double vn = v_rel.dot(n);
  const Vec3 vt = v_rel - vn * n;
  const double cn = critical_part(law->damping_normal, m, s.kn_area());
  const double cs = critical_part(law->damping_shear, m, s.ks_area());
  const Vec3 f = -cn * vn * n - cs * vt;
  energy.dashpot -= f.dot(v_rel) * dt;
  return f;
}

BondResult System::evaluate_bond_law(std::size_t k, const Vec3& n, const Vec3& v_rel, const Vec3& w_rel,
                                     double dt) {
  const auto i = static_cast<std::size_t>(bonds.ia[k]);
  const auto j = static_cast<std::size_t>(bonds.ib[k]);
  const BondSection& s = bonds.section[k];
  BondState& st = bonds.state[k];
  const ParallelBondLaw* law = laws.bond(particles.material[i], particles.material[j]);
  const NonlinearBondParams nl = law != nullptr ? NonlinearBondParams::of(*law) : NonlinearBondParams{};
  if (nl.plastic()) {
    const double up0 = st.up;
    const BondResult res =
        evaluate_parallel_bond_with(s, n, v_rel, w_rel, dt, st, [&](double fn, double vn, double h, BondState& b) {
          return plastic_normal_force(nl, s, fn, vn, h, b);
        });
    // Plastic work is booked with the dissipation (as the bond dashpots' is), so the ledger
    // closes with the elastic strain energy fn^2 / (2 k).
    if (st.up != up0) energy.dashpot += plastic_work(nl, s, up0, st.up);
    return res;
  }
  if (nl.cracked()) {
    const double length = particles.radius[i] + particles.radius[j];
    return evaluate_parallel_bond_with(s, n, v_rel, w_rel, dt, st, [&](double fn, double vn, double h, BondState& b) {
      return crack_closure_normal_force(nl, s, length, fn, vn, h, b);
    });
  }
  return evaluate_parallel_bond(s, n, v_rel, w_rel, dt, st);
}

double System::bond_energy(std::size_t k) const {
  if (bonds.ib[k] < 0) return bond_strain_energy(bonds.section[k], bonds.state[k]);
  const auto i = static_cast<std::size_t>(bonds.ia[k]);
  const auto j = static_cast<std::size_t>(bonds.ib[k]);
  const ParallelBondLaw* law = laws.bond(particles.material[i], particles.material[j]);
  const NonlinearBondParams nl = law != nullptr ? NonlinearBondParams::of(*law) : NonlinearBondParams{};
  if (!nl.cracked()) return bond_strain_energy(bonds.section[k], bonds.state[k]);
  const double length = particles.radius[i] + particles.radius[j];
  return crack_closure_strain_energy(nl, bonds.section[k], length, bonds.state[k]);
}

}  // namespace ballast
