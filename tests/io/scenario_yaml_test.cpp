// The scenario reader: a full scenario parses into the expected values; each class of error names
// the file, the key path and the line; overrides by index and by name.

#include "io/scenario_yaml.hpp"

#include "engine/core/particles.hpp"
#include "io/input_error.hpp"
#include "tests/io/scenario_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace ballast::io {
namespace {

using test::full_scenario;

const std::string file_name = "/cases/scen/chute.yaml";

// 1-based line of the unique occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  EXPECT_EQ(text.find(needle, pos + 1), std::string::npos) << "not unique: " << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = full_scenario;
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// Parses `text` expecting an InputError at `key` on `line`; returns the message.
std::string expect_error(const std::string& text, const std::string& key, int line,
                         const std::vector<std::string>& overrides = {}) {
  try {
    parse_scenario(text, file_name, overrides);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file_name), std::string::npos) << msg;
    EXPECT_EQ(e.key(), key) << msg;
    EXPECT_NE(msg.find("'" + key + "'"), std::string::npos) << msg;
    EXPECT_EQ(e.line(), line) << msg;
    if (line > 0) {
      EXPECT_NE(msg.find(":" + std::to_string(line) + ":"), std::string::npos) << msg;
      EXPECT_GT(e.column(), 0) << msg;
    }
    return msg;
  }
  ADD_FAILURE() << "no InputError for key " << key;
  return {};
}

// Error at the line of `from` after replacing it with `to`.
std::string expect_replaced_error(const std::string& from, const std::string& to,
                                  const std::string& key) {
  return expect_error(replaced(from, to), key, line_of(full_scenario, from));
}

void expect_vec(const Vec3& v, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(v.x(), x);
  EXPECT_DOUBLE_EQ(v.y(), y);
  EXPECT_DOUBLE_EQ(v.z(), z);
}

