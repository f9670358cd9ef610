#pragma once
// Resolves the sphere sources of a scenario that live in other files (LAMMPS data files) into
// explicit sphere lists, so the engine's builder needs no file formats.

#include "engine/scenario/spec.hpp"

namespace ballast::io {

/// Replaces every LAMMPS data source (in `particles` and in the stages' `add_particles`) by one explicit source per atom type (its mapped material),
/// with positions unwrapped, velocities if asked for, and frozen types fully fixed at rest.
/// Throws InputError naming the scenario file and the source key on unmapped types or a
/// density that disagrees with the mapped material.
void resolve_file_sources(spec::Scenario& scenario);

}  // namespace ballast::io
