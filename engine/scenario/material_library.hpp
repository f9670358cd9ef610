#pragma once
// Named material sets: the micro-properties of seed 002 (Ngo, Indraratna et al., PFC3D 5.0
// geocell-reinforced ballast; ../shared/spec/ballast-chamber.md sections 1-3) as data a scenario
// refers to by name (`preset: seed002.ballast`). The YAML schema lets keys given next to a preset
// override it. Stiffness is by PFC's deformability method (spec::Contact / spec::Bond emod, kratio).

#include "engine/scenario/spec.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ballast::spec {

/// How a table's contact "damping ratio" is applied; the seed tables do not say.
enum class DampingReading {
  local,    ///< PFC local (non-viscous) damping of the spheres, alpha = ratio; no contact dashpots
  dashpot,  ///< normal and shear contact dashpots at this fraction of critical damping
};

/// A linear-contact preset (deformability method: kn = pi rmin^2 E* / L, ks = kn / kratio).
struct ContactPreset {
  std::string_view name;
  double emod;           ///< E*, Pa
  double kratio;         ///< kn / ks
  double friction;       ///< mu
  double damping_ratio;  ///< the table's "damping ratio", read as DampingReading says
  std::string_view source;
};

/// A linear-parallel-bond preset (kbar_n = E*_bar / L, kbar_s = kbar_n / kratio).
struct BondPreset {
  std::string_view name;
  double gap;               ///< install gap, m
  double emod;              ///< E*_bar, Pa
  double kratio;            ///< kbar_n / kbar_s
  double tensile_strength;  ///< sigma_c, Pa
  double cohesion;          ///< c, Pa
  double friction_angle;    ///< phi, rad
  std::string_view source;
};

/// A material (density) preset.
struct MaterialPreset {
  std::string_view name;
  double density;  ///< kg/m^3
  std::string_view source;
};

/// Every preset of each kind, in a fixed order.
std::span<const ContactPreset> contact_presets();
std::span<const BondPreset> bond_presets();
std::span<const MaterialPreset> material_presets();

/// The preset of that name, or nullptr.
const ContactPreset* find_contact_preset(std::string_view name);
const BondPreset* find_bond_preset(std::string_view name);
const MaterialPreset* find_material_preset(std::string_view name);

/// The names of every preset of a kind, for messages.
std::vector<std::string> contact_preset_names();
std::vector<std::string> bond_preset_names();
std::vector<std::string> material_preset_names();

/// The contact a preset describes (materials left empty). With DampingReading::dashpot the ratio
/// goes to both dashpots; with local the dashpots are off and local_damping() gives the ratio.
Contact make_contact(const ContactPreset& preset, DampingReading reading);
/// The bond a preset describes (materials left empty; radius multiplier, moment factor and
/// same_body_only at their defaults).
Bond make_bond(const BondPreset& preset);
/// The PFC local damping coefficient a preset asks for under `reading` (none for dashpot).
std::optional<double> local_damping(const ContactPreset& preset, DampingReading reading);

}  // namespace ballast::spec
