#pragma once
// Geocell strain and rupture from a snapshot (002: average tensile strain of the geocell and
// where it ruptured). The bond normal extension comes from the bond state: the linear bond's
// normal force is kbar A un (fn tension positive), so un = fn / (kbar A); the non-linear laws store
// un itself. Strain = un / L with L = R1 + R2, the length the bond's stiffness kbar = E / L uses.

#include "engine/bond/bond_store.hpp"
#include "engine/core/particles.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ballast::io::report {

/// Strain of a geocell's bonds and the positions of its broken bonds.
struct GeocellStrain {
  std::int64_t spheres = 0;
  std::int64_t bonds_intact = 0, bonds_broken = 0;
  std::int64_t in_tension = 0;        ///< intact bonds with positive strain
  double mean_tensile_strain = 0.0;   ///< mean over the intact bonds in tension
  double mean_strain = 0.0;           ///< mean over all intact bonds (compression negative)
  double max_strain = 0.0;
  std::vector<Vec3> ruptures;         ///< centres of broken geocell bonds (at failure if logged)
};

/// True for a geocell's material as the report and the run's geocell.csv find it by default: a
/// name that starts with "geocell".
bool is_geocell_material(const std::string& name);

/// The normal strain of an intact bond between spheres of radii r1 and r2 (tension positive).
double bond_normal_strain(const BondSection& section, const BondState& state, double r1, double r2);

/// Bonds whose two spheres both have a material with `geocell[material]` true.
GeocellStrain geocell_strain(const Particles& spheres, const BondStore& bonds, const std::vector<bool>& geocell);

}  // namespace ballast::io::report
