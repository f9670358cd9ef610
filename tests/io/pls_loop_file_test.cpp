// scenarios/calibration/loop_pls.yaml against the PLS scenarios and the seed's laboratory values:
// the loop file parses, selects one curve per template with the seed's Is, resolves one scenario
// per template, holds template 3 out, and every parameter, tied key and effect key lands in each
// of the three scenarios at both bounds.
#include "io/loop.hpp"
#include "io/measured_data.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io {
namespace {

const std::string folder = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/";

TEST(PlsLoopFile, OneScenarioPerTemplateWithTheSeedValues) {
  const LoopConfig c = read_loop_config(folder + "loop_pls.yaml");
  const MeasuredData d = select_curves(read_csv(c.data), c.selection);
  ASSERT_EQ(d.curves.size(), 3u);
  const double lab[3] = {1284, 1271, 1213};  // seed 002, "PLS test"
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(d.curves[k].y.size(), 1u);
    EXPECT_DOUBLE_EQ(d.curves[k].y[0], lab[k]);
    const std::string s = scenario_for(c.scenario, d.condition_names, d.curves[k].conditions);
    EXPECT_EQ(std::filesystem::path(s).filename(), "pls_template" + std::to_string(k + 1) + ".yaml");
    EXPECT_TRUE(std::filesystem::exists(s)) << s;
  }
  ASSERT_EQ(c.holdout.size(), 1u);
  EXPECT_EQ(c.holdout[0].at("template"), 3.0);
  ASSERT_EQ(c.parameters.size(), 1u);
  ASSERT_EQ(c.parameters[0].tied.size(), 1u);
  EXPECT_NEAR(c.parameters[0].tied[0].second, 16.5 / 17.0, 1e-6);  // Table 1: c / sigma_c
}

TEST(PlsLoopFile, EveryKeyParsesInEveryScenarioAtItsBounds) {
  const LoopConfig c = read_loop_config(folder + "loop_pls.yaml");
  for (const int t : {1, 2, 3}) {
    const std::string s = scenario_for(c.scenario, {"template"}, {static_cast<double>(t)});
    for (const bool upper : {false, true}) {
      std::vector<std::string> ov = c.overrides;
      for (const auto& p : c.parameters) {
        const double v = upper ? p.upper : p.lower;
        ov.push_back(p.key + "=" + std::to_string(v));
        for (const auto& [key, ratio] : p.tied) ov.push_back(key + "=" + std::to_string(ratio * v));
      }
      for (const auto& e : c.effects) {
        ov.insert(ov.end(), e.overrides.begin(), e.overrides.end());
        for (const auto& p : e.parameters) ov.push_back(p.key + "=" + std::to_string(upper ? p.upper : p.lower));
      }
      spec::Scenario sc;
      EXPECT_NO_THROW(sc = load_scenario(s, ov)) << s << (upper ? " upper" : " lower");
      ASSERT_TRUE(sc.measure.has_value()) << s;
    }
  }
}

}  // namespace
}  // namespace ballast::io