TEST(ScenarioYaml, FullScenarioParsesIntoExpectedValues) {
  const spec::Scenario s = parse_scenario(full_scenario, file_name);
  EXPECT_EQ(s.name, "chute");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.source_file, file_name);
  EXPECT_EQ(s.source_text, full_scenario);
  expect_vec(s.domain_hi, 1, 0.5, 2);
  EXPECT_TRUE(s.periodic[0]);
  EXPECT_FALSE(s.periodic[2]);
  expect_vec(s.gravity, 0, 0, -9.81);
  ASSERT_TRUE(s.timestep.fixed);
  EXPECT_DOUBLE_EQ(*s.timestep.fixed, 1e-6);
  EXPECT_DOUBLE_EQ(s.mass_scaling.factor, 10);
  EXPECT_DOUBLE_EQ(s.local_damping, 0.7);
  EXPECT_DOUBLE_EQ(s.skin, 0.001);

  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].name, "steel");
  EXPECT_DOUBLE_EQ(s.materials[0].density, 2500);

  ASSERT_EQ(s.contacts.size(), 2u);
  EXPECT_FALSE(s.contacts[0].kn);
  EXPECT_DOUBLE_EQ(*s.contacts[0].emod, 1.2e9);
  EXPECT_DOUBLE_EQ(s.contacts[0].kratio, 1.5);
  EXPECT_DOUBLE_EQ(s.contacts[0].damping_shear, 0.25);
  EXPECT_EQ(s.contacts[1].material_b, "steel");
  EXPECT_DOUBLE_EQ(*s.contacts[1].ks, 5e5);
  EXPECT_DOUBLE_EQ(s.contacts[1].gamma_normal, 50);
  EXPECT_TRUE(s.contacts[1].no_tension);

  ASSERT_EQ(s.bonds.size(), 1u);
  const spec::Bond& b = s.bonds[0];
  EXPECT_DOUBLE_EQ(b.gap, 2e-8);
  EXPECT_DOUBLE_EQ(b.radius_multiplier, 0.9);
  EXPECT_DOUBLE_EQ(*b.emod, 1.2e8);
  EXPECT_DOUBLE_EQ(b.cohesion, 1.65e7);
  EXPECT_NEAR(b.friction_angle, pi / 4, 1e-15);  // 45 degrees
  EXPECT_DOUBLE_EQ(b.moment_factor, 0.5);
  EXPECT_FALSE(b.same_body_only);

  ASSERT_EQ(s.particles.size(), 4u);
  const auto& ex = std::get<spec::ExplicitSource>(s.particles[0].kind);
  EXPECT_EQ(s.particles[0].state.fixity, fix_rotation);
  ASSERT_EQ(ex.spheres.size(), 2u);
  EXPECT_EQ(ex.spheres[0].fixity, fix_vx | fix_vz);
  EXPECT_EQ(ex.spheres[0].body, 3);
  expect_vec(ex.spheres[0].velocity, 1, 0, 0);
  EXPECT_EQ(ex.spheres[1].fixity, fix_rotation);  // the source's default
  EXPECT_EQ(ex.spheres[1].body, -1);
  const auto& lat = std::get<spec::LatticeSource>(s.particles[1].kind);
  EXPECT_EQ(lat.kind, spec::LatticeSource::Kind::hexagonal);
  EXPECT_DOUBLE_EQ(lat.spacing, 0.0101);
  const auto& rnd = std::get<spec::RandomSource>(s.particles[2].kind);
  ASSERT_EQ(rnd.psd.size(), 3u);
  EXPECT_DOUBLE_EQ(rnd.psd[1].percent_passing, 50);
  EXPECT_DOUBLE_EQ(rnd.radius_min, 0.0112);  // from the PSD
  EXPECT_DOUBLE_EQ(rnd.radius_max, 0.0315);
  EXPECT_DOUBLE_EQ(*rnd.porosity, 0.4);
  EXPECT_FALSE(rnd.count);
  EXPECT_EQ(rnd.max_attempts, 5000);
  const auto& lmp = std::get<spec::LammpsDataSource>(s.particles[3].kind);
  EXPECT_EQ(lmp.file, "/cases/scen/data/data.chute");
  ASSERT_EQ(lmp.type_material.size(), 2u);
  EXPECT_EQ(lmp.type_material[1], (std::pair<int, std::string>{2, "steel"}));
  EXPECT_EQ(lmp.frozen_types, std::vector<int>{2});
  EXPECT_FALSE(lmp.read_velocities);
  expect_vec(s.particles[3].state.velocity, 0, 0, -1);

  ASSERT_EQ(s.walls.size(), 7u);
  expect_vec(std::get<spec::PlaneGeometry>(s.walls[0].geometry).normal, 0, 0, 1);  // normalised
  EXPECT_DOUBLE_EQ(s.walls[0].area, 0.5);
  EXPECT_EQ(s.walls[0].motion.kind, spec::WallMotion::Kind::fixed);
  expect_vec(std::get<spec::BoxGeometry>(s.walls[1].geometry).lo, 0, 0, 1.9);
  expect_vec(s.walls[1].motion.velocity, 0, 0, -0.02);
  EXPECT_EQ(std::get<spec::PolygonGeometry>(s.walls[2].geometry).vertices.size(), 4u);
  EXPECT_EQ(s.walls[2].motion.kind, spec::WallMotion::Kind::sinusoid);
  EXPECT_NEAR(s.walls[2].motion.phase, pi / 2, 1e-15);
  const auto& mesh = std::get<spec::MeshGeometry>(s.walls[3].geometry);
  EXPECT_EQ(mesh.file, "/cases/meshes/sleeper.stl");
  EXPECT_DOUBLE_EQ(mesh.scale, 1e-3);
  EXPECT_DOUBLE_EQ(std::get<spec::DiscGeometry>(s.walls[4].geometry).radius, 0.15);
  EXPECT_FALSE(std::get<spec::ConeGeometry>(s.walls[5].geometry).capped);
  expect_vec(std::get<spec::CylinderGeometry>(s.walls[6].geometry).axis, 0, 0.6, 0.8);

  ASSERT_EQ(s.stages.size(), 3u);
  EXPECT_DOUBLE_EQ(*s.stages[0].solve_ratio, 1e-4);
  EXPECT_EQ(s.stages[0].max_steps, 200000);
  EXPECT_TRUE(s.stages[0].install_bonds);
  EXPECT_TRUE(s.stages[0].zero_velocities);
  EXPECT_DOUBLE_EQ(*s.stages[0].local_damping, 0.5);
  expect_vec(*s.stages[0].gravity, 0, 0, -19.62);
  ASSERT_TRUE(s.stages[1].travel);
  EXPECT_EQ(s.stages[1].travel->wall, "top");
  EXPECT_DOUBLE_EQ(s.stages[1].travel->distance, 0.045);
  ASSERT_EQ(s.stages[1].wall_motion.size(), 1u);
  const spec::WallMotion& servo = s.stages[1].wall_motion[0].second;
  EXPECT_EQ(s.stages[1].wall_motion[0].first, "top");
  EXPECT_EQ(servo.kind, spec::WallMotion::Kind::servo);
  EXPECT_DOUBLE_EQ(*servo.target_stress, 2e5);
  EXPECT_DOUBLE_EQ(servo.area, 0.5);  // the wall's area
  EXPECT_DOUBLE_EQ(servo.cyclic_frequency, 5);
  EXPECT_EQ(*s.stages[2].steps, 1000);
  EXPECT_DOUBLE_EQ(*s.stages[2].duration, 0.5);
  EXPECT_FALSE(s.stages[2].solve_ratio);

  EXPECT_EQ(s.output.directory, "results");
  EXPECT_EQ(s.output.timeseries_every, 500);
  EXPECT_FALSE(s.output.breaks);
  EXPECT_DOUBLE_EQ(s.output.progress_seconds, 2.5);
}

