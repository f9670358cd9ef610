// scenarios/triaxial/loop_sun2016.yaml against its scenario and the Sun et al. data: the loop
// file parses, selects its six axial curves (qmax 230 kPa; sigma3 10, 30, 60 kPa; f 10, 40 Hz), every held-out condition exists, every binding,
// parameter and effect key lands in cyclic_triaxial.yaml, and the scenario's own defaults are
// the bound values at its default condition (sigma3 30 kPa, qmax 230 kPa, f 20 Hz), so the file
// run alone and the loop's run of that curve are the same specimen.
#include "io/loop.hpp"
#include "io/measured_data.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ballast::io {
namespace {

const std::string folder = std::string(BALLAST_SOURCE_DIR) + "/scenarios/triaxial/";

// key -> value of the bindings at the given conditions; bindings of one key add up, as in the loop.
std::vector<std::string> bound(const LoopConfig& c, const std::map<std::string, double>& conditions) {
  std::vector<std::pair<std::string, double>> sums;
  for (const auto& b : c.bindings) {
    const double v = b.offset + b.scale * std::pow(conditions.at(b.condition), b.power);
    const auto it = std::find_if(sums.begin(), sums.end(), [&](const auto& e) { return e.first == b.key; });
    if (it == sums.end()) sums.emplace_back(b.key, v);
    else it->second += v;
  }
  std::vector<std::string> out;
  for (const auto& [k, v] : sums) out.push_back(k + "=" + std::to_string(v));
  return out;
}

const spec::WallMotion& motion(const spec::Scenario& s, const std::string& stage, const std::string& wall) {
  const auto st = std::find_if(s.stages.begin(), s.stages.end(), [&](const auto& x) { return x.name == stage; });
  EXPECT_NE(st, s.stages.end()) << stage;
  const auto m = std::find_if(st->wall_motion.begin(), st->wall_motion.end(), [&](const auto& x) { return x.first == wall; });
  EXPECT_NE(m, st->wall_motion.end()) << stage << " " << wall;
  return m->second;
}

TEST(Sun2016LoopFile, SelectsTheAxialCurvesAndItsHoldouts) {
  const LoopConfig c = read_loop_config(folder + "loop_sun2016.yaml");
  const MeasuredData d = select_curves(read_csv(c.data), c.selection);
  EXPECT_EQ(d.curves.size(), 6u);
  for (const auto& mc : d.curves) EXPECT_EQ(mc.conditions[1], 230.0) << mc.label;
  for (const auto& match : c.holdout) {
    const bool found = std::any_of(d.curves.begin(), d.curves.end(), [&](const MeasuredCurve& mc) {
      return std::all_of(match.begin(), match.end(), [&](const auto& kv) {
        const auto at = std::find(d.condition_names.begin(), d.condition_names.end(), kv.first);
        return mc.conditions[static_cast<std::size_t>(at - d.condition_names.begin())] == kv.second;
      });
    });
    EXPECT_TRUE(found);
  }
  for (const auto& mc : d.curves)
    for (const double x : mc.x) EXPECT_TRUE(x >= 1.0 && x <= 10.0) << mc.label;
}

TEST(Sun2016LoopFile, DefaultsAreTheBoundValuesAtTheDefaultCondition) {
  const LoopConfig c = read_loop_config(folder + "loop_sun2016.yaml");
  const spec::Scenario plain = load_scenario(c.scenario);
  const spec::Scenario bound_run = load_scenario(c.scenario, bound(c, {{"sigma3_kPa", 30}, {"qmax_kPa", 230}, {"f_Hz", 20}}));
  for (const std::string stage : {"confine", "cyclic"})
    for (const std::string wall : {"top", "west", "east", "south", "north"}) {
      EXPECT_DOUBLE_EQ(*motion(plain, stage, wall).target_stress, *motion(bound_run, stage, wall).target_stress) << stage << wall;
      EXPECT_DOUBLE_EQ(motion(plain, stage, wall).cyclic_amplitude, motion(bound_run, stage, wall).cyclic_amplitude);
    }
  // sigma1 runs from sigma3 + 10 kPa to sigma3 + qmax.
  const auto& top = motion(plain, "cyclic", "top");
  EXPECT_DOUBLE_EQ(*top.target_stress - top.cyclic_amplitude, 40.0e3);
  EXPECT_DOUBLE_EQ(*top.target_stress + top.cyclic_amplitude, 260.0e3);
  EXPECT_DOUBLE_EQ(top.cyclic_frequency, 20.0);
  ASSERT_TRUE(plain.measure.has_value());
  EXPECT_DOUBLE_EQ(plain.measure->frequency, 20.0);
  // Ten cycles at every frequency: the scenario's 0.5 s at 20 Hz is the bound duration there.
  const auto cyclic = std::find_if(plain.stages.begin(), plain.stages.end(), [](const auto& x) { return x.name == "cyclic"; });
  const auto cyclic_bound =
      std::find_if(bound_run.stages.begin(), bound_run.stages.end(), [](const auto& x) { return x.name == "cyclic"; });
  ASSERT_TRUE(cyclic->duration && cyclic_bound->duration);
  EXPECT_DOUBLE_EQ(*cyclic->duration, *cyclic_bound->duration);
}

TEST(Sun2016LoopFile, EveryParameterAndEffectKeyParsesAtItsBounds) {
  const LoopConfig c = read_loop_config(folder + "loop_sun2016.yaml");
  std::vector<std::string> base = c.overrides;
  const auto add = bound(c, {{"sigma3_kPa", 60}, {"qmax_kPa", 460}, {"f_Hz", 60}});
  base.insert(base.end(), add.begin(), add.end());
  for (const bool upper : {false, true}) {
    std::vector<std::string> ov = base;
    for (const auto& p : c.parameters) ov.push_back(p.key + "=" + std::to_string(upper ? p.upper : p.lower));
    for (const auto& e : c.effects) {
      ov.insert(ov.end(), e.overrides.begin(), e.overrides.end());
      for (const auto& p : e.parameters) ov.push_back(p.key + "=" + std::to_string(upper ? p.upper : p.lower));
    }
    EXPECT_NO_THROW((void)load_scenario(c.scenario, ov)) << (upper ? "upper" : "lower");
  }
}

}  // namespace
}  // namespace ballast::io
