#include "io/scenario_yaml.hpp"

#include "engine/scenario/material_library.hpp"
#include "io/input_error.hpp"
#include "io/yaml_overrides.hpp"
#include "io/yaml_reader.hpp"

#include "engine/core/particles.hpp"
#include "engine/system/sphere_group.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <limits>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ballast::io {
namespace {

using yaml::Context;
using yaml::MapReader;
using yaml::Range;

constexpr double degree = pi / 180.0;

/// Names defined so far, for reference checks.
struct Names {
  std::vector<std::string> materials;
  std::vector<std::string> walls;
  std::vector<double> wall_areas;
  std::vector<std::string> groups;  ///< sphere groups defined by the stages read so far
};

/// Local damping asked for by contact presets read as `damping_reading: local`, and where.
struct PresetDamping {
  bool explicit_global = false;  ///< the scenario sets local_damping itself, which wins
  std::optional<double> value;
  std::string path;
};

std::string element_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string format_vec(const Vec3& v) {
  std::ostringstream out;
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

std::size_t index_of(const std::vector<std::string>& names, const std::string& name) {
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

// A reference to a defined name (material, wall); `what` is "material" or "wall".
std::string read_reference(const Context& ctx, const YAML::Node& node, const std::string& path,
                           const std::vector<std::string>& defined, const std::string& what) {
  const std::string name = yaml::read_string(ctx, node, path);
  if (index_of(defined, name) == defined.size()) {
    const std::string none = defined.empty() ? " (no " + what + "s are defined)" : "";
    ctx.fail(node, path, "unknown " + what + " '" + name + "'" + yaml::suggest(name, defined) + none);
  }
  return name;
}

void check_box(const MapReader& m, const Vec3& lo, const Vec3& hi) {
  if (!(lo.array() < hi.array()).all())
    m.fail("hi", "expected hi > lo in every component, got lo = " + format_vec(lo) +
                     ", hi = " + format_vec(hi));
}

// A pair of material names; the order does not matter.
std::pair<std::string, std::string> read_material_pair(const MapReader& m, const Names& names) {
  const std::string path = m.path("materials");
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at("materials"), path, 2);
  if (list.size() != 2)
    m.fail("materials", "expected a list of 2 material names, got " +
                            std::to_string(list.size()));
  return {read_reference(m.ctx(), list[0], element_path(path, 0), names.materials, "material"),
          read_reference(m.ctx(), list[1], element_path(path, 1), names.materials, "material")};
}

// Stiffness is given directly (kn, optional ks) or by the deformability method (emod, kratio);
// a preset supplies emod and kratio, so with one neither is required.
void check_stiffness_keys(const MapReader& m, bool preset = false) {
  const bool kn = m.has("kn"), emod = m.has("emod");
  if (kn && emod) m.fail("emod", "give the stiffness either by kn or by emod, not both");
  if (!kn && !emod && !preset)
    m.fail("", "missing stiffness: give kn (and optionally ks or kratio) or emod (and kratio)");
  if (emod && m.has("ks")) m.fail("ks", "ks cannot be combined with emod; set kratio instead");
  if (m.has("ks") && m.has("kratio")) m.fail("kratio", "give either ks or kratio, not both");
}

void check_unique_pair(const MapReader& m, std::vector<std::pair<std::string, std::string>>& seen,
                       const std::pair<std::string, std::string>& pair) {
  for (const auto& [a, b] : seen) {
    if ((a == pair.first && b == pair.second) || (a == pair.second && b == pair.first))
      m.fail("materials", "a second entry for the material pair [" + pair.first + ", " +
                              pair.second + "]");
  }
  seen.push_back(pair);
}

// The preset named by the entry's `preset` key; an unknown name lists the known ones.
template <class Preset>
const Preset* read_preset(const MapReader& m, const Preset* (*find)(std::string_view),
                          const std::vector<std::string>& known, const std::string& what) {
  if (!m.has("preset")) return nullptr;
  const std::string name = m.string("preset");
  const Preset* p = find(name);
  if (p == nullptr) {
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    m.fail("preset", "unknown " + what + " preset '" + name + "'; known: " + list + yaml::suggest(name, known));
  }
  return p;
}

std::vector<spec::Material> read_materials(const Context& ctx, const YAML::Node& node,
                                           const std::string& path, Names& names) {
  std::vector<spec::Material> out;
  const YAML::Node& list = yaml::require_list(ctx, node, path, 1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader m(ctx, list[i], element_path(path, i));
    m.allow({"name", "preset", "density"}, "a material");
    const spec::MaterialPreset* preset =
        read_preset(m, &spec::find_material_preset, spec::material_preset_names(), "material");
    spec::Material mat;
    mat.name = m.string("name");
    if (index_of(names.materials, mat.name) != names.materials.size())
      m.fail("name", "duplicate material name '" + mat.name + "'");
    // 0 is allowed: a wall-only material has no mass.
    mat.density = preset ? m.number_or("density", Range::non_negative, "kg/m^3", preset->density)
                         : m.number("density", Range::non_negative, "kg/m^3");
    names.materials.push_back(mat.name);
    out.push_back(mat);
  }
  return out;
}

// A number or a list of two (one per material of the pair); `rigid` allowed for a modulus.
std::array<double, 2> read_pair_values(const MapReader& m, std::string_view key, Range range,
                                       std::string_view unit, bool allow_rigid) {
  const YAML::Node& node = m.at(key);
  auto one = [&](const YAML::Node& v, const std::string& path) {
    if (allow_rigid && v.IsScalar() && v.Scalar() == "rigid") return std::numeric_limits<double>::infinity();
    return yaml::read_number(m.ctx(), v, path, range, unit);
  };
  if (!node.IsSequence()) {
    const double v = one(node, m.path(key));
    return {v, v};
  }
  const YAML::Node& list = yaml::require_list(m.ctx(), node, m.path(key), 2);
  if (list.size() != 2)
    m.fail(key, "expected one value or a list of 2 (one per material), got " + std::to_string(list.size()));
  return {one(list[0], element_path(m.path(key), 0)), one(list[1], element_path(m.path(key), 1))};
}

// The effect keys of a contact (engine/effects/README.md).
void read_contact_effects(const MapReader& m, spec::Contact& c) {
  c.model = m.has("model") && m.choice("model", {"linear", "hertz_mindlin"}) == 1 ? spec::Contact::Model::hertz_mindlin
                                                                                 : spec::Contact::Model::linear;
  const bool hertz = c.model == spec::Contact::Model::hertz_mindlin;
  for (const char* key : {"youngs_modulus", "poisson", "hertz_damping", "restitution"}) {
    if (!hertz && m.has(key)) m.fail(key, std::string(key) + " needs model: hertz_mindlin");
  }
  if (hertz) {
    // The linear model's stiffness and dashpot keys may stay (ignored), so that one override
    // `contacts.N.model=hertz_mindlin` switches a linear scenario over (ballast loop does).
    c.youngs_modulus = read_pair_values(m, "youngs_modulus", Range::positive, "Pa", true);
    c.poisson = read_pair_values(m, "poisson", Range::fraction_open, "", false);
    for (double nu : c.poisson)
      if (nu >= 0.5) m.fail("poisson", "expected a Poisson's ratio below 0.5");
    if (std::isinf(c.youngs_modulus[0]) && std::isinf(c.youngs_modulus[1]))
      m.fail("youngs_modulus", "both materials rigid: the contact has no stiffness");
    const std::size_t d = m.has("hertz_damping") ? m.choice("hertz_damping", {"none", "tsuji", "restitution"}) : 0;
    c.hertz_damping = static_cast<spec::Contact::HertzDamping>(d);
    c.restitution = m.number_or("restitution", Range::fraction, "", 1.0);
    if (!(c.restitution > 0.0)) m.fail("restitution", "expected a restitution in (0, 1]");
    if (d == 0 && m.has("restitution")) m.fail("restitution", "restitution needs hertz_damping: tsuji or restitution");
  }
  c.rolling_friction = m.number_or("rolling_friction", Range::non_negative, "", 0.0);
  c.twisting_friction = m.number_or("twisting_friction", Range::non_negative, "", 0.0);
  c.adhesion = m.number_or("adhesion", Range::non_negative, "N", 0.0);
  c.fouling_index = m.number_or("fouling_index", Range::fraction, "", 0.0);
  c.fouling_friction_loss = m.number_or("fouling_friction_loss", Range::fraction, "", 0.0);
}

spec::Contact read_contact(const MapReader& m, const Names& names, PresetDamping& damping) {
  m.allow({"materials", "preset", "damping_reading", "kn", "ks", "emod", "kratio", "damping_normal",
           "damping_shear", "gamma_normal", "gamma_shear", "friction", "no_tension", "model", "youngs_modulus",
           "poisson", "hertz_damping", "restitution", "rolling_friction", "twisting_friction",
           "adhesion", "fouling_index", "fouling_friction_loss", "same_body"},
          "a contact");
  const spec::ContactPreset* preset =
      read_preset(m, &spec::find_contact_preset, spec::contact_preset_names(), "contact");
  if (m.has("damping_reading") && !preset)
    m.fail("damping_reading", "damping_reading says how a preset's damping ratio is applied; "
                              "give a preset, or set damping_normal/damping_shear directly");
  spec::Contact c;
  if (preset) {
    const auto reading = static_cast<spec::DampingReading>(
        m.has("damping_reading") ? m.choice("damping_reading", {"local", "dashpot"}) : 0);
    c = spec::make_contact(*preset, reading);
    // A preset's stiffness is by emod; kn given next to it replaces that.
    if (m.has("kn")) c.emod.reset();
    if (const auto alpha = spec::local_damping(*preset, reading)) {
      if (!damping.explicit_global && damping.value && *damping.value != *alpha)
        m.fail("preset", "its local damping " + std::to_string(*alpha) + " differs from the " +
                             std::to_string(*damping.value) + " of " + damping.path +
                             "; set the top-level local_damping explicitly");
      damping.value = alpha;
      damping.path = m.path("preset");
    }
  }
  std::tie(c.material_a, c.material_b) = read_material_pair(m, names);
  read_contact_effects(m, c);
  if (c.model == spec::Contact::Model::linear) check_stiffness_keys(m, preset != nullptr);
  c.kn = m.opt_number("kn", Range::positive, "N/m");
  c.ks = m.opt_number("ks", Range::positive, "N/m");
  if (m.has("emod")) c.emod = m.opt_number("emod", Range::positive, "Pa");
  c.kratio = m.number_or("kratio", Range::positive, "", c.kratio);
  if (m.has("damping_normal") && m.has("gamma_normal"))
    m.fail("gamma_normal", "give either damping_normal or gamma_normal, not both");
  if (m.has("damping_shear") && m.has("gamma_shear"))
    m.fail("gamma_shear", "give either damping_shear or gamma_shear, not both");
  // A rate-form dashpot given next to a preset replaces the preset's ratio-form one.
  if (m.has("gamma_normal")) c.damping_normal = 0.0;
  if (m.has("gamma_shear")) c.damping_shear = 0.0;
  c.damping_normal = m.number_or("damping_normal", Range::fraction, "", c.damping_normal);
  c.damping_shear = m.number_or("damping_shear", Range::fraction, "", c.damping_shear);
  c.gamma_normal = m.number_or("gamma_normal", Range::non_negative, "1/s", 0.0);
  c.gamma_shear = m.number_or("gamma_shear", Range::non_negative, "1/s", 0.0);
  c.friction = preset ? m.number_or("friction", Range::non_negative, "", c.friction)
                      : m.number("friction", Range::non_negative, "");
  c.no_tension = m.boolean_or("no_tension", false);
  c.same_body = m.boolean_or("same_body", true);
  return c;
}

spec::Bond read_bond(const MapReader& m, const Names& names) {
  m.allow({"materials", "preset", "gap", "radius_multiplier", "kn", "ks", "emod", "kratio",
           "tensile_strength", "cohesion", "friction_angle_deg", "moment_factor",
           "same_body_only", "psc_rate", "psc_exponent", "psc_threshold", "incremental_contact",
           "damping_normal", "damping_shear", "yield_stress", "hardening_ratio", "crack_density",
           "closure_strain"},
          "a bond");
  const spec::BondPreset* preset =
      read_preset(m, &spec::find_bond_preset, spec::bond_preset_names(), "bond");
  spec::Bond b;
  if (preset) {
    b = spec::make_bond(*preset);
    if (m.has("kn")) b.emod.reset();
  }
  std::tie(b.material_a, b.material_b) = read_material_pair(m, names);
  check_stiffness_keys(m, preset != nullptr);
  b.gap = m.number_or("gap", Range::non_negative, "m", b.gap);
  b.radius_multiplier = m.number_or("radius_multiplier", Range::positive, "", 1.0);
  b.kn = m.opt_number("kn", Range::positive, "Pa/m");
  b.ks = m.opt_number("ks", Range::positive, "Pa/m");
  if (m.has("emod")) b.emod = m.opt_number("emod", Range::positive, "Pa");
  b.kratio = m.number_or("kratio", Range::positive, "", b.kratio);
  b.tensile_strength = preset ? m.number_or("tensile_strength", Range::non_negative, "Pa", b.tensile_strength)
                              : m.number("tensile_strength", Range::non_negative, "Pa");
  b.cohesion = preset ? m.number_or("cohesion", Range::non_negative, "Pa", b.cohesion)
                      : m.number("cohesion", Range::non_negative, "Pa");
  if (m.has("friction_angle_deg")) {
    const double phi = m.number("friction_angle_deg", Range::non_negative, "degrees");
    if (phi >= 90.0)
      m.fail("friction_angle_deg", "expected a friction angle below 90 degrees, got " +
                                       yaml::describe(*m.find("friction_angle_deg")));
    b.friction_angle = phi * degree;
  }
  b.moment_factor = m.number_or("moment_factor", Range::fraction, "", 1.0);
  b.same_body_only = m.boolean_or("same_body_only", true);
  b.psc_rate = m.number_or("psc_rate", Range::non_negative, "m/s", 0.0);
  b.psc_exponent = m.number_or("psc_exponent", Range::non_negative, "", 0.0);
  b.psc_threshold = m.number_or("psc_threshold", Range::fraction, "", 1.0);
  b.incremental_contact = m.boolean_or("incremental_contact", false);
  b.damping_normal = m.number_or("damping_normal", Range::fraction_open, "", 0.0);
  b.damping_shear = m.number_or("damping_shear", Range::fraction_open, "", 0.0);
  b.yield_stress = m.number_or("yield_stress", Range::non_negative, "Pa", 0.0);
  b.hardening_ratio = m.number_or("hardening_ratio", Range::fraction, "", 0.0);
  b.crack_density = m.number_or("crack_density", Range::fraction_open, "", 0.0);
  b.closure_strain = m.number_or("closure_strain", Range::non_negative, "", 0.0);
  // The crack-closure law is elastic; plasticity on top of it is not implemented.
  if (b.yield_stress > 0.0 && b.crack_density > 0.0)
    m.fail("crack_density", "a bond is either elasto-plastic (yield_stress) or crack-closing (crack_density), not both");
  return b;
}

std::vector<spec::SievePoint> read_psd(const Context& ctx, const YAML::Node& node,
                                       const std::string& path) {
  const YAML::Node& list = yaml::require_list(ctx, node, path, 2);
  std::vector<spec::SievePoint> psd;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader m(ctx, list[i], element_path(path, i));
    m.allow({"size", "passing"}, "a sieve point");
    spec::SievePoint p;
    p.size = m.number("size", Range::positive, "m");
    p.percent_passing = m.number("passing", Range::non_negative, "percent");
    if (p.percent_passing > 100.0)
      m.fail("passing", "expected a percentage in [0, 100], got " + yaml::describe(*m.find("passing")));
    if (!psd.empty() && p.size <= psd.back().size)
      m.fail("size", "sieve sizes must increase down the list");
    if (!psd.empty() && p.percent_passing < psd.back().percent_passing)
      m.fail("passing", "percent passing must not decrease as the size increases");
    psd.push_back(p);
  }
  if (psd.back().percent_passing != 100.0)
    ctx.fail(list[list.size() - 1], element_path(path, list.size() - 1),
             "the largest sieve size must have 100 percent passing");
  return psd;
}

spec::ExplicitSource read_explicit(const MapReader& m, const spec::SphereState& state) {
  spec::ExplicitSource src;
  const std::string path = m.path("spheres");
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at("spheres"), path, 1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader s(m.ctx(), list[i], element_path(path, i));
    s.allow({"position", "radius", "velocity", "angular_velocity", "body", "fixity"}, "a sphere");
    spec::ExplicitSphere sphere;
    sphere.position = s.vec3("position", "m");
    sphere.radius = s.number("radius", Range::positive, "m");
    // Per-sphere values default to the source's.
    sphere.velocity = s.vec3_or("velocity", "m/s", state.velocity);
    sphere.angular_velocity = s.vec3_or("angular_velocity", "rad/s", state.angular_velocity);
    sphere.body = s.integer_or("body", -1, -1);
    sphere.fixity = s.fixity_or("fixity", state.fixity);
    src.spheres.push_back(sphere);
  }
  return src;
}

