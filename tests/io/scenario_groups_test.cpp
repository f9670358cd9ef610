// The stage keys of sphere groups and trimming (groups, group_motion, rotation_fixed, trim) and
// group members in the measure block: what they parse into, and the errors they give.
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"

#include "engine/core/particles.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ballast::io {
namespace {

const std::string file_name = "/cases/strip.yaml";

const std::string text = R"(name: strip
domain: {lo: [0, 0, 0], hi: [0.02, 0.01, 0.12]}
materials:
  - {name: hdpe, density: 950}
contacts:
  - {materials: [hdpe, hdpe], emod: 1.5e6, friction: 0.18}
bonds:
  - {materials: [hdpe, hdpe], emod: 5.3e7, tensile_strength: 8.7e6, cohesion: 3.98e7, same_body_only: false}
particles:
  - {type: random, material: hdpe, lo: [0, 0, 0], hi: [0.013, 0.002, 0.108], radius_min: 1.0e-3,
     radius_max: 1.0e-3, porosity: 0.28, allow_overlap: true}
stages:
  - name: bond
    steps: 1
    trim: {type: cylinder, base: [0, 0, 0], axis: [0, 0, 1], radius: 0.05, height: 0.108}
    install_bonds: true
    groups:
      - {name: grip, lo: [-1, -1, -1], hi: [1, 1, 0.002]}
      - {name: load, lo: [-1, -1, 0.106], hi: [1, 1, 1]}
    rotation_fixed: true
    group_motion:
      grip: {type: fixed}
  - name: pull
    steps: 10
    group_motion:
      load: {type: velocity, velocity: [0, 0, 0.05], fixity: "vx vy vz"}
      grip: {type: free}
measure: {test: tension, stage: pull, force: [load], gauge: [grip, load], length: 0.107, area: 2.6e-5}
)";

std::string replaced(const std::string& from, const std::string& to) {
  std::string t = text;
  const auto pos = t.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) t.replace(pos, from.size(), to);
  return t;
}

// Expects an InputError at `key`; returns its message.
std::string error_at(const std::string& scenario, const std::string& key) {
  try {
    parse_scenario(scenario, file_name, {});
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(file_name), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no InputError at " << key;
  return {};
}

TEST(ScenarioGroups, ParseIntoStageActions) {
  const spec::Scenario s = parse_scenario(text, file_name, {});
  ASSERT_EQ(s.stages.size(), 2u);
  const spec::Stage& bond = s.stages[0];
  ASSERT_TRUE(bond.trim.has_value());
  EXPECT_EQ(bond.trim->kind, spec::TrimRegion::Kind::cylinder);
  EXPECT_DOUBLE_EQ(bond.trim->radius, 0.05);
  ASSERT_EQ(bond.groups.size(), 2u);
  EXPECT_EQ(bond.groups[1].name, "load");
  EXPECT_DOUBLE_EQ(bond.groups[1].lo.z(), 0.106);
  EXPECT_TRUE(bond.rotation_fixed);
  ASSERT_EQ(bond.group_motion.size(), 1u);
  EXPECT_EQ(bond.group_motion[0].second.kind, spec::GroupMotion::Kind::fixed);
  EXPECT_EQ(bond.group_motion[0].second.fixity, fix_all);
  const spec::Stage& pull = s.stages[1];
  ASSERT_EQ(pull.group_motion.size(), 2u);
  EXPECT_EQ(pull.group_motion[0].first, "load");
  EXPECT_EQ(pull.group_motion[0].second.kind, spec::GroupMotion::Kind::velocity);
  EXPECT_DOUBLE_EQ(pull.group_motion[0].second.velocity.z(), 0.05);
  EXPECT_EQ(pull.group_motion[0].second.fixity, fix_translation);
  EXPECT_EQ(pull.group_motion[1].second.kind, spec::GroupMotion::Kind::free);
  ASSERT_TRUE(s.measure.has_value());
  EXPECT_EQ(s.measure->force[0], "load");
  EXPECT_EQ(s.measure->gauge[0], "grip");
}

TEST(ScenarioGroups, ErrorsNameTheKey) {
  std::string msg = error_at(replaced("      load: {type: velocity", "      lode: {type: velocity"), "stages[1].group_motion.lode");
  EXPECT_NE(msg.find("unknown sphere group 'lode'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'load'"), std::string::npos) << msg;
  error_at(replaced("hi: [1, 1, 0.002]", "hi: [1, 1, -2]"), "stages[0].groups[0].hi");
  error_at(replaced("{type: fixed}", "{type: fix}"), "stages[0].group_motion.grip.type");
  error_at(replaced("{type: fixed}", "{type: fixed, velocity: [0, 0, 1]}"), "stages[0].group_motion.grip.velocity");
  error_at(replaced("{type: velocity, velocity: [0, 0, 0.05], fixity: \"vx vy vz\"}", "{type: velocity}"),
           "stages[1].group_motion.load.velocity");
  msg = error_at(replaced("fixity: \"vx vy vz\"", "fixity: none"), "stages[1].group_motion.load.fixity");
  EXPECT_NE(msg.find("type: free"), std::string::npos) << msg;
  error_at(replaced("{name: load, lo", "{name: grip, lo"), "stages[0].groups[1].name");
  error_at(replaced("trim: {type: cylinder", "trim: {type: sphere"), "stages[0].trim.type");
  error_at(replaced("radius: 0.05, height", "radius: 0, height"), "stages[0].trim.radius");
  error_at(replaced("rotation_fixed: true", "rotation_fixed: yes please"), "stages[0].rotation_fixed");
  msg = error_at(replaced("force: [load]", "force: [loads]"), "measure.force[0]");
  EXPECT_NE(msg.find("wall or sphere group"), std::string::npos) << msg;
  // A group may only be moved once a stage (this one or an earlier one) has defined it.
  error_at(replaced("    group_motion:\n      grip: {type: fixed}", "    group_motion:\n      load2: {type: fixed}"),
           "stages[0].group_motion.load2");
}

}  // namespace
}  // namespace ballast::io
