#pragma once
// Particles added by a stage (the stage key `add_particles`): the seed's staged filling of the
// reinforced chamber, where a ballast layer settles, the geocell pocket is placed on it and the
// rest of the ballast is generated above and poured.
//
// Every rank gathers the spheres already in place (sorted by ID), generates the same new spheres
// from a generator seeded by (scenario seed, stage index), and rank 0 appends them; the rebuild
// that follows migrates each to its owner. What is added therefore does not depend on the rank
// count, only on the spheres in place.

#include "engine/scenario/builder.hpp"
#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"

#include <cstdint>
#include <span>

namespace ballast {

/// Generates and adds the `add_particles` sources of stage `index` of `scenario` to `system`:
/// random sources and cluster assemblies avoid every sphere in place and the ones added before
/// them; other sources (fixed positions) must not overlap them, or with `add_lift` are raised
/// along +z just clear of them. New spheres get IDs after the largest ID in place and new body
/// IDs after the largest body ID, inertial masses by `mass_scaling.factor` (a target step is
/// applied by the runner's time-step choice that follows). Collective. Throws
/// std::invalid_argument naming the scenario file and the source's key. Returns how many were added.
std::int64_t add_stage_particles(const spec::Scenario& scenario, std::size_t index, System& system);

/// The least upward shift dz >= 0, m, at which no sphere of `spheres` moved by dz along +z
/// overlaps a sphere of `obstacles` (touching is allowed).
double clearance_lift(std::span<const SourceSphere> spheres, std::span<const SphereSeed> obstacles);

}  // namespace ballast
