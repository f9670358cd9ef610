// The calibration file reader (errors name file, key and line) and the calibration driver with
// a stand-in evaluator whose metrics are closed-form functions of the scenario values: the fit
// recovers them, ties move with their parameter, and a rerun takes every evaluation from the cache.

#include "io/calibrate.hpp"

#include "io/input_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace ballast::io {
namespace {

namespace fs = std::filesystem;

const std::string scenario_text = R"(name: tiny
domain: {lo: [0, 0, 0], hi: [1, 1, 1]}
materials:
  - {name: rock, preset: seed002.ballast}
  - {name: steel, density: 0}
contacts:
  - {materials: [rock, steel], preset: seed002.ballast}
bonds:
  - {materials: [rock, rock], preset: seed002.ballast_bond}
walls:
  - {name: bottom, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: top, material: steel, type: plane, point: [0, 0, 1], normal: [0, 0, -1]}
stages:
  - {name: compress, steps: 1}
measure: {test: compression, stage: compress, axis: [0, 0, 1], force: [top, bottom], gauge: [top, bottom], area: 1.0}
)";

const std::string calibration_text = R"(name: tiny_fit
scenario: tiny.yaml
set:
  - bonds.0.friction_angle_deg=30
parameters:
  - name: modulus
    key: bonds.0.emod
    lower: 1.0e7
    upper: 1.0e9
    scale: log
  - name: strength
    key: bonds.0.tensile_strength
    lower: 1.0e6
    upper: 1.0e8
    scale: log
    start: 5.0e7
    tied:
      - {key: bonds.0.cohesion, ratio: 0.5}
targets:
  - {metric: modulus, value: 3.0e8, tolerance: 0.01}
  - {metric: peak_stress, value: 2.0e6, tolerance: 0.01}
optimizer: {max_evaluations: 30, seed: 3, stop_within: 0.01}
)";

class Calibrate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ballast_calibrate_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.yaml") << scenario_text;
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::string file() const { return (dir_ / "fit.yaml").string(); }
  std::string error_of(const std::string& text) const {
    try {
      parse_calibration(text, file());
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file()) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return {};
  }
  fs::path dir_;
};

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = calibration_text;
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST_F(Calibrate, ParsesParametersTiesTargetsAndOverrides) {
  const Calibration c = parse_calibration(calibration_text, file());
  EXPECT_EQ(c.name, "tiny_fit");
  EXPECT_EQ(c.scenario_file, (dir_ / "tiny.yaml").lexically_normal().string());
  ASSERT_EQ(c.parameters.size(), 2u);
  EXPECT_TRUE(c.parameters[0].log);
  EXPECT_EQ(c.parameters[1].tied[0].key, "bonds.0.cohesion");
  EXPECT_EQ(c.optimizer.max_evaluations, 30);
  EXPECT_DOUBLE_EQ(c.optimizer.stop_objective, 1e-4);
  EXPECT_EQ(c.output, "out/tiny_fit");
  Eigen::VectorXd x(2);
  x << 2e8, 4e7;
  const auto ov = evaluation_overrides(c, x);
  ASSERT_EQ(ov.size(), 4u);
  EXPECT_EQ(ov[0], "bonds.0.friction_angle_deg=30");
  EXPECT_EQ(ov[1], "bonds.0.emod=200000000");
  EXPECT_EQ(ov[3], "bonds.0.cohesion=20000000");
  // The hash names the run: the same for the same inputs, another for another rank count or value.
  EXPECT_EQ(evaluation_hash(c, ov, 1), evaluation_hash(c, ov, 1));
  EXPECT_NE(evaluation_hash(c, ov, 1), evaluation_hash(c, ov, 2));
  x[0] = 2.0000001e8;
  EXPECT_NE(evaluation_hash(c, ov, 1), evaluation_hash(c, evaluation_overrides(c, x), 1));
}