TEST(ScenarioYaml, CycleServoNeedsItsFirstTravelAmplitude) {
  const std::string servo = "top: {type: servo, direction: [0, 0, -1], target_stress: 2e5, max_speed: 0.1, cyclic_amplitude: 5e4, cyclic_frequency: 5}";
  const std::string cycle =
      "top: {type: cycle_servo, direction: [0, 0, -1], target_stress: 2e5, cyclic_amplitude: 5e4, cyclic_frequency: 5, "
      "travel_amplitude: 4e-4}";
  const spec::Scenario s = parse_scenario(replaced(servo, cycle), file_name);
  const spec::WallMotion& m = s.stages[1].wall_motion[0].second;
  EXPECT_EQ(m.kind, spec::WallMotion::Kind::cycle_servo);
  EXPECT_DOUBLE_EQ(m.travel_amplitude, 4e-4);
  EXPECT_DOUBLE_EQ(m.area, 0.5);
  const int line = line_of(full_scenario, servo);
  auto edited = [](std::string text, const std::string& from, const std::string& to) {
    return text.replace(text.find(from), from.size(), to);
  };
  std::string msg = expect_error(replaced(servo, edited(cycle, ", travel_amplitude: 4e-4", "")),
                                 "stages[1].wall_motion.top.travel_amplitude", line);
  msg = expect_error(replaced(servo, edited(cycle, "travel_amplitude: 4e-4", "travel_amplitude: 4e-4, gain: 1")),
                     "stages[1].wall_motion.top.gain", line);
  EXPECT_NE(msg.find("cycle_servo"), std::string::npos) << msg;
}