spec::LatticeSource read_lattice(const MapReader& m) {
  spec::LatticeSource src;
  if (m.has("kind"))
    src.kind = static_cast<spec::LatticeSource::Kind>(m.choice("kind", {"cubic", "hexagonal"}));
  src.lo = m.vec3("lo", "m");
  src.hi = m.vec3("hi", "m");
  check_box(m, src.lo, src.hi);
  src.radius = m.number("radius", Range::positive, "m");
  src.spacing = m.number_or("spacing", Range::non_negative, "m", 0.0);
  if (src.spacing > 0.0 && src.spacing < 2.0 * src.radius)
    m.fail("spacing", "a spacing below 2 * radius would overlap the spheres");
  if (((src.hi - src.lo).array() < 2.0 * src.radius).any())
    m.fail("radius", "the lattice box is smaller than one sphere");
  return src;
}

spec::RandomSource read_random(const MapReader& m) {
  spec::RandomSource src;
  src.lo = m.vec3("lo", "m");
  src.hi = m.vec3("hi", "m");
  check_box(m, src.lo, src.hi);
  if (m.has("psd")) src.psd = read_psd(m.ctx(), m.at("psd"), m.path("psd"));
  // With a PSD the radius bounds default to its smallest and largest sieve sizes.
  const bool need_radii = src.psd.empty();
  src.radius_min = need_radii ? m.number("radius_min", Range::positive, "m")
                              : m.number_or("radius_min", Range::positive, "m",
                                            0.5 * src.psd.front().size);
  src.radius_max = need_radii ? m.number("radius_max", Range::positive, "m")
                              : m.number_or("radius_max", Range::positive, "m",
                                            0.5 * src.psd.back().size);
  if (src.radius_max < src.radius_min)
    m.fail("radius_max", "radius_max must not be smaller than radius_min");
  if (m.has("porosity") == m.has("count"))
    m.fail(m.has("count") ? "count" : "", "give exactly one of porosity or count");
  src.porosity = m.opt_number("porosity", Range::open_fraction, "");
  src.count = m.opt_integer("count", 1);
  src.max_attempts = m.integer_or("max_attempts", 1, src.max_attempts);
  src.allow_overlap = m.boolean_or("allow_overlap", false);
  if (!src.psd.empty() && !src.porosity) m.fail("count", "a size distribution ('psd') needs a target porosity");
  return src;
}

