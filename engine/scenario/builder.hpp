#pragma once
// Turns a validated scenario description into a System: materials and laws, spheres from their
// sources, walls. File-based sphere sources (LAMMPS data) are resolved by io/ beforehand.

#include "engine/core/body_record.hpp"
#include "engine/generate/packing.hpp"
#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"
#include "engine/walls/wall.hpp"

#include <random>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace ballast {

/// A sphere a particle source made, before it is given an ID.
struct SourceSphere {
  Vec3 x = Vec3::Zero();
  double radius = 0.0;
  MaterialIndex material = 0;
  BodyId body = -1;
  double mass = 0.0;  ///< gravitational mass, kg
  spec::SphereState state;
};

/// What generating a source draws on: the seeded generator, the next free body ID (advanced for
/// every new body), and the spheres already in place that random placement must avoid.
struct SourceContext {
  std::mt19937_64& rng;
  BodyId& next_body;
  std::span<const SphereSeed> obstacles;
  std::vector<BodyRecord>* bodies = nullptr;  ///< generated clusters' records are appended here, if set
};

/// The spheres of one source, in the order the builder adds them; `key` names it in errors.
/// Random sources (without allow_overlap) and cluster assemblies avoid `ctx.obstacles`; other
/// sources put their spheres where they are told.
std::vector<SourceSphere> generate_source(const System& system, const spec::ParticleSource& source,
                                          const std::string& key, SourceContext& ctx);
/// True for the sources that place spheres at random around obstacles (see generate_source).
bool places_around_obstacles(const spec::ParticleSource& source);
/// The first body ID from `start` on that none of `sources` names itself.
BodyId first_free_body(const std::vector<spec::ParticleSource>& sources, BodyId start);
/// Appends `sphere` to the owned spheres of `system` with ID `id` (physical inertial mass).
void add_source_sphere(System& system, const SourceSphere& sphere, ParticleId id);
/// Throws std::invalid_argument unless every pair of `sphere_materials`, and each of them with
/// every wall's material, has a contact law.
void check_contact_laws(const System& system, const std::set<MaterialIndex>& sphere_materials);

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