TEST(ScenarioYaml, DefaultsForOptionalSections) {
  const spec::Scenario s = parse_scenario(
      "name: tiny\ndomain: {lo: [0,0,0], hi: [1,1,1]}\nmaterials: [{name: m, density: 1000}]\n"
      "stages: [{name: run, steps: 2e3}]\n",
      "tiny.yaml");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_FALSE(s.periodic[0]);
  EXPECT_FALSE(s.timestep.fixed);
  EXPECT_DOUBLE_EQ(s.timestep.safety, 0.8);
  EXPECT_EQ(*s.stages[0].steps, 2000);
  EXPECT_EQ(s.output.directory, "out");
}

TEST(ScenarioYaml, DecompositionKeys) {
  const std::string head = "name: tiny\ndomain: {lo: [0,0,0], hi: [1,1,1]}\nmaterials: [{name: m, density: 1000}]\n"
                           "stages: [{name: run, steps: 10}]\n";
  const spec::Scenario defaults = parse_scenario(head, "tiny.yaml");
  EXPECT_EQ(defaults.decomposition.cut_axes, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(defaults.decomposition.cells_per_cutoff, 2);
  const spec::Scenario s =
      parse_scenario(head + "decomposition: {cut_axes: [true, false, false], cells_per_cutoff: 1}\n", "tiny.yaml");
  EXPECT_EQ(s.decomposition.cut_axes, (std::array<bool, 3>{true, false, false}));
  EXPECT_EQ(s.decomposition.cells_per_cutoff, 1);
  auto error_of = [&](const std::string& line) {
    try {
      parse_scenario(head + line, "tiny.yaml");
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 5) << e.what();
      return std::string(e.key()) + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("decomposition: {cut_axes: [false, false, false]}\n").find("at least one axis"), std::string::npos);
  const std::string short_list = error_of("decomposition: {cut_axes: [true, true]}\n");
  EXPECT_NE(short_list.find("decomposition.cut_axes"), std::string::npos) << short_list;
  EXPECT_NE(short_list.find("3"), std::string::npos) << short_list;
  EXPECT_NE(error_of("decomposition: {cells_per_cutoff: 8}\n").find("1 to 4"), std::string::npos);
  EXPECT_NE(error_of("decomposition: {cells_per_cutoff: 0}\n").find("decomposition.cells_per_cutoff"), std::string::npos);
}

TEST(ScenarioYaml, LoadScenarioReadsFileAndNamesMissingOnes) {
  const auto dir = std::filesystem::temp_directory_path() / "ballast_scenario_yaml_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "chute.yaml").string();
  std::ofstream(path) << full_scenario;
  const spec::Scenario s = load_scenario(path, {"seed=7"});
  EXPECT_EQ(s.source_file, path);
  EXPECT_EQ(s.source_text, full_scenario);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.overrides, std::vector<std::string>{"seed=7"});
  EXPECT_EQ(std::get<spec::LammpsDataSource>(s.particles[3].kind).file,
            (dir / "data/data.chute").string());
  const std::string missing = (dir / "nope.yaml").string();
  try {
    load_scenario(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos);
  }
  EXPECT_THROW(load_scenario(dir.string()), InputError);  // a directory
  std::filesystem::remove_all(dir);
}

TEST(ScenarioYaml, BadValuesNameKeyLineAndExpectation) {
  std::string msg = expect_replaced_error("density: 2500", "density: abc", "materials[0].density");
  EXPECT_NE(msg.find("expected a non-negative number in kg/m^3, got 'abc'"), std::string::npos)
      << msg;
  msg = expect_replaced_error("radius: 0.15", "radius: -1", "walls[4].radius");
  EXPECT_NE(msg.find("positive number in m"), std::string::npos) << msg;
  expect_replaced_error("damping_normal: 0.5", "damping_normal: 1.5", "contacts[0].damping_normal");
  expect_replaced_error("friction: 0.5", "friction: -0.1", "contacts[1].friction");
  expect_replaced_error("local_damping: 0.7", "local_damping: 1", "local_damping");
  expect_replaced_error("kratio: 2.0", "kratio: 0", "bonds[0].kratio");
  expect_replaced_error("friction_angle_deg: 45", "friction_angle_deg: 95",
                        "bonds[0].friction_angle_deg");
  expect_replaced_error("velocity: [0, 0, -0.02]", "velocity: [0, x, -0.02]",
                        "walls[1].motion.velocity[1]");
  msg = expect_replaced_error("gravity: [0, 0, -9.81]", "gravity: [0, -9.81]", "gravity");
  EXPECT_NE(msg.find("list of 3 numbers"), std::string::npos) << msg;
  expect_replaced_error("max_attempts: 5000", "max_attempts: 2.5", "particles[2].max_attempts");
  expect_replaced_error("breaks: false", "breaks: maybe", "output.breaks");
  expect_replaced_error("kind: hexagonal", "kind: hexagon", "particles[1].kind");
  expect_replaced_error("timestep: {fixed: 1.0e-6}", "timestep: {fixed: .nan}", "timestep.fixed");
}