spec::LammpsDataSource read_lammps(const MapReader& m, const Names& names) {
  spec::LammpsDataSource src;
  src.file = m.ctx().resolve_path(m.string("file"));
  const MapReader types(m.ctx(), m.at("types"), m.path("types"));
  if (types.entries().empty()) m.fail("types", "expected at least one 'type: material' entry");
  for (const auto& entry : types.entries()) {
    const std::string path = types.path(entry.key);
    const std::int64_t type = yaml::read_integer(m.ctx(), entry.key_node, path, 1);
    if (type > INT_MAX) m.ctx().fail(entry.key_node, path, "LAMMPS atom type out of range");
    src.type_material.emplace_back(
        static_cast<int>(type),
        read_reference(m.ctx(), entry.value, path, names.materials, "material"));
  }
  if (m.has("frozen_types")) {
    const std::string path = m.path("frozen_types");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("frozen_types"), path, 0);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::int64_t type = yaml::read_integer(m.ctx(), list[i], element_path(path, i), 1);
      const bool mapped = std::any_of(src.type_material.begin(), src.type_material.end(),
                                      [&](const auto& tm) { return tm.first == type; });
      if (!mapped)
        m.ctx().fail(list[i], element_path(path, i),
                     "frozen type " + std::to_string(type) + " is not mapped in 'types'");
      src.frozen_types.push_back(static_cast<int>(type));
    }
  }
  src.read_velocities = m.boolean_or("read_velocities", true);
  return src;
}

spec::ClusterSource read_cluster(const MapReader& m) {
  spec::ClusterSource src;
  src.template_file = m.ctx().resolve_path(m.string("template"));
  src.size = m.number("size", Range::positive, "m");
  src.center = m.vec3("center", "m");
  if (m.has("orientation")) {
    static const std::vector<std::string> poses{"template", "rest"};
    src.orientation = static_cast<spec::ClusterSource::Orientation>(m.choice("orientation", poses));
  }
  src.rotation = m.vec3_or("rotation_deg", "degrees", Vec3::Zero()) * degree;
  src.body = m.integer_or("body", 0, -1);
  return src;
}

// Many clusters: templates (and shares), a grading in a size measure, a box and a porosity or count.
spec::ClusterAssemblySource read_clusters(const MapReader& m) {
  spec::ClusterAssemblySource src;
  const std::string tpath = m.path("templates");
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at("templates"), tpath, 1);
  for (std::size_t i = 0; i < list.size(); ++i)
    src.template_files.push_back(m.ctx().resolve_path(yaml::read_string(m.ctx(), list[i], element_path(tpath, i))));
  if (m.has("shares")) {
    const std::string path = m.path("shares");
    const YAML::Node& sh = yaml::require_list(m.ctx(), m.at("shares"), path, 1);
    if (sh.size() != list.size()) m.fail("shares", "expected one share per template (" + std::to_string(list.size()) + ")");
    double sum = 0.0;
    for (std::size_t i = 0; i < sh.size(); ++i) {
      src.shares.push_back(yaml::read_number(m.ctx(), sh[i], element_path(path, i), Range::non_negative, ""));
      sum += src.shares.back();
    }
    if (!(sum > 0.0)) m.fail("shares", "the shares must not all be zero");
  }
  src.psd = read_psd(m.ctx(), m.at("psd"), m.path("psd"));
  if (m.has("size_measure"))
    src.size_measure = static_cast<spec::ClusterAssemblySource::SizeMeasure>(
        m.choice("size_measure", {"enclosing", "volume", "sieve"}));
  src.lo = m.vec3("lo", "m");
  src.hi = m.vec3("hi", "m");
  check_box(m, src.lo, src.hi);
  if (m.has("porosity") == m.has("count"))
    m.fail(m.has("count") ? "count" : "", "give exactly one of porosity or count");
  src.porosity = m.opt_number("porosity", Range::open_fraction, "");
  src.count = m.opt_integer("count", 1);
  src.max_attempts = m.integer_or("max_attempts", 1, src.max_attempts);
  if (m.has("mass")) src.union_mass = m.choice("mass", {"union", "spheres"}) == 0;
  return src;
}

