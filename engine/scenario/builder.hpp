#pragma once
// Turns a validated scenario description into a System: materials and laws, spheres from their
// sources, walls. File-based sphere sources (LAMMPS data) are resolved by io/ beforehand.

#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"
#include "engine/walls/wall.hpp"

#include <string>

namespace ballast {

/// Fills `system` from `scenario`. Throws std::invalid_argument naming the scenario key at fault.
void build_system(const spec::Scenario& scenario, System& system);

/// The contact effects a scenario contact asks for (Hertz-Mindlin moduli mixed from both
/// materials, damping factors, rolling, fouling); `key` names the contact in errors.
ContactEffects make_contact_effects(const spec::Contact& contact, const std::string& key);

/// The linear contact law a scenario contact describes (also used by `ballast report` to turn
/// overlaps of a snapshot into normal forces); `key` names the contact in errors.
LinearContactLaw make_contact_law(const spec::Contact& contact, const std::string& key);

/// The wall drive a scenario motion describes (`area` is the wall's area for stress targets).
WallDrive make_drive(const spec::WallMotion& motion, double area, double time);

/// The wall geometry a scenario geometry describes (reads STL files).
WallGeometry make_geometry(const spec::WallGeometry& geometry);

}  // namespace ballast