TEST(ScenarioYaml, GeometryAndStructureChecks) {
  expect_replaced_error("hi: [1, 0.5, 2], periodic", "hi: [1, 0, 2], periodic", "domain.hi");
  expect_replaced_error("normal: [0, 0, 2]", "normal: [0, 0, 0]", "walls[0].normal");
  expect_replaced_error("axis: [0, 3, 4]", "axis: [0, 0, 0]", "walls[6].axis");
  expect_replaced_error("spacing: 0.0101", "spacing: 0.009", "particles[1].spacing");
  expect_replaced_error("[1, 1, 0], [0, 1, 0]]", "[0, 1, 0], [1, 1, 0]]", "walls[2].vertices");
  expect_replaced_error("{size: 0.063, passing: 100}", "{size: 0.063, passing: 101}",
                        "particles[2].psd[2].passing");
  expect_replaced_error("{size: 0.04, passing: 50}", "{size: 0.02, passing: 50}",
                        "particles[2].psd[1].size");
  expect_error(replaced("    porosity: 0.4", "    porosity: 0.4\n    count: 10"), "particles[2].count",
               line_of(full_scenario, "    porosity: 0.4") + 1);
  const std::string msg = expect_replaced_error("fixity: \"vx vz\"", "fixity: \"vx vq\"",
                                                "particles[0].spheres[0].fixity");
  EXPECT_NE(msg.find("did you mean 'vx'"), std::string::npos) << msg;
}

TEST(ScenarioYaml, ReferencesAndUniqueness) {
  std::string msg = expect_replaced_error("materials: [ballast, steel], kn", "materials: [ballast, stel], kn",
                                          "contacts[1].materials[1]");
  EXPECT_NE(msg.find("unknown material 'stel'; did you mean 'steel'?"), std::string::npos) << msg;
  expect_replaced_error("types: {1: ballast, 2: steel}", "types: {1: ballast, 2: iron}",
                        "particles[3].types.2");
  expect_replaced_error("frozen_types: [2]", "frozen_types: [3]", "particles[3].frozen_types[0]");
  expect_replaced_error("{wall: top, distance", "{wall: roof, distance", "stages[1].travel.wall");
  expect_replaced_error("      top: {type: servo", "      lid: {type: servo",
                        "stages[1].wall_motion.lid");
  expect_replaced_error("name: plate", "name: floor", "walls[4].name");
  expect_replaced_error("{name: steel, density: 0}", "{name: ballast, density: 0}",
                        "materials[1].name");
  expect_replaced_error("materials: [ballast, steel], kn", "materials: [ballast, ballast], kn",
                        "contacts[1].materials");
}