// A geocell pocket (engine/generate/geocell_pocket.hpp); defaults are seed 002's junction.
spec::GeocellPocketSource read_geocell_pocket(const MapReader& m, const Names& names) {
  spec::GeocellPocketSource src;
  src.junction_material = read_reference(m.ctx(), m.at("junction_material"), m.path("junction_material"),
                                         names.materials, "material");
  src.center = m.vec3("center", "m");
  src.length = m.number("length", Range::positive, "m");
  src.width = m.number("width", Range::positive, "m");
  src.height = m.number("height", Range::positive, "m");
  src.sphere_radius = m.number("sphere_radius", Range::positive, "m");
  src.wall_thickness = m.number("wall_thickness", Range::positive, "m");
  src.junction_length = m.number_or("junction_length", Range::non_negative, "m", 10.5e-3);
  src.junction_thickness = m.number_or("junction_thickness", Range::positive, "m", 4.0e-3);
  src.shape_exponent = m.number_or("shape_exponent", Range::positive, "", 1.5);
  src.spacing = m.number_or("spacing", Range::positive, "m", 1.9 * src.sphere_radius);
  src.body = m.integer_or("body", 0, -1);
  const double r = src.sphere_radius;
  if (src.wall_thickness < 2.0 * r)
    m.fail("wall_thickness", "expected at least 2 * sphere_radius = " + std::to_string(2.0 * r) +
                                 " m: the wall is a monolayer of spheres of that diameter");
  if (src.junction_thickness < src.wall_thickness)
    m.fail("junction_thickness", "expected at least wall_thickness (" + std::to_string(src.wall_thickness) + " m)");
  if (src.height < 2.0 * r) m.fail("height", "expected at least 2 * sphere_radius: one ring of spheres");
  if (std::min(src.length, src.width) < 10.0 * r)
    m.fail(src.length < src.width ? "length" : "width", "expected at least 10 * sphere_radius");
  if (src.shape_exponent < 1.0)
    m.fail("shape_exponent", "expected p >= 1 (1 a diamond, 2 an ellipse; below 1 the outline is concave)");
  if (!(src.spacing > 2.0 * r / std::sqrt(3.0) && src.spacing < 2.0 * r))
    m.fail("spacing", "expected a centre distance in (2 r / sqrt(3), 2 r) = (" + std::to_string(2.0 * r / std::sqrt(3.0)) +
                          ", " + std::to_string(2.0 * r) + ") m: neighbours overlap (and bond at gap 0), second "
                          "neighbours do not");
  const double chord = std::hypot(0.5 * src.length, 0.5 * src.width);
  if (src.junction_length >= chord)
    m.fail("junction_length", "expected less than the junction-to-junction chord " + std::to_string(chord) +
                                  " m, so the four junction zones stay apart");
  return src;
}

spec::ParticleSource read_source(const MapReader& m, const Names& names) {
  static const std::vector<std::string> kinds{"explicit", "lattice", "random", "lammps_data", "cluster",
                                              "clusters", "geocell_pocket"};
  const std::size_t kind = m.choice("type", kinds);
  const std::string what = "particle type '" + kinds[kind] + "'";
  switch (kind) {
    case 0:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "spheres"}, what);
      break;
    case 1:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "kind", "lo", "hi",
               "radius", "spacing"},
              what);
      break;
    case 2:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "lo", "hi",
               "radius_min", "radius_max", "psd", "porosity", "count", "max_attempts", "allow_overlap"},
              what);
      break;
    case 3:
      m.allow({"type", "velocity", "angular_velocity", "fixity", "file", "types", "frozen_types",
               "read_velocities"},
              what);
      break;
    case 4:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "template", "size", "center",
               "orientation", "rotation_deg", "body"},
              what);
      break;
    case 5:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "templates", "shares", "psd",
               "size_measure", "lo", "hi", "porosity", "count", "max_attempts", "mass"},
              what);
      break;
    default:
      m.allow({"type", "material", "velocity", "angular_velocity", "fixity", "junction_material", "center", "length",
               "width", "height", "sphere_radius", "wall_thickness", "junction_length", "junction_thickness",
               "shape_exponent", "spacing", "body"},
              what);
  }
  spec::ParticleSource src;
  if (kind != 3)
    src.material = read_reference(m.ctx(), m.at("material"), m.path("material"), names.materials,
                                  "material");
  src.state.velocity = m.vec3_or("velocity", "m/s", Vec3::Zero());
  src.state.angular_velocity = m.vec3_or("angular_velocity", "rad/s", Vec3::Zero());
  src.state.fixity = m.fixity_or("fixity", 0);
  switch (kind) {
    case 0: src.kind = read_explicit(m, src.state); break;
    case 1: src.kind = read_lattice(m); break;
    case 2: src.kind = read_random(m); break;
    case 3: src.kind = read_lammps(m, names); break;
    case 4: src.kind = read_cluster(m); break;
    case 5: src.kind = read_clusters(m); break;
    default: src.kind = read_geocell_pocket(m, names);
  }
  return src;
}

// A planar, convex polygon with its vertices in order (either winding).
spec::PolygonGeometry read_polygon(const MapReader& m) {
  spec::PolygonGeometry g;
  const std::string path = m.path("vertices");
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at("vertices"), path, 3);
  for (std::size_t i = 0; i < list.size(); ++i)
    g.vertices.push_back(yaml::read_vec3(m.ctx(), list[i], element_path(path, i), "m"));
  const std::size_t n = g.vertices.size();
  Vec3 area = Vec3::Zero();  // Newell's method: twice the vector area
  double extent = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    area += g.vertices[i].cross(g.vertices[(i + 1) % n]);
    extent = std::max(extent, (g.vertices[i] - g.vertices[0]).norm());
  }
  if (!(area.norm() > 1e-12 * extent * extent))
    m.fail("vertices", "the polygon has no area (vertices coincide or are collinear)");
  const Vec3 normal = area.normalized();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = g.vertices[i];
    const Vec3& b = g.vertices[(i + 1) % n];
    const Vec3& c = g.vertices[(i + 2) % n];
    if (std::abs((a - g.vertices[0]).dot(normal)) > 1e-9 * extent)
      m.fail("vertices", "the polygon is not planar (vertex " + std::to_string(i) + ")");
    if ((b - a).cross(c - b).dot(normal) < -1e-12 * extent * extent)
      m.fail("vertices", "the polygon is not convex, or its vertices are not in order");
  }
  return g;
}

