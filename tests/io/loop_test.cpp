// The loop's logic on a model whose answer is known: the "simulation" is a closed-form stress-strain
// law read from the scenario values (so the test runs in milliseconds), the data come from the same
// law with an extra effect switched on and noise added, and that effect is not declared. The loop
// must find structure in the declared model's residual, rank the hidden effect first, bring the
// error down to the noise, and keep the base model when the data carry no extra effect.

#include "io/input_error.hpp"
#include "io/loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <algorithm>
#include <utility>
#include <vector>

namespace ballast::io {
namespace {

const std::string scenario_file = std::string(BALLAST_SOURCE_DIR) + "/tests/io/data/column.yaml";
constexpr double noise = 2.0e4;  // Pa

// The stand-in for a DEM run: stress = E eps (1 + a eps / 0.01) + b c, with E the first contact's
// modulus, a ("stiffening") the first contact's friction, b ("offset") the second contact's
// friction times 1e6 Pa, and the condition c carried in local_damping.
double law(double e, double a, double b, double c, double eps) { return e * eps * (1.0 + a * eps / 0.01) + 1e6 * b * c; }

SimulatedRun closed_form(const spec::Scenario& sc, const std::string&) {
  SimulatedRun run;
  run.ok = true;
  for (int k = 0; k <= 100; ++k) {
    CurvePoint p;
    p.strain = 0.02 * k / 100.0;
    p.stress = law(*sc.contacts[0].emod, sc.contacts[0].friction, sc.contacts[1].friction, sc.local_damping, p.strain);
    run.curve.push_back(p);
  }
  return run;
}

struct Files {
  std::filesystem::path dir;
  std::string loop;
  double chi2_truth = 0.0;  ///< chi2 of the generating law on the training curves: the noise floor
};

Files write_case(const std::string& name, double a_true, double b_true) {
  Files f;
  f.dir = std::filesystem::temp_directory_path() / ("ballast_loop_test_" + name);
  std::filesystem::remove_all(f.dir);
  std::filesystem::create_directories(f.dir);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, noise);
  {
    std::ofstream csv(f.dir / "data.csv");
    csv << "# synthetic\ncondition,strain,stress\n";
    for (double c : {0.1, 0.2, 0.3, 0.4, 0.5})
      for (int k = 1; k <= 20; ++k) {
        const double eps = 0.02 * k / 20.0;
        const double e = g(rng);
        csv << c << "," << eps << "," << law(2.0e8, a_true, b_true, c, eps) + e << "\n";
        if (c < 0.45) f.chi2_truth += e * e / (noise * noise);
      }
  }
  f.loop = (f.dir / "loop.yaml").string();
  std::ofstream y(f.loop);
  y << "scenario: " << scenario_file << "\n"
    << "data: {file: data.csv, x: strain, y: stress, conditions: [condition], sigma: {absolute: " << noise << "}}\n"
    << "bind: [{condition: condition, key: local_damping}]\n"
    << "observable: {x: strain, y: stress}\n"
    << "parameters: [{key: contacts.0.emod, lower: 5.0e7, upper: 1.0e9, log: true}]\n"
    << "effects:\n"
    << "  - {name: stiffening, signature: stiffening with strain,\n"
    << "     parameters: [{key: contacts.0.friction, lower: 0, upper: 2, off: 0}]}\n"
    << "  - {name: offset, signature: shift growing with the condition,\n"
    << "     parameters: [{key: contacts.1.friction, lower: 0, upper: 1, off: 0}]}\n"
    << "holdout: [{condition: 0.5}]\n"
    << "optimizer: {max_evaluations: 30}\n";
  return f;
}

LoopResult run_case(const Files& f) {
  const LoopConfig config = read_loop_config(f.loop);
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  // The column scenario's contacts have friction 0.5; the loop's overrides set them per variant,
  // so reset them to 'off' for the declared model.
  LoopConfig c = config;
  c.overrides = {"contacts.0.friction=0", "contacts.1.friction=0"};
  return run_loop(c, data, closed_form, (f.dir / "runs").string(), {}, Reducer{});
}

TEST(Loop, NamesTheHiddenStiffeningAndBringsTheErrorToTheNoise) {
  const Files f = write_case("stiffening", 0.6, 0.0);
  const LoopResult r = run_case(f);
  EXPECT_TRUE(r.base.train_diagnosis.structured);
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_EQ(r.ranking[0].name, "stiffening");
  ASSERT_GE(r.chosen, 0);
  const LoopModel& m = r.chosen_model();
  EXPECT_EQ(m.name, "stiffening");
  // Down to the noise: no worse than the generating law itself, and not much better (2 parameters
  // can absorb about 2 units of chi2).
  EXPECT_LT(m.chi2_train, 1.01 * f.chi2_truth);
  EXPECT_GT(m.chi2_train, f.chi2_truth - 10.0);
  EXPECT_LT(m.chi2_holdout, 0.05 * r.base.chi2_holdout);
  EXPECT_NEAR(m.values(0) / 2.0e8, 1.0, 0.02);
  EXPECT_NEAR(m.values(1), 0.6, 0.05);
  // Standard errors from the finite-difference Jacobian: finite, and the true values lie within
  // 4 of them (linear least squares: the fit scatters by about one standard error).
  ASSERT_EQ(m.standard_error.size(), 2);
  EXPECT_TRUE(std::isfinite(m.standard_error(0)) && m.standard_error(0) > 0.0);
  EXPECT_LT(std::abs(m.values(0) - 2.0e8), 4.0 * m.standard_error(0));
  EXPECT_LT(std::abs(m.values(1) - 0.6), 4.0 * m.standard_error(1));
  EXPECT_FALSE(m.train_diagnosis.structured);
  write_loop_report(f.dir.string(), read_loop_config(f.loop), r);
  EXPECT_TRUE(std::filesystem::exists(f.dir / "loop.md"));
  // A rerun on the same cache simulates nothing and takes the same path to the same numbers (the
  // cache keeps every digit of what it stores).
  EXPECT_GT(r.simulations, 0);
  const LoopResult again = run_case(f);
  EXPECT_EQ(again.simulations, 0);
  EXPECT_EQ(again.chosen_model().name, m.name);
  EXPECT_EQ(again.chosen_model().values, m.values);
  EXPECT_EQ(again.base.chi2_train, r.base.chi2_train);
  std::filesystem::remove_all(f.dir);
}

TEST(Loop, NamesAConditionDependentEffect) {
  const Files f = write_case("offset", 0.0, 0.2);
  const LoopResult r = run_case(f);
  ASSERT_GE(r.chosen, 0);
  EXPECT_EQ(r.chosen_model().name, "offset");
  EXPECT_NEAR(r.chosen_model().values(1), 0.2, 0.02);
  std::filesystem::remove_all(f.dir);
}

TEST(Loop, KeepsTheDeclaredModelWhenTheDataCarryNoEffect) {
  const Files f = write_case("none", 0.0, 0.0);
  const LoopResult r = run_case(f);
  EXPECT_FALSE(r.base.train_diagnosis.structured);
  EXPECT_LT(r.chosen, 0);
  EXPECT_LT(r.base.chi2_train, 1.01 * f.chi2_truth);
  std::filesystem::remove_all(f.dir);
}

TEST(Loop, BadLoopFilesNameTheKey) {
  const Files f = write_case("bad", 0.0, 0.0);
  std::ifstream in(f.loop);
  std::stringstream text;
  text << in.rdbuf();
  auto expect = [&](const std::string& from, const std::string& to, const std::string& key) {
    std::string t = text.str();
    t.replace(t.find(from), from.size(), to);
    std::ofstream(f.loop) << t;
    try {
      (void)read_loop_config(f.loop);
      ADD_FAILURE() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
    }
  };
  expect("condition, key: local_damping", "temperature, key: local_damping", "bind[0].condition");
  expect("lower: 5.0e7, upper: 1.0e9", "lower: 5.0e9, upper: 1.0e9", "parameters[0].upper");
  expect("lower: 0, upper: 2, off: 0", "lower: 0, upper: 2, off: 3", "effects[0].parameters[0].off");
  std::filesystem::remove_all(f.dir);
}

// Two conditions bound to one key add up (an axial stress sigma3 + q): the scenario each run sees
// carries local_damping = offset + sum of scale x condition, not the last binding alone.
TEST(Loop, BindingsOfOneKeyAddUp) {
  const auto dir = std::filesystem::temp_directory_path() / "ballast_loop_test_sum";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "data.csv");
    csv << "a,b,strain,stress\n";
    for (const auto& [a, b] : {std::pair{0.1, 0.2}, std::pair{0.3, 0.05}})
      for (int k = 1; k <= 5; ++k) csv << a << "," << b << "," << 0.004 * k << "," << 8.0e5 * k << "\n";
  }
  std::ofstream(dir / "loop.yaml")
      << "scenario: " << scenario_file << "\n"
      << "data: {file: data.csv, x: strain, y: stress, conditions: [a, b], sigma: {absolute: 1.0e4}}\n"
      << "bind: [{condition: a, key: local_damping, offset: 0.05}, {condition: b, key: local_damping, scale: 2}]\n"
      << "observable: {x: strain, y: stress}\n"
      << "parameters: [{key: contacts.0.emod, lower: 5.0e7, upper: 1.0e9, log: true}]\n"
      << "optimizer: {max_evaluations: 4}\n";
  const LoopConfig config = read_loop_config((dir / "loop.yaml").string());
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  std::vector<double> seen;
  const Simulate record = [&](const spec::Scenario& sc, const std::string& run_dir) {
    seen.push_back(sc.local_damping);
    return closed_form(sc, run_dir);
  };
  (void)run_loop(config, data, record, (dir / "runs").string(), {}, Reducer{});
  ASSERT_FALSE(seen.empty());
  // Curve (0.1, 0.2): 0.05 + 0.1 + 2 x 0.2 = 0.55; curve (0.3, 0.05): 0.05 + 0.3 + 0.1 = 0.45.
  // The last binding alone would give 0.4 and 0.1.
  int first = 0, second = 0;
  for (const double v : seen) {
    first += std::abs(v - 0.55) < 1e-12;
    second += std::abs(v - 0.45) < 1e-12;
  }
  EXPECT_GT(first, 0);
  EXPECT_GT(second, 0);
  EXPECT_EQ(first + second, static_cast<int>(seen.size()));
  std::filesystem::remove_all(dir);
}

