#include "engine/scenario/material_library.hpp"

#include <algorithm>
#include <array>

namespace ballast::spec {
namespace {

constexpr double degree = pi / 180.0;

// Seed 002 Table 1 (ballast) and Table 2 (geocell); spec ballast-chamber.md sections 2 and 3.
constexpr std::array<ContactPreset, 2> contacts{{
    // Table 1, linear contact ballast-ballast and ballast-wall.
    {"seed002.ballast", 1.2e9, 1.0, 0.28, 0.5, "seed 002 Table 1: linear contact of ballast"},
    // Table 2, linear contact geocell-ballast.
    {"seed002.geocell", 1.5e6, 1.0, 0.18, 0.5, "seed 002 Table 2: linear contact geocell-ballast"},
}};

constexpr std::array<BondPreset, 3> bonds{{
    // Table 1: bond gap 2e-5 mm, within a cluster.
    {"seed002.ballast_bond", 2.0e-8, 1.2e8, 1.0, 1.7e7, 1.65e7, 55.0 * degree,
     "seed 002 Table 1: parallel bond within a ballast cluster"},
    // Table 2: cell wall.
    {"seed002.cell_wall_bond", 0.0, 1.23e6, 1.0, 8.7e6, 1.8e6, 0.0,
     "seed 002 Table 2: parallel bond of the geocell cell wall"},
    // Table 2: junction. The table gives no gap or kratio for it; those of the cell wall (0, 1).
    {"seed002.junction_bond", 0.0, 2.98e8, 1.0, 8.0e6, 3.98e7, 0.0,
     "seed 002 Table 2: parallel bond of the geocell junction (gap, kratio as the cell wall)"},
}};

constexpr std::array<MaterialPreset, 2> materials{{
    {"seed002.ballast", 2500.0, "seed 002 section 2: ballast density"},
    {"seed002.hdpe", 950.0, "seed 002 section 3: HDPE geocell density"},
}};

template <class T, std::size_t N>
const T* find_in(const std::array<T, N>& table, std::string_view name) {
  const auto it = std::find_if(table.begin(), table.end(), [&](const T& p) { return p.name == name; });
  return it == table.end() ? nullptr : &*it;
}

template <class T, std::size_t N>
std::vector<std::string> names_of(const std::array<T, N>& table) {
  std::vector<std::string> out;
  for (const auto& p : table) out.emplace_back(p.name);
  return out;
}

}  // namespace

std::span<const ContactPreset> contact_presets() { return contacts; }
std::span<const BondPreset> bond_presets() { return bonds; }
std::span<const MaterialPreset> material_presets() { return materials; }

const ContactPreset* find_contact_preset(std::string_view name) { return find_in(contacts, name); }
const BondPreset* find_bond_preset(std::string_view name) { return find_in(bonds, name); }
const MaterialPreset* find_material_preset(std::string_view name) { return find_in(materials, name); }

std::vector<std::string> contact_preset_names() { return names_of(contacts); }
std::vector<std::string> bond_preset_names() { return names_of(bonds); }
std::vector<std::string> material_preset_names() { return names_of(materials); }

Contact make_contact(const ContactPreset& preset, DampingReading reading) {
  Contact c;
  c.emod = preset.emod;
  c.kratio = preset.kratio;
  c.friction = preset.friction;
  if (reading == DampingReading::dashpot) {
    c.damping_normal = preset.damping_ratio;
    c.damping_shear = preset.damping_ratio;
  }
  return c;
}

Bond make_bond(const BondPreset& preset) {
  Bond b;
  b.gap = preset.gap;
  b.emod = preset.emod;
  b.kratio = preset.kratio;
  b.tensile_strength = preset.tensile_strength;
  b.cohesion = preset.cohesion;
  b.friction_angle = preset.friction_angle;
  return b;
}

std::optional<double> local_damping(const ContactPreset& preset, DampingReading reading) {
  if (reading == DampingReading::local) return preset.damping_ratio;
  return std::nullopt;
}

}  // namespace ballast::spec