spec::WallGeometry read_geometry(const MapReader& m, std::size_t kind) {
  switch (kind) {
    case 0: return spec::PlaneGeometry{m.vec3("point", "m"), m.direction("normal")};
    case 1: return read_polygon(m);
    case 2:
      return spec::MeshGeometry{m.ctx().resolve_path(m.string("file")),
                                m.number_or("scale", Range::positive, "", 1.0),
                                m.vec3_or("offset", "m", Vec3::Zero())};
    case 3: {
      spec::BoxGeometry g{m.vec3("lo", "m"), m.vec3("hi", "m")};
      check_box(m, g.lo, g.hi);
      return g;
    }
    case 4:
      return spec::DiscGeometry{m.vec3("center", "m"), m.direction("axis"),
                                m.number("radius", Range::positive, "m")};
    case 5:
      return spec::ConeGeometry{m.vec3("apex", "m"), m.direction("axis"),
                                m.number("radius", Range::positive, "m"),
                                m.number("height", Range::positive, "m"),
                                m.boolean_or("capped", true),
                                m.number_or("tip_radius", Range::non_negative, "m", 0.0)};
    default:
      return spec::CylinderGeometry{m.vec3("base", "m"), m.direction("axis"),
                                    m.number("radius", Range::positive, "m"),
                                    m.number("height", Range::positive, "m")};
  }
}

// The axis and the force or stress target of a servo (for a cycle servo, the cycle's mean).
void read_servo_target(const MapReader& m, double wall_area, spec::WallMotion& w) {
  w.direction = m.direction("direction");
  if (m.has("target_force") == m.has("target_stress"))
    m.fail(m.has("target_stress") ? "target_stress" : "", "give exactly one of target_force or target_stress");
  w.target_force = m.opt_number("target_force", Range::non_negative, "N");
  w.target_stress = m.opt_number("target_stress", Range::non_negative, "Pa");
  w.area = m.number_or("area", Range::non_negative, "m^2", wall_area);
  if (w.target_stress && !(w.area > 0.0)) m.fail("area", "a stress target needs a positive area (here or on the wall)");
}

// `wall_area` is the default servo area (the wall's own area, 0 if it has none).
spec::WallMotion read_motion(const MapReader& m, double wall_area) {
  using Kind = spec::WallMotion::Kind;
  static const std::vector<std::string> kinds{"fixed", "velocity", "sinusoid", "servo", "cycle_servo"};
  spec::WallMotion w;
  w.kind = static_cast<Kind>(m.choice("type", kinds));
  const std::string what = "motion type '" + kinds[static_cast<std::size_t>(w.kind)] + "'";
  switch (w.kind) {
    case Kind::fixed: m.allow({"type"}, what); break;
    case Kind::velocity:
      m.allow({"type", "velocity"}, what);
      w.velocity = m.vec3("velocity", "m/s");
      break;
    case Kind::sinusoid:
      m.allow({"type", "velocity", "direction", "amplitude", "frequency", "phase_deg"}, what);
      w.velocity = m.vec3_or("velocity", "m/s", Vec3::Zero());
      w.direction = m.direction("direction");
      w.amplitude = m.number("amplitude", Range::non_negative, "m/s");
      w.frequency = m.number("frequency", Range::positive, "Hz");
      w.phase = m.number_or("phase_deg", Range::any, "degrees", 0.0) * degree;
      break;
    case Kind::servo:
      m.allow({"type", "direction", "target_force", "target_stress", "area", "gain", "max_speed",
               "cyclic_amplitude", "cyclic_frequency"},
              what);
      read_servo_target(m, wall_area, w);
      w.gain = m.number_or("gain", Range::non_negative, "m/(N s)", 0.0);
      w.max_speed = m.number_or("max_speed", Range::non_negative, "m/s", 0.0);
      w.cyclic_amplitude = m.number_or("cyclic_amplitude", Range::non_negative,
                                       w.target_force ? "N" : "Pa", 0.0);
      w.cyclic_frequency = m.number_or("cyclic_frequency", Range::non_negative, "Hz", 0.0);
      if (w.cyclic_amplitude > 0.0 && !(w.cyclic_frequency > 0.0))
        m.fail("cyclic_frequency", "a cyclic_amplitude needs a positive cyclic_frequency");
      break;
    case Kind::cycle_servo:
      m.allow({"type", "direction", "target_force", "target_stress", "area", "max_speed", "cyclic_amplitude",
               "cyclic_frequency", "travel_amplitude"},
              what);
      read_servo_target(m, wall_area, w);
      w.max_speed = m.number_or("max_speed", Range::non_negative, "m/s", 0.0);
      w.cyclic_amplitude = m.number("cyclic_amplitude", Range::positive, w.target_force ? "N" : "Pa");
      w.cyclic_frequency = m.number("cyclic_frequency", Range::positive, "Hz");
      w.travel_amplitude = m.number("travel_amplitude", Range::positive, "m");
      break;
  }
  return w;
}

spec::Wall read_wall(const MapReader& m, Names& names) {
  static const std::vector<std::string> kinds{"plane", "polygon", "mesh", "box",
                                              "disc", "cone", "cylinder"};
  const std::size_t kind = m.choice("type", kinds);
  const std::string what = "wall type '" + kinds[kind] + "'";
  switch (kind) {
    case 0: m.allow({"name", "material", "type", "area", "motion", "enabled", "point", "normal"}, what); break;
    case 1: m.allow({"name", "material", "type", "area", "motion", "enabled", "vertices"}, what); break;
    case 2:
      m.allow({"name", "material", "type", "area", "motion", "enabled", "file", "scale", "offset"}, what);
      break;
    case 3: m.allow({"name", "material", "type", "area", "motion", "enabled", "lo", "hi"}, what); break;
    case 4:
      m.allow({"name", "material", "type", "area", "motion", "enabled", "center", "axis", "radius"}, what);
      break;
    case 5:
      m.allow({"name", "material", "type", "area", "motion", "enabled", "apex", "axis", "radius", "height",
               "capped", "tip_radius"},
              what);
      break;
    default:
      m.allow({"name", "material", "type", "area", "motion", "enabled", "base", "axis", "radius", "height"},
              what);
  }
  spec::Wall w;
  w.name = m.string("name");
  if (index_of(names.walls, w.name) != names.walls.size())
    m.fail("name", "duplicate wall name '" + w.name + "'");
  w.material = read_reference(m.ctx(), m.at("material"), m.path("material"), names.materials,
                              "material");
  w.geometry = read_geometry(m, kind);
  w.area = m.number_or("area", Range::non_negative, "m^2", 0.0);
  w.enabled = m.boolean_or("enabled", true);
  if (m.has("motion")) w.motion = read_motion(MapReader(m.ctx(), m.at("motion"), m.path("motion")), w.area);
  names.walls.push_back(w.name);
  names.wall_areas.push_back(w.area);
  return w;
}

// A list of defined wall names, each at most once (empty if the key is absent).
std::vector<std::string> read_wall_list(const MapReader& m, std::string_view key, const Names& names) {
  std::vector<std::string> out;
  if (!m.has(key)) return out;
  const std::string path = m.path(key);
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at(key), path, 1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = read_reference(m.ctx(), list[i], element_path(path, i), names.walls, "wall");
    if (index_of(out, name) != out.size())
      m.ctx().fail(list[i], element_path(path, i), "wall '" + name + "' is listed twice");
    out.push_back(name);
  }
  return out;
}

