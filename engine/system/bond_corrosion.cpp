// Parallel-bond stress corrosion applied to the installed bonds (engine/bond/stress_corrosion.hpp).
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
  s = BondSection::make(radius, s.kn, s.ks, s.sigma_c, s.cohesion, s.tan_phi, s.beta);
}

}  // namespace ballast