// A `{condition}` in the scenario path picks one scenario file per condition value, and a tied
// key moves with its parameter (here contacts.1.friction = 1e-9 x contacts.0.emod).
TEST(Loop, ScenarioPerConditionAndTiedKeys) {
  const auto dir = std::filesystem::temp_directory_path() / "ballast_loop_test_placeholder";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ifstream in(scenario_file);
  std::stringstream text;
  text << in.rdbuf();
  for (const int k : {1, 2}) {
    std::string t = text.str();
    t.replace(t.find("local_damping: 0.7"), 18, k == 1 ? "local_damping: 0.1" : "local_damping: 0.3");
    std::ofstream(dir / ("column" + std::to_string(k) + ".yaml")) << t;
  }
  {
    std::ofstream csv(dir / "data.csv");
    csv << "kind,strain,stress\n";
    for (const int kind : {1, 2})
      for (int k = 1; k <= 5; ++k) csv << kind << "," << 0.004 * k << "," << 8.0e5 * k << "\n";
  }
  std::ofstream(dir / "loop.yaml")
      << "scenario: column{kind}.yaml\n"
      << "data: {file: data.csv, x: strain, y: stress, conditions: [kind], sigma: {absolute: 1.0e4}}\n"
      << "observable: {x: strain, y: stress}\n"
      << "parameters: [{key: contacts.0.emod, lower: 5.0e7, upper: 1.0e9, log: true,\n"
      << "              tied: [{key: contacts.1.friction, ratio: 1.0e-9}]}]\n"
      << "optimizer: {max_evaluations: 3}\n";
  const LoopConfig config = read_loop_config((dir / "loop.yaml").string());
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  std::vector<double> damping;
  int tied_ok = 0, runs = 0;
  const Simulate record = [&](const spec::Scenario& sc, const std::string& run_dir) {
    damping.push_back(sc.local_damping);
    ++runs;
    tied_ok += std::abs(sc.contacts[1].friction - 1e-9 * *sc.contacts[0].emod) < 1e-12;
    return closed_form(sc, run_dir);
  };
  (void)run_loop(config, data, record, (dir / "runs").string(), {}, Reducer{});
  ASSERT_GT(runs, 0);
  EXPECT_EQ(tied_ok, runs);
  EXPECT_NE(std::find(damping.begin(), damping.end(), 0.1), damping.end());
  EXPECT_NE(std::find(damping.begin(), damping.end(), 0.3), damping.end());
  for (const double v : damping) EXPECT_TRUE(v == 0.1 || v == 0.3) << v;

  // A placeholder that names no condition is an error at the scenario key.
  std::ofstream(dir / "bad.yaml") << "scenario: column{kinds}.yaml\n"
                                   << "data: {file: data.csv, x: strain, y: stress, conditions: [kind], sigma: {absolute: 1.0e4}}\n"
                                   << "parameters: [{key: contacts.0.emod, lower: 5.0e7, upper: 1.0e9}]\n";
  try {
    (void)read_loop_config((dir / "bad.yaml").string());
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kinds"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// `where` keeps rows matching any value of a list (5 matches 5.0), and a binding with power -1
// gives a duration of so many periods: local_damping = 0.5 / f here.
TEST(Loop, WhereListsAndPowerBindings) {
  const auto dir = std::filesystem::temp_directory_path() / "ballast_loop_test_power";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "data.csv");
    csv << "f,strain,stress\n";
    for (const double f : {2.0, 5.0, 10.0})
      for (int k = 1; k <= 5; ++k) csv << f << "," << 0.004 * k << "," << 8.0e5 * k << "\n";
  }
  std::ofstream(dir / "loop.yaml")
      << "scenario: " << scenario_file << "\n"
      << "data: {file: data.csv, x: strain, y: stress, conditions: [f], where: {f: [2, 5.0]}, sigma: {absolute: 1.0e4}}\n"
      << "bind: [{condition: f, key: local_damping, scale: 0.5, power: -1}]\n"
      << "observable: {x: strain, y: stress}\n"
      << "parameters: [{key: contacts.0.emod, lower: 5.0e7, upper: 1.0e9, log: true}]\n"
      << "optimizer: {max_evaluations: 3}\n";
  const LoopConfig config = read_loop_config((dir / "loop.yaml").string());
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  ASSERT_EQ(data.curves.size(), 2u);
  EXPECT_EQ(data.curves[0].conditions[0], 2.0);
  EXPECT_EQ(data.curves[1].conditions[0], 5.0);
  std::vector<double> seen;
  const Simulate record = [&](const spec::Scenario& sc, const std::string& run_dir) {
    seen.push_back(sc.local_damping);
    return closed_form(sc, run_dir);
  };
  (void)run_loop(config, data, record, (dir / "runs").string(), {}, Reducer{});
  ASSERT_FALSE(seen.empty());
  for (const double v : seen) EXPECT_TRUE(std::abs(v - 0.25) < 1e-12 || std::abs(v - 0.1) < 1e-12) << v;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io