spec::TrimRegion read_trim(const MapReader& m) {
  static const std::vector<std::string> kinds{"box", "cylinder", "mesh"};
  const std::size_t kind = m.choice("type", kinds);
  spec::TrimRegion r;
  switch (kind) {
    case 0:
      m.allow({"type", "lo", "hi"}, "a box trim region");
      r.kind = spec::TrimRegion::Kind::box;
      r.lo = m.vec3("lo", "m");
      r.hi = m.vec3("hi", "m");
      check_box(m, r.lo, r.hi);
      break;
    case 1:
      m.allow({"type", "base", "axis", "radius", "height"}, "a cylinder trim region");
      r.kind = spec::TrimRegion::Kind::cylinder;
      r.base = m.vec3("base", "m");
      r.axis = m.direction("axis");
      r.radius = m.number("radius", Range::positive, "m");
      r.height = m.number("height", Range::positive, "m");
      break;
    default:
      m.allow({"type", "file", "scale", "offset"}, "a mesh trim region");
      r.kind = spec::TrimRegion::Kind::mesh;
      r.file = m.ctx().resolve_path(m.string("file"));
      r.scale = m.number_or("scale", Range::positive, "", 1.0);
      r.offset = m.vec3_or("offset", "m", Vec3::Zero());
  }
  return r;
}

spec::GroupMotion read_group_motion(const MapReader& m) {
  static const std::vector<std::string> kinds{"fixed", "velocity", "free"};
  const std::size_t kind = m.choice("type", kinds);
  spec::GroupMotion g;
  if (kind == 2) {
    m.allow({"type"}, "a free group motion");
    g.kind = spec::GroupMotion::Kind::free;
    return g;
  }
  m.allow(kind == 0 ? std::vector<std::string_view>{"type", "fixity"}
                    : std::vector<std::string_view>{"type", "velocity", "fixity"},
          kind == 0 ? "a fixed group motion" : "a velocity group motion");
  g.kind = kind == 0 ? spec::GroupMotion::Kind::fixed : spec::GroupMotion::Kind::velocity;
  if (kind == 1) g.velocity = m.vec3("velocity", "m/s");
  g.fixity = m.fixity_or("fixity", ballast::fix_all);
  if (g.fixity == 0) m.fail("fixity", "a fixed or velocity group motion must hold some component; use type: free");
  return g;
}

void read_stage_groups(const MapReader& m, Names& names, spec::Stage& st) {
  if (m.has("groups")) {
    const std::string path = m.path("groups");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("groups"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader g(m.ctx(), list[i], element_path(path, i));
      g.allow({"name", "lo", "hi"}, "a sphere group");
      spec::GroupDefinition def;
      def.name = g.string("name");
      for (const auto& other : st.groups)
        if (other.name == def.name) g.fail("name", "group '" + def.name + "' is defined twice in this stage");
      def.lo = g.vec3("lo", "m");
      def.hi = g.vec3("hi", "m");
      check_box(g, def.lo, def.hi);
      if (index_of(names.groups, def.name) == names.groups.size()) {
        if (names.groups.size() >= SphereGroup::max_groups)
          g.fail("name", "at most " + std::to_string(SphereGroup::max_groups) + " sphere groups");
        names.groups.push_back(def.name);
      }
      st.groups.push_back(def);
    }
  }
  st.rotation_fixed = m.boolean_or("rotation_fixed", false);
  if (m.has("group_motion")) {
    const MapReader motions(m.ctx(), m.at("group_motion"), m.path("group_motion"));
    for (const auto& entry : motions.entries()) {
      const std::string path = motions.path(entry.key);
      read_reference(m.ctx(), entry.key_node, path, names.groups, "sphere group");
      st.group_motion.emplace_back(entry.key, read_group_motion(MapReader(m.ctx(), entry.value, path)));
    }
  }
}

// A stage's change of a top-level contact law: what a law can take while the run goes on.
spec::ContactChange read_contact_change(const MapReader& m, const Names& names, const spec::Scenario& s,
                                        std::vector<std::pair<std::string, std::string>>& seen) {
  m.allow({"materials", "friction", "emod"}, "a stage's contact change");
  spec::ContactChange c;
  std::tie(c.material_a, c.material_b) = read_material_pair(m, names);
  check_unique_pair(m, seen, {c.material_a, c.material_b});
  const auto same_pair = [&](const auto& k) {
    return (k.material_a == c.material_a && k.material_b == c.material_b) ||
           (k.material_a == c.material_b && k.material_b == c.material_a);
  };
  const auto law = std::find_if(s.contacts.begin(), s.contacts.end(), same_pair);
  if (law == s.contacts.end())
    m.fail("materials", "the top-level contacts have no law for [" + c.material_a + ", " + c.material_b +
                            "] to change");
  if (!m.has("friction") && !m.has("emod")) m.fail("", "a contact change needs friction, emod or both");
  c.friction = m.opt_number("friction", Range::non_negative, "");
  c.emod = m.opt_number("emod", Range::positive, "Pa");
  if (c.emod && (!law->emod || law->model != spec::Contact::Model::linear))
    m.fail("emod", "the top-level law for this pair is not a linear law given by emod");
  // An incremental contact cancels the bonded overlap at the stiffness it was installed with.
  if (c.emod && std::any_of(s.bonds.begin(), s.bonds.end(), [&](const spec::Bond& b) { return same_pair(b) && b.incremental_contact; }))
    m.fail("emod", "this pair's bonds use incremental_contact, which keeps the contact stiffness of their installation");
  return c;
}

spec::Stage read_stage(const MapReader& m, Names& names, const spec::Scenario& s,
                       std::vector<std::string>& stage_names) {
  const bool have_bonds = !s.bonds.empty();
  m.allow({"name", "steps", "duration", "solve_ratio", "travel", "max_steps", "wall_motion",
           "enable_walls", "disable_walls", "install_bonds", "zero_velocities", "local_damping", "viscous_damping", "gravity",
           "contacts",
           "trim", "add_particles", "add_lift", "groups", "rotation_fixed", "group_motion"},
          "a stage");
  spec::Stage st;
  st.name = m.string("name");
  if (index_of(stage_names, st.name) != stage_names.size())
    m.fail("name", "duplicate stage name '" + st.name + "'");
  stage_names.push_back(st.name);
  st.steps = m.opt_integer("steps", 1);
  st.duration = m.opt_number("duration", Range::positive, "s");
  st.solve_ratio = m.opt_number("solve_ratio", Range::positive, "");
  if (m.has("travel")) {
    const MapReader t(m.ctx(), m.at("travel"), m.path("travel"));
    t.allow({"wall", "distance"}, "a wall travel");
    spec::WallTravel travel;
    travel.wall = read_reference(m.ctx(), t.at("wall"), t.path("wall"), names.walls, "wall");
    travel.distance = t.number("distance", Range::positive, "m");
    st.travel = travel;
  }
  if (!st.steps && !st.duration && !st.solve_ratio && !st.travel)
    m.fail("", "stage '" + st.name +
                   "' has no end criterion; give steps, duration, solve_ratio or travel");
  st.max_steps = m.integer_or("max_steps", 0, 0);
  if (m.has("wall_motion")) {
    const MapReader motions(m.ctx(), m.at("wall_motion"), m.path("wall_motion"));
    for (const auto& entry : motions.entries()) {
      const std::string path = motions.path(entry.key);
      read_reference(m.ctx(), entry.key_node, path, names.walls, "wall");
      const double area = names.wall_areas[index_of(names.walls, entry.key)];
      st.wall_motion.emplace_back(entry.key, read_motion(MapReader(m.ctx(), entry.value, path), area));
    }
  }
  st.enable_walls = read_wall_list(m, "enable_walls", names);
  st.disable_walls = read_wall_list(m, "disable_walls", names);
  for (const auto& name : st.enable_walls)
    if (index_of(st.disable_walls, name) != st.disable_walls.size())
      m.fail("disable_walls", "wall '" + name + "' is both enabled and disabled by stage '" + st.name + "'");
  st.install_bonds = m.boolean_or("install_bonds", false);
  if (st.install_bonds && !have_bonds)
    m.fail("install_bonds", "install_bonds is true but the scenario defines no bonds");
  st.zero_velocities = m.boolean_or("zero_velocities", false);
  st.local_damping = m.opt_number("local_damping", Range::fraction_open, "");
  st.viscous_damping = m.number_or("viscous_damping", Range::non_negative, "1/s", 0.0);
  if (m.has("gravity")) st.gravity = m.vec3("gravity", "m/s^2");
  if (m.has("contacts")) {
    const std::string path = m.path("contacts");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("contacts"), path, 1);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (std::size_t i = 0; i < list.size(); ++i)
      st.contacts.push_back(read_contact_change(MapReader(m.ctx(), list[i], element_path(path, i)), names, s, pairs));
  }
  if (m.has("trim")) st.trim = read_trim(MapReader(m.ctx(), m.at("trim"), m.path("trim")));
  if (m.has("add_particles")) {
    // The schema of the top-level `particles` list, generated when the stage starts.
    const std::string path = m.path("add_particles");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("add_particles"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i)
      st.add_particles.push_back(read_source(MapReader(m.ctx(), list[i], element_path(path, i)), names));
  }
  st.add_lift = m.boolean_or("add_lift", false);
  if (st.add_lift && st.add_particles.empty())
    m.fail("add_lift", "add_lift raises the stage's add_particles, and the stage has none");
  read_stage_groups(m, names, st);
  return st;
}

