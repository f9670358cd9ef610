// `ballast calibrate` on the UCS specimen recovers known parameters: the targets are the metrics
// of a run at known E*_bar and sigma_c (Table 1), the search starts elsewhere in the bounds, and
// the fit must come back within 10 % of the known values. Runs scenarios/calibration/
// calibrate_ucs.yaml serially, with density scaling and a looser settle for speed (the targets
// are made with the same settings, so the recovery test is unaffected).

#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/calibrate.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <unistd.h>

namespace ballast::io {
namespace {

namespace fs = std::filesystem;

const std::string calibration_file = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/calibrate_ucs.yaml";

// One serial run of the scenario, reporting its measure metrics (what `ballast run` does on one
// rank, without the files).
ScenarioOutcome serial_run(const spec::Scenario& sc) {
  System system;
  build_system(sc, system);
  ScenarioRunner runner(sc, system);
  SpecimenProbe probe(sc, system);
  runner.prepare();
  runner.run(probe);
  ScenarioOutcome out;
  out.ok = probe.finished();
  out.metrics = probe.result().metrics();
  return out;
}

double metric(const ScenarioOutcome& o, const std::string& name) {
  for (const auto& [n, v] : o.metrics)
    if (n == name) return v;
  return std::nan("");
}

TEST(CalibrateUcs, RecoversKnownBondModulusAndStrength) {
  Calibration cal = load_calibration(calibration_file);
  ASSERT_EQ(cal.parameters.size(), 2u);
  cal.fixed.push_back("mass_scaling={factor: 10}");
  cal.fixed.push_back("stages.settle.solve_ratio=1e-2");
  Eigen::VectorXd known(2);
  known << 1.2e8, 1.7e7;  // Table 1: E*_bar, sigma_c (c tied at 16.5 / 17)
  const ScenarioOutcome truth =
      serial_run(parse_scenario(cal.scenario_text, cal.scenario_file, evaluation_overrides(cal, known)));
  ASSERT_TRUE(truth.ok);
  for (auto& t : cal.targets) t.value = metric(truth, t.metric);
  // Start 1.7x above in modulus and 1.7x below in strength.
  cal.parameters[0].start = 2.0e8;
  cal.parameters[1].start = 1.0e7;
  cal.optimizer.max_evaluations = 12;
  cal.optimizer.stop_objective = 0.25 * 0.25;  // every target within a quarter tolerance

  CalibrationSettings settings;
  settings.output = (fs::temp_directory_path() / ("ballast_calibrate_ucs_" + std::to_string(::getpid()))).string();
  settings.overwrite = true;
  const ScenarioEvaluator evaluate = [](const spec::Scenario& sc, const std::string&) { return serial_run(sc); };
  const CalibrationOutcome out = calibrate(cal, settings, Reducer(), evaluate);
  fs::remove_all(settings.output);

  ASSERT_EQ(out.fit.best.size(), 2);
  EXPECT_NEAR(out.fit.best[0], known[0], 0.10 * known[0]) << out.fit.stop_reason;
  EXPECT_NEAR(out.fit.best[1], known[1], 0.10 * known[1]) << out.fit.stop_reason;
  EXPECT_EQ(out.failed, 0);
  std::printf("recovered E*_bar %.4g (known %.4g, %+.1f %%, s.e. %.2g), sigma_c %.4g (known %.4g, %+.1f %%, s.e. %.2g) "
              "in %zu evaluations: %s\n",
              out.fit.best[0], known[0], 100.0 * (out.fit.best[0] / known[0] - 1.0), out.fit.standard_error[0],
              out.fit.best[1], known[1], 100.0 * (out.fit.best[1] / known[1] - 1.0), out.fit.standard_error[1],
              out.fit.history.size(), out.fit.stop_reason.c_str());
}

}  // namespace
}  // namespace ballast::io