TEST_F(Calibrate, BadFilesNameKeyAndLine) {
  std::string msg = error_of(replaced("scale: log\n  - name: strength", "scale: logg\n  - name: strength"));
  EXPECT_NE(msg.find(":10:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("parameters[0].scale"), std::string::npos) << msg;
  msg = error_of(replaced("metric: peak_stress", "metric: peak_strength"));
  EXPECT_NE(msg.find("targets[1].metric"), std::string::npos) << msg;
  EXPECT_NE(msg.find("strain_at_peak"), std::string::npos) << msg;  // lists the metrics
  // A key the scenario does not have: the error is at the calibration key, with the scenario's reason.
  msg = error_of(replaced("key: bonds.0.emod", "key: bonds.0.emodd"));
  EXPECT_NE(msg.find(":7:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("parameters[0].key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("emodd"), std::string::npos) << msg;
  msg = error_of(replaced("bonds.0.friction_angle_deg=30", "bonds.0.friction_angle_deg=95"));
  EXPECT_NE(msg.find("set[0]"), std::string::npos) << msg;
  msg = error_of(replaced("start: 5.0e7", "start: 5.0e9"));
  EXPECT_NE(msg.find("parameters[1].start"), std::string::npos) << msg;
  msg = error_of(replaced("{key: bonds.0.cohesion, ratio: 0.5}", "{key: bonds.0.emod, ratio: 0.5}"));
  EXPECT_NE(msg.find("parameters[1].tied[0].key"), std::string::npos) << msg;
  msg = error_of(replaced("max_evaluations: 30", "max_evaluations: 2"));
  EXPECT_NE(msg.find("optimizer.max_evaluations"), std::string::npos) << msg;
  msg = error_of(replaced("scenario: tiny.yaml", "scenario: none.yaml"));
  EXPECT_NE(msg.find("key 'scenario'"), std::string::npos) << msg;
  msg = error_of(replaced("optimizer:", "optimiser:"));
  EXPECT_NE(msg.find("did you mean 'optimizer'"), std::string::npos) << msg;
  // A scenario without a measure block reports nothing to calibrate against.
  std::string no_measure = scenario_text;
  no_measure.erase(no_measure.find("measure:"));
  std::ofstream(dir_ / "tiny.yaml") << no_measure;
  msg = error_of(calibration_text);
  EXPECT_NE(msg.find("no measure block"), std::string::npos) << msg;
}

// Stand-in for a DEM run: modulus = 1.5 E*_bar, peak = 0.1 sigma_c + 0.2 c (so the tie matters).
ScenarioOutcome closed_form(const spec::Scenario& sc, int& calls) {
  ++calls;
  ScenarioOutcome out;
  out.ok = true;
  for (const auto& name : metric_names()) out.metrics.emplace_back(name, 0.0);
  for (auto& [name, value] : out.metrics) {
    if (name == "modulus") value = 1.5 * *sc.bonds[0].emod;
    if (name == "peak_stress") value = 0.1 * sc.bonds[0].tensile_strength + 0.2 * sc.bonds[0].cohesion;
  }
  return out;
}

TEST_F(Calibrate, RecoversClosedFormParametersAndRerunsFromTheCache) {
  const Calibration c = parse_calibration(calibration_text, file());
  int calls = 0;
  const ScenarioEvaluator eval = [&](const spec::Scenario& sc, const std::string&) { return closed_form(sc, calls); };
  CalibrationSettings s;
  s.output = (dir_ / "out").string();
  s.quiet = true;
  const Reducer serial;
  const CalibrationOutcome a = calibrate(c, s, serial, eval);
  // modulus 3e8 = 1.5 E  ->  E = 2e8;  peak 2e6 = (0.1 + 0.2 * 0.5) sigma  ->  sigma = 1e7.
  EXPECT_NEAR(a.fit.best[0], 2e8, 2e8 * 0.01 * 0.01 * 2);
  EXPECT_NEAR(a.fit.best[1], 1e7, 1e7 * 0.01 * 0.01 * 2);
  EXPECT_EQ(a.fit.stop_reason, "objective reached");
  EXPECT_EQ(a.cached, 0);
  EXPECT_EQ(calls, static_cast<int>(a.fit.history.size()));
  // Residuals are in tolerances (1 % of the target): d(modulus)/dE = 1.5, so the standard error
  // of E is 1 % of 3e8 / 1.5 = 2e6.
  EXPECT_NEAR(a.fit.standard_error[0], 2e6, 2e6 * 0.01);
  EXPECT_NEAR(a.fit.standard_error[1], 0.01 * 2e6 / 0.2, 1e5 * 0.01);
  for (const char* f : {"calibration.csv", "result.md", "result.json"}) EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  std::ifstream csv(dir_ / "out" / "calibration.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("evaluation,modulus,strength,bonds.0.cohesion,"), std::string::npos) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, a.fit.history.size());

  // Without --overwrite the directory is refused; with it every evaluation comes from the cache.
  EXPECT_THROW(calibrate(c, s, serial, eval), std::runtime_error);
  s.overwrite = true;
  const int before = calls;
  const CalibrationOutcome b = calibrate(c, s, serial, eval);
  EXPECT_EQ(calls, before);
  EXPECT_EQ(b.cached, static_cast<int>(b.fit.history.size()));
  EXPECT_EQ(b.fit.best, a.fit.best);
}

TEST_F(Calibrate, FailedRunsAreRecordedAndAvoided) {
  const Calibration c = parse_calibration(calibration_text, file());
  int calls = 0;
  // Runs with a tensile strength above 6e7 "crash": the first probe along it (7.9e7) does.
  const ScenarioEvaluator eval = [&](const spec::Scenario& sc, const std::string&) {
    if (sc.bonds[0].tensile_strength > 6e7) throw std::runtime_error("unstable");
    return closed_form(sc, calls);
  };
  CalibrationSettings s;
  s.output = (dir_ / "out").string();
  s.quiet = true;
  const CalibrationOutcome a = calibrate(c, s, Reducer(), eval);
  EXPECT_NEAR(a.fit.best[0], 2e8, 2e8 * 1e-3);
  EXPECT_NEAR(a.fit.best[1], 1e7, 1e7 * 1e-3);
  EXPECT_GE(a.failed, 1);
  EXPECT_EQ(a.failed, static_cast<int>(a.fit.history.size()) - calls);
  std::ifstream csv(dir_ / "out" / "calibration.csv");
  std::ostringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find(",failed,"), std::string::npos);
}

}  // namespace
}  // namespace ballast::io