void read_domain(const MapReader& top, spec::Scenario& s) {
  const MapReader m(top.ctx(), top.at("domain"), top.path("domain"));
  m.allow({"lo", "hi", "periodic", "delete_outside"}, "the domain");
  s.domain_lo = m.vec3("lo", "m");
  s.domain_hi = m.vec3("hi", "m");
  check_box(m, s.domain_lo, s.domain_hi);
  if (m.has("periodic")) {
    const std::string path = m.path("periodic");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("periodic"), path, 3);
    if (list.size() != 3) m.fail("periodic", "expected a list of 3 booleans (x, y, z)");
    for (std::size_t i = 0; i < 3; ++i)
      s.periodic[i] = yaml::read_bool(m.ctx(), list[i], element_path(path, i));
  }
  if (m.has("delete_outside")) s.delete_outside = yaml::read_bool(m.ctx(), m.at("delete_outside"), m.path("delete_outside"));
}

void read_timestep(const MapReader& top, spec::Scenario& s) {
  if (!top.has("timestep")) return;
  const MapReader m(top.ctx(), top.at("timestep"), top.path("timestep"));
  m.allow({"fixed", "safety", "allow_above_critical"}, "the timestep");
  if (m.has("fixed") && m.has("safety"))
    m.fail("safety", "give either a fixed step or a safety factor, not both");
  s.timestep.fixed = m.opt_number("fixed", Range::positive, "s");
  s.timestep.safety = m.number_or("safety", Range::positive, "", s.timestep.safety);
  s.timestep.allow_above_critical = m.boolean_or("allow_above_critical", false);
  if (s.timestep.safety > 1.0 && !s.timestep.allow_above_critical)
    m.fail("safety", "a safety factor above 1 exceeds the critical step; set "
                     "allow_above_critical: true if that is intended");
}

void read_mass_scaling(const MapReader& top, spec::Scenario& s) {
  if (!top.has("mass_scaling")) return;
  const MapReader m(top.ctx(), top.at("mass_scaling"), top.path("mass_scaling"));
  m.allow({"factor", "target_step", "rescale_every"}, "mass scaling");
  if (m.has("factor") && m.has("target_step"))
    m.fail("target_step", "give either a factor or a target_step, not both");
  s.mass_scaling.factor = m.number_or("factor", Range::positive, "", 1.0);
  s.mass_scaling.target_step = m.opt_number("target_step", Range::positive, "s");
  s.mass_scaling.rescale_every = m.integer_or("rescale_every", 1, s.mass_scaling.rescale_every);
  if (m.has("rescale_every") && !s.mass_scaling.target_step)
    m.fail("rescale_every", "rescale_every needs a target_step (a uniform factor is applied once)");
}

void read_decomposition(const MapReader& top, spec::Scenario& s) {
  if (!top.has("decomposition")) return;
  const MapReader m(top.ctx(), top.at("decomposition"), top.path("decomposition"));
  m.allow({"method", "rebalance_threshold", "rebalance_every", "cut_axes", "cells_per_cutoff"}, "the decomposition");
  if (m.has("method")) {
    s.decomposition.method = m.choice("method", {"bisection", "metis"}) == 0
                                 ? spec::Decomposition::Method::bisection
                                 : spec::Decomposition::Method::metis;
  }
  s.decomposition.rebalance_threshold =
      m.number_or("rebalance_threshold", Range::positive, "", s.decomposition.rebalance_threshold);
  if (s.decomposition.rebalance_threshold < 1.0)
    m.fail("rebalance_threshold", "expected a ratio of max to mean work of at least 1");
  s.decomposition.rebalance_every = m.integer_or("rebalance_every", 0, s.decomposition.rebalance_every);
  if (m.has("cut_axes")) {
    const std::string path = m.path("cut_axes");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("cut_axes"), path, 3);
    if (list.size() != 3) m.fail("cut_axes", "expected a list of 3 booleans (x, y, z)");
    for (std::size_t i = 0; i < 3; ++i)
      s.decomposition.cut_axes[i] = yaml::read_bool(m.ctx(), list[i], element_path(path, i));
    if (!s.decomposition.cut_axes[0] && !s.decomposition.cut_axes[1] && !s.decomposition.cut_axes[2])
      m.fail("cut_axes", "expected at least one axis that may be cut");
  }
  s.decomposition.cells_per_cutoff = m.integer_or("cells_per_cutoff", 1, s.decomposition.cells_per_cutoff);
  if (s.decomposition.cells_per_cutoff > 4)
    m.fail("cells_per_cutoff", "expected 1 to 4 cells per ghost cutoff (the stencil grows as its cube)");
}

void read_output(const MapReader& top, spec::Scenario& s) {
  if (!top.has("output")) return;
  const MapReader m(top.ctx(), top.at("output"), top.path("output"));
  m.allow({"directory", "timeseries_every", "breaks", "progress_seconds", "snapshot_every", "porosity_spheres"},
          "the output");
  s.output.directory = m.string_or("directory", s.output.directory);
  s.output.timeseries_every = m.integer_or("timeseries_every", 1, s.output.timeseries_every);
  s.output.breaks = m.boolean_or("breaks", s.output.breaks);
  s.output.progress_seconds =
      m.number_or("progress_seconds", Range::non_negative, "s", s.output.progress_seconds);
  s.output.snapshot_every = m.integer_or("snapshot_every", 0, s.output.snapshot_every);
  if (m.has("porosity_spheres")) {
    const std::string path = m.path("porosity_spheres");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("porosity_spheres"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader e(m.ctx(), list[i], element_path(path, i));
      e.allow({"center", "radius"}, "a porosity sphere");
      s.output.porosity_spheres.push_back({e.vec3("center", "m"), e.number("radius", Range::positive, "m")});
    }
  }
}