TEST(ScenarioYaml, RequiredKeysAndExclusiveChoices) {
  // A stage without an end criterion is reported at the stage.
  expect_error(replaced("{name: run, steps: 1000, duration: 0.5}", "{name: run, max_steps: 10}"),
               "stages[2]", line_of(full_scenario, "{name: run, steps"));
  // kn and emod: both, then neither.
  expect_replaced_error("emod: 1.2e9, kratio", "kn: 1, emod: 1.2e9, kratio", "contacts[0].emod");
  expect_error(replaced("emod: 1.2e9, kratio: 1.5, ", ""), "contacts[0]",
               line_of(full_scenario, "emod: 1.2e9"));
  expect_error(replaced("    porosity: 0.4\n", ""), "particles[2]",
               line_of(full_scenario, "  - type: random"));
  expect_error(replaced("  - {name: ballast, density: 2500}", "  - {name: ballast}"),
               "materials[0].density", line_of(full_scenario, "{name: ballast, density"));
  // A missing top-level key is reported at the document.
  const std::string text = full_scenario.substr(0, full_scenario.find("stages:"));
  expect_error(text, "stages", line_of(full_scenario, "name: chute"));
  expect_replaced_error("timestep: {fixed: 1.0e-6}", "timestep: {fixed: 1.0e-6, safety: 0.5}",
                        "timestep.safety");
}

// A stage's contact changes: parsed, and refused where the top-level law cannot take them.
TEST(ScenarioYaml, StageContactChanges) {
  const std::string stage = "{name: run, steps: 1000, duration: 0.5}";
  const auto with = [&](const std::string& changes) {
    return replaced(stage, "{name: run, steps: 1000, duration: 0.5, contacts: [" + changes + "]}");
  };
  const spec::Scenario s =
      parse_scenario(with("{materials: [steel, ballast], friction: 0.9}, {materials: [ballast, ballast], emod: 2e9}"), file_name);
  ASSERT_EQ(s.stages[2].contacts.size(), 2u);
  EXPECT_EQ(s.stages[2].contacts[0].material_a, "steel");
  EXPECT_EQ(*s.stages[2].contacts[0].friction, 0.9);
  EXPECT_FALSE(s.stages[2].contacts[0].emod.has_value());
  EXPECT_EQ(*s.stages[2].contacts[1].emod, 2e9);
  EXPECT_TRUE(s.stages[0].contacts.empty());
  const int line = line_of(full_scenario, stage);
  std::string msg = expect_error(with("{materials: [steel, steel], friction: 0.9}"), "stages[2].contacts[0].materials", line);
  EXPECT_NE(msg.find("no law for [steel, steel]"), std::string::npos) << msg;
  msg = expect_error(with("{materials: [ballast, steel], emod: 1e9}"), "stages[2].contacts[0].emod", line);
  EXPECT_NE(msg.find("given by emod"), std::string::npos) << msg;
  expect_error(with("{materials: [ballast, steel]}"), "stages[2].contacts[0]", line);
  expect_error(with("{materials: [ballast, steel], friction: 0.9}, {materials: [steel, ballast], friction: 0.1}"),
               "stages[2].contacts[1].materials", line);
  expect_error(with("{materials: [ballast, steel], friction: -1}"), "stages[2].contacts[0].friction", line);
  // A bond's incremental contact keeps the stiffness it was installed with.
  std::string text = with("{materials: [ballast, ballast], emod: 2e9}");
  text.replace(text.find("    same_body_only: false"), 25, "    same_body_only: false\n    incremental_contact: true");
  msg = expect_error(text, "stages[2].contacts[0].emod", line + 1);
  EXPECT_NE(msg.find("incremental_contact"), std::string::npos) << msg;
}

TEST(ScenarioYaml, UnknownKeySuggestsClosest) {
  const std::string msg = expect_replaced_error("{name: ballast, density: 2500}",
                                                "{name: ballast, densty: 2500}",
                                                "materials[0].densty");
  EXPECT_NE(msg.find("unknown key 'densty'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'density'?"), std::string::npos) << msg;
  // A key that belongs to another motion type is unknown for this one.
  const std::string motion =
      expect_replaced_error("{type: velocity, velocity: [0, 0, -0.02]}",
                            "{type: velocity, amplitude: 1, velocity: [0, 0, -0.02]}",
                            "walls[1].motion.amplitude");
  EXPECT_NE(motion.find("motion type 'velocity'"), std::string::npos) << motion;
  expect_replaced_error("skin: 0.001", "skni: 0.001", "skni");
  expect_error(replaced("skin: 0.001", "skin: 0.001\nskin: 0.002"), "skin",
               line_of(full_scenario, "skin: 0.001") + 1);  // a duplicate key
}

