#pragma once
// Parallel-bond stress corrosion (PSC), Potyondy (2007), "Simulating stress corrosion with a
// bonded-particle model for rock", IJRMMS 44: 677-691. While the bond's tensile stress sigma
// exceeds the threshold sigma_a, its radius shrinks at
//   d rbar / dt = -beta1 exp(beta2 sigma / sigma_c),
// so a bond under constant load fails after a time (static fatigue). The forces and moments the
// bond carries are kept; its stiffness and strength act on the smaller section from then on.

#include "engine/bond/parallel_bond.hpp"

#include <cmath>

namespace ballast {

/// PSC parameters of one bond law (psc_rate = 0: off).
struct StressCorrosionParams {
  double rate = 0.0;       ///< beta1, m/s
  double exponent = 0.0;   ///< beta2, dimensionless
  double threshold = 1.0;  ///< sigma_a / sigma_c
  friend bool operator==(const StressCorrosionParams&, const StressCorrosionParams&) = default;
  [[nodiscard]] bool on() const { return rate > 0.0; }
};

/// The bond radius after one step dt at stress sigma (Pa); 0 means the section is gone.
inline double corroded_radius(const StressCorrosionParams& p, const BondSection& s, double sigma, double dt) {
  if (!(sigma > p.threshold * s.sigma_c) || s.sigma_c <= 0.0) return s.radius;
  const double r = s.radius - p.rate * std::exp(p.exponent * sigma / s.sigma_c) * dt;
  return r > 0.0 ? r : 0.0;
}

}  // namespace ballast