void read_measure(const MapReader& top, const Names& names, const std::vector<std::string>& stage_names,
                  spec::Scenario& s) {
  if (!top.has("measure")) return;
  const MapReader m(top.ctx(), top.at("measure"), top.path("measure"));
  m.allow({"test", "stage", "axis", "force", "gauge", "length", "area", "diameter", "modulus_range", "frequency"},
          "the measure block");
  spec::Measure out;
  const std::vector<std::string> tests{"compression", "tension", "point_load", "cyclic"};
  out.test = static_cast<spec::Measure::Test>(m.choice("test", tests));
  out.stage = read_reference(m.ctx(), m.at("stage"), m.path("stage"), stage_names, "stage");
  out.axis = m.direction_or("axis", Vec3::UnitZ());
  auto read_members = [&](std::string_view key, std::size_t min_size) {
    const std::string path = m.path(key);
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at(key), path, min_size);
    // Members are walls or sphere groups (defined by a stage's `groups`).
    std::vector<std::string> known = names.walls;
    known.insert(known.end(), names.groups.begin(), names.groups.end());
    std::vector<std::string> members;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string name = read_reference(m.ctx(), list[i], element_path(path, i), known, "wall or sphere group");
      if (index_of(names.walls, name) != names.walls.size() && index_of(names.groups, name) != names.groups.size())
        m.ctx().fail(list[i], element_path(path, i),
                     "'" + name + "' names both a wall and a sphere group; rename one of them");
      members.push_back(name);
    }
    return members;
  };
  out.force = read_members("force", 1);
  const std::vector<std::string> gauge = read_members("gauge", 2);
  if (gauge.size() != 2) m.fail("gauge", "expected exactly two walls or sphere groups whose separation is the gauge");
  if (gauge[0] == gauge[1]) m.fail("gauge", "expected two different walls or sphere groups");
  out.gauge = {gauge[0], gauge[1]};
  if (m.has("length")) {
    const YAML::Node& node = m.at("length");
    if (!(node.IsScalar() && node.Scalar() == "auto")) out.length = m.number("length", Range::positive, "m");
  }
  out.area = m.number_or("area", Range::positive, "m^2", 0.0);
  out.diameter = m.number_or("diameter", Range::positive, "m", 0.0);
  if (out.test == spec::Measure::Test::point_load && out.diameter <= 0.0)
    m.fail("diameter", "a point-load test needs the equivalent diameter De (Is = P / De^2), in m");
  out.frequency = m.number_or("frequency", Range::positive, "Hz", 0.0);
  if (out.test == spec::Measure::Test::cyclic && out.frequency <= 0.0)
    m.fail("frequency", "a cyclic test needs the load frequency in Hz (one point is kept per cycle)");
  if (out.test != spec::Measure::Test::point_load && out.area <= 0.0)
    m.fail("area", "a compression or tension test needs the cross-section area for the stress, in m^2");
  if (m.has("modulus_range")) {
    const std::string path = m.path("modulus_range");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("modulus_range"), path, 2);
    if (list.size() != 2) m.fail("modulus_range", "expected [lo, hi], fractions of the peak stress");
    out.modulus_lo = yaml::read_number(m.ctx(), list[0], element_path(path, 0), Range::fraction_open, "");
    out.modulus_hi = yaml::read_number(m.ctx(), list[1], element_path(path, 1), Range::fraction_open, "");
    if (!(out.modulus_lo < out.modulus_hi))
      m.fail("modulus_range", "expected lo < hi, fractions of the peak stress");
  }
  s.measure = out;
}

// Calls `read(element_reader)` for each mapping in the optional list at `key`.
template <class Read>
void for_each_mapping(const MapReader& top, std::string_view key, std::size_t min_size, Read read) {
  if (!top.has(key)) {
    if (min_size > 0) (void)top.at(key);  // reports the missing key
    return;
  }
  const std::string path = top.path(key);
  const YAML::Node& list = yaml::require_list(top.ctx(), top.at(key), path, min_size);
  for (std::size_t i = 0; i < list.size(); ++i) read(MapReader(top.ctx(), list[i], element_path(path, i)));
}

spec::Scenario read_scenario(const Context& ctx, const YAML::Node& root) {
  const MapReader top(ctx, root, "");
  top.allow({"name", "seed", "domain", "gravity", "timestep", "mass_scaling", "local_damping",
             "skin", "materials", "contacts", "bonds", "particles", "walls", "stages", "output",
             "decomposition", "measure"},
            "a scenario");
  spec::Scenario s;
  s.name = top.string("name");
  s.seed = static_cast<std::uint64_t>(top.integer_or("seed", 0, 1));
  read_domain(top, s);
  s.gravity = top.vec3_or("gravity", "m/s^2", Vec3::Zero());
  read_timestep(top, s);
  read_mass_scaling(top, s);
  s.local_damping = top.number_or("local_damping", Range::fraction_open, "", 0.0);
  s.skin = top.number_or("skin", Range::non_negative, "m", 0.0);

  Names names;
  s.materials = read_materials(ctx, top.at("materials"), top.path("materials"), names);
  std::vector<std::pair<std::string, std::string>> pairs;
  PresetDamping preset_damping;
  preset_damping.explicit_global = top.has("local_damping");
  for_each_mapping(top, "contacts", 0, [&](const MapReader& m) {
    s.contacts.push_back(read_contact(m, names, preset_damping));
    check_unique_pair(m, pairs, {s.contacts.back().material_a, s.contacts.back().material_b});
  });
  // Presets read as local damping set it unless the scenario gives its own value.
  if (preset_damping.value && !preset_damping.explicit_global) s.local_damping = *preset_damping.value;
  pairs.clear();
  for_each_mapping(top, "bonds", 0, [&](const MapReader& m) {
    s.bonds.push_back(read_bond(m, names));
    check_unique_pair(m, pairs, {s.bonds.back().material_a, s.bonds.back().material_b});
  });
  for_each_mapping(top, "particles", 0,
                   [&](const MapReader& m) { s.particles.push_back(read_source(m, names)); });
  for_each_mapping(top, "walls", 0,
                   [&](const MapReader& m) { s.walls.push_back(read_wall(m, names)); });
  std::vector<std::string> stage_names;
  for_each_mapping(top, "stages", 1, [&](const MapReader& m) {
    s.stages.push_back(read_stage(m, names, s, stage_names));
  });
  read_output(top, s);
  read_decomposition(top, s);
  read_measure(top, names, stage_names, s);
  return s;
}

[[noreturn]] void throw_yaml_error(const std::string& file, const YAML::Exception& e) {
  const int line = e.mark.is_null() ? 0 : e.mark.line + 1;
  const int column = e.mark.is_null() ? 0 : e.mark.column + 1;
  throw InputError(file, "", line, column, "invalid YAML: " + e.msg);
}

}  // namespace

spec::Scenario parse_scenario(const std::string& yaml_text, const std::string& file_name,
                              const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(yaml_text);
    if (docs.size() > 1) {
      const YAML::Mark mark = docs[1].Mark();
      throw InputError(file_name, "", mark.is_null() ? 0 : mark.line + 1,
                       mark.is_null() ? 0 : mark.column + 1,
                       "expected one YAML document, found " + std::to_string(docs.size()));
    }
    if (!docs.empty()) root.reset(docs.front());
  } catch (const YAML::Exception& e) {
    throw_yaml_error(file_name, e);
  }
  try {
    const Context ctx(file_name, apply_overrides(root, overrides, file_name));
    spec::Scenario s = read_scenario(ctx, root);
    s.source_file = file_name;
    s.source_text = yaml_text;
    s.overrides = overrides;
    return s;
  } catch (const YAML::Exception& e) {
    // The readers check node kinds first; this only guards against a yaml-cpp surprise.
    throw_yaml_error(file_name, e);
  }
}

spec::Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(path, "", 0, 0, "cannot read the scenario file: no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", 0, 0, "cannot read the scenario file: not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path, "", 0, 0, std::string("cannot open the scenario file: ") +
                                         std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", 0, 0, "error while reading the scenario file");
  return parse_scenario(text.str(), path, overrides);
}

}  // namespace ballast::io