TEST(ScenarioYaml, YamlSyntaxErrorHasLineAndColumn) {
  const std::string text = replaced("gravity: [0, 0, -9.81]", "gravity: [0, 0, -9.81");
  try {
    parse_scenario(text, file_name);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file_name);
    EXPECT_GE(e.line(), line_of(full_scenario, "gravity: [0, 0, -9.81]"));
    EXPECT_GT(e.column(), 0);
    EXPECT_NE(std::string(e.what()).find("invalid YAML"), std::string::npos) << e.what();
  }
  expect_error("", "<top level>", 0);
  expect_error("- a\n- b\n", "<top level>", 1);
}

TEST(ScenarioYaml, OverridesByIndexAndByName) {
  const spec::Scenario s = parse_scenario(
      full_scenario, file_name,
      {"stages.2.steps=5000", "walls.top.motion.velocity=[0,0,-0.01]", "contacts.0.friction=0.4",
       "stages.settle.install_bonds=false", "bonds.0.friction_angle_deg=30",
       "domain.periodic=[false, true, false]", "stages.load.max_steps=1e6"});
  EXPECT_EQ(*s.stages[2].steps, 5000);
  expect_vec(s.walls[1].motion.velocity, 0, 0, -0.01);
  EXPECT_DOUBLE_EQ(s.contacts[0].friction, 0.4);
  EXPECT_FALSE(s.stages[0].install_bonds);
  EXPECT_NEAR(s.bonds[0].friction_angle, pi / 6, 1e-15);
  EXPECT_TRUE(s.periodic[1]);
  EXPECT_EQ(s.stages[1].max_steps, 1000000);  // a key created by the override
  EXPECT_EQ(s.overrides.size(), 7u);
}

TEST(ScenarioYaml, BadOverrides) {
  std::string msg = expect_error(full_scenario, "walls.roof.motion.velocity", 0,
                                 {"walls.roof.motion.velocity=[0,0,1]"});
  EXPECT_NE(msg.find("walls.roof.motion.velocity=[0,0,1]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no element 'roof'"), std::string::npos) << msg;
  msg = expect_error(full_scenario, "stages.7.steps", 0, {"stages.7.steps=1"});
  EXPECT_NE(msg.find("'7'"), std::string::npos) << msg;
  msg = expect_error(full_scenario, "domain.low.x", 0, {"domain.low.x=1"});
  EXPECT_NE(msg.find("no key 'low'"), std::string::npos) << msg;
  expect_error(full_scenario, "seed.x", 0, {"seed.x=1"});
  expect_error(full_scenario, "seed", 0, {"seed"});
  expect_error(full_scenario, "a..b", 0, {"a..b=1"});
  expect_error(full_scenario, "seed", 0, {"seed=[1,"});
  // The value is checked by the typed parse and blamed on the override.
  msg = expect_error(full_scenario, "contacts[0].friction", 0, {"contacts.0.friction=abc"});
  EXPECT_NE(msg.find("contacts.0.friction=abc"), std::string::npos) << msg;
  msg = expect_error(full_scenario, "walls[1].motion.velocity[2]", 0,
                     {"walls.top.motion.velocity=[0,0,fast]"});
  EXPECT_NE(msg.find("override"), std::string::npos) << msg;
  // A created key must still be a key of the schema.
  msg = expect_error(full_scenario, "materials[0].densty", 0, {"materials.ballast.densty=3"});
  EXPECT_NE(msg.find("did you mean 'density'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace ballast::io
