// The regression suite without the engine: the metric reductions on a hand-written time series
// (expected values worked out by hand from its rows), the tolerance rule, the suite reader's
// errors, and the driver with a stand-in runner: a missing reference, references written only
// with --update-references, pass/FAIL against them, and the refusals.

#include "io/regress.hpp"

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
  - {name: rock, density: 2500}
  - {name: steel, density: 0}
contacts:
  - {materials: [rock, steel], kn: 1.0e6, friction: 0.5}
walls:
  - {name: bottom, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: top, material: steel, type: plane, point: [0, 0, 1], normal: [0, 0, -1], area: 1.0}
stages:
  - {name: pour, steps: 10}
  - {name: push, steps: 10}
output:
  porosity_spheres:
    - {center: [0.5, 0.5, 0.5], radius: 0.2}
)";

const std::string suite_text = R"(cases:
  - name: small
    scenario: tiny.yaml
    set: ["stages.push.steps=20"]
    metrics:
      - {name: settlement_mm, column: top_dz, stage: push, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.05, absolute: 0.2}}
      - {name: peak_kpa, column: top_stress, stage: push, at: max, scale: 1.0e-3, tolerance: {relative: 0.1}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {absolute: 1}}
      - {name: porosity, file: porosity.csv, column: porosity_mean, stage: push, at: last, tolerance: {absolute: 0.01}}
  - name: other
    scenario: tiny.yaml
    metrics:
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {absolute: 1}}
references: refs.yaml
)";

// Stage `push` starts at step 200: top_dz -0.004 -> -0.011, stress 7, 10, 30, 20, 40.
const std::string series_text = R"(step,time,stage,top_dz,top_stress,bonds_broken
0,0,pour,0,0,0
100,1,pour,-0.002,5,0
200,2,pour,-0.004,7,1
200,2,push,-0.004,7,1
300,3,push,-0.005,10,2
400,4,push,-0.007,30,2
500,5,push,-0.010,20,4
600,6,push,-0.011,40,5
)";

const std::string porosity_text = "stage,step,time,porosity_0,porosity_mean\npour,200,2,0.45,0.45\npush,600,6,0.41,0.41\n";

class Regress : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ballast_regress_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.yaml") << scenario_text;
    std::ofstream(dir_ / "timeseries.csv") << series_text;
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::string suite_file() const { return (dir_ / "suite.yaml").string(); }
  [[nodiscard]] RegressSuite suite() const { return parse_regress_suite(suite_text, suite_file()); }
  [[nodiscard]] std::string refs_file() const { return (dir_ / "refs.yaml").string(); }

  /// A stand-in run: the hand-written files, every stress times `stress_factor`.
  [[nodiscard]] RegressRunner runner(double stress_factor) {
    return [this, stress_factor](const spec::Scenario& sc, const std::string& run_dir) {
      ++runs_;
      EXPECT_EQ(sc.name, "tiny");
      fs::create_directories(run_dir);
      std::ofstream out(fs::path(run_dir) / "timeseries.csv");
      std::istringstream in(series_text);
      std::string line;
      std::getline(in, line);
      out << line << "\n";
      while (std::getline(in, line)) {
        const auto last = line.rfind(',');
        const auto before = line.rfind(',', last - 1);
        const double stress = std::stod(line.substr(before + 1, last - before - 1)) * stress_factor;
        out << line.substr(0, before + 1) << stress << line.substr(last) << "\n";
      }
      std::ofstream(fs::path(run_dir) / "porosity.csv") << porosity_text;
      return true;
    };
  }
  [[nodiscard]] RegressSettings settings(const std::string& out) const {
    RegressSettings s;
    s.output = (dir_ / out).string();
    s.quiet = true;
    return s;
  }
  std::string suite_error(const std::string& from, const std::string& to) const {
    std::string text = suite_text;
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    try {
      parse_regress_suite(text, suite_file());
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), suite_file()) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return {};
  }

  fs::path dir_;
  int runs_ = 0;
};

RegressMetric metric(const std::string& column, const std::string& stage, Reduction at) {
  RegressMetric m;
  m.column = column;
  m.stage = stage;
  m.at = at;
  return m;
}

TEST_F(Regress, ReductionsOverAStagesRows) {
  const CsvTable t = read_csv((dir_ / "timeseries.csv").string());
  ASSERT_EQ(t.rows.size(), 8u);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::first)), 7.0);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::last)), 40.0);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::max)), 40.0);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::min)), 7.0);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::mean)), 107.0 / 5.0);
  // Five rows: the last half is rows 2, 3, 4 (30, 20, 40).
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "push", Reduction::mean_last_half)), 30.0);
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "pour", Reduction::mean)), 4.0);
  // No stage: every row.
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("bonds_broken", "", Reduction::last)), 5.0);
  // Eight rows: the last half is rows 4 to 7 (10, 30, 20, 40).
  EXPECT_DOUBLE_EQ(extract_metric(t, metric("top_stress", "", Reduction::mean_last_half)), 100.0 / 4.0);
  RegressMetric settle = metric("top_dz", "push", Reduction::last);
  settle.minus_stage_start = true;
  settle.scale = -1000.0;
  EXPECT_NEAR(extract_metric(t, settle), 7.0, 1e-12);  // (-0.011 - -0.004) x -1000
  settle.at = Reduction::min;
  EXPECT_NEAR(extract_metric(t, settle), 7.0, 1e-12);
  settle.at = Reduction::max;
  EXPECT_NEAR(extract_metric(t, settle), 0.0, 1e-12);
  EXPECT_THROW(extract_metric(t, metric("top_dzz", "push", Reduction::last)), std::runtime_error);
  EXPECT_THROW(extract_metric(t, metric("top_dz", "cyclic", Reduction::last)), std::runtime_error);
  EXPECT_THROW(read_csv((dir_ / "none.csv").string()), InputError);
}

TEST_F(Regress, ToleranceIsTheLargerOfAbsoluteAndRelative) {
  const Tolerance t{0.05, 0.2};
  EXPECT_DOUBLE_EQ(t.allowed(10.0), 0.5);
  EXPECT_DOUBLE_EQ(t.allowed(-10.0), 0.5);
  EXPECT_DOUBLE_EQ(t.allowed(1.0), 0.2);
  EXPECT_TRUE(t.passes(10.5, 10.0));
  EXPECT_TRUE(t.passes(9.5, 10.0));
  EXPECT_FALSE(t.passes(10.51, 10.0));
  EXPECT_TRUE(t.passes(1.2, 1.0));
  EXPECT_FALSE(t.passes(1.21, 1.0));
  EXPECT_FALSE(t.passes(std::nan(""), 1.0));
  EXPECT_FALSE(t.passes(1.0, std::nan("")));
  const Tolerance exact{0.0, 0.0};
  EXPECT_TRUE(exact.passes(3.0, 3.0));
  EXPECT_FALSE(exact.passes(3.0 + 1e-15, 3.0));
}

TEST_F(Regress, ParsesTheSuite) {
  const RegressSuite s = suite();
  EXPECT_EQ(s.references_file, (dir_ / "refs.yaml").lexically_normal().string());
  ASSERT_EQ(s.cases.size(), 2u);
  const RegressCase& c = s.cases[0];
  EXPECT_EQ(c.scenario_file, (dir_ / "tiny.yaml").lexically_normal().string());
  ASSERT_EQ(c.overrides.size(), 1u);
  ASSERT_EQ(c.metrics.size(), 4u);
  EXPECT_TRUE(c.metrics[0].minus_stage_start);
  EXPECT_DOUBLE_EQ(c.metrics[0].scale, -1000.0);
  EXPECT_EQ(c.metrics[1].at, Reduction::max);
  EXPECT_EQ(c.metrics[2].stage, "");
  EXPECT_EQ(c.metrics[3].file, "porosity.csv");
  EXPECT_DOUBLE_EQ(c.metrics[0].tolerance.relative, 0.05);
  EXPECT_DOUBLE_EQ(c.metrics[0].tolerance.absolute, 0.2);
  EXPECT_EQ(c.metrics[1].line, 8);
  // The overrides enter the scenario hash.
  EXPECT_NE(s.cases[0].scenario_hash, s.cases[1].scenario_hash);
}

TEST_F(Regress, BadSuitesNameKeyAndLine) {
  std::string msg = suite_error("column: top_dz,", "column: top_dzz,");
  EXPECT_NE(msg.find(":6:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cases[0].metrics[0].column"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'top_dz'"), std::string::npos) << msg;
  msg = suite_error("stage: push, at: max", "stage: pussh, at: max");
  EXPECT_NE(msg.find("cases[0].metrics[1].stage"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'push'"), std::string::npos) << msg;
  msg = suite_error("at: max", "at: peak");
  EXPECT_NE(msg.find("cases[0].metrics[1].at"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mean_last_half"), std::string::npos) << msg;
  msg = suite_error("tolerance: {relative: 0.1}", "tolerance: {}");
  EXPECT_NE(msg.find("cases[0].metrics[1]"), std::string::npos) << msg;
  msg = suite_error("stages.push.steps=20", "stages.shove.steps=20");
  EXPECT_NE(msg.find("cases[0].set[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":4:"), std::string::npos) << msg;
  msg = suite_error("scenario: tiny.yaml\n    set", "scenario: none.yaml\n    set");
  EXPECT_NE(msg.find("cases[0].scenario"), std::string::npos) << msg;
  msg = suite_error("name: other", "name: small");
  EXPECT_NE(msg.find("duplicate case"), std::string::npos) << msg;
  msg = suite_error("column: porosity_mean", "column: porosity_3");
  EXPECT_NE(msg.find("cases[0].metrics[3].column"), std::string::npos) << msg;
  msg = suite_error("references: refs.yaml", "refs: refs.yaml");
  EXPECT_NE(msg.find("refs"), std::string::npos) << msg;
}

TEST_F(Regress, GeocellMetricsNeedAGeocellMaterial) {
  // The tiny scenario has no material named geocell*, so its run writes no geocell.csv.
  std::string msg = suite_error("file: porosity.csv, column: porosity_mean", "file: geocell.csv, column: mean_tensile_strain");
  EXPECT_NE(msg.find("cases[0].metrics[3].file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("geocell*"), std::string::npos) << msg;

  // With one, the metric reads geocell.csv's rows of a stage like those of porosity.csv.
  std::string cell = scenario_text;
  for (auto at = cell.find("rock"); at != std::string::npos; at = cell.find("rock", at)) cell.replace(at, 4, "geocell_hdpe");
  std::ofstream(dir_ / "cell.yaml") << cell;
  const std::string geocell_suite = R"(cases:
  - name: cell
    scenario: cell.yaml
    metrics:
      - {name: strain, file: geocell.csv, column: mean_tensile_strain, stage: push, at: last, scale: 100.0,
         tolerance: {absolute: 0.05}}
references: refs.yaml
)";
  const RegressSuite suite = parse_regress_suite(geocell_suite, suite_file());
  ASSERT_EQ(suite.cases.at(0).metrics.size(), 1u);
  const RegressMetric& m = suite.cases[0].metrics[0];
  EXPECT_EQ(m.definition(), "geocell.csv mean_tensile_strain stage push at last scale 100");
  std::ofstream(dir_ / "geocell.csv") << "stage,step,time,spheres,bonds_intact,bonds_broken,in_tension,mean_tensile_strain,mean_strain,max_strain\n"
                                         "pour,10,1,5,4,0,2,0.001,0.0002,0.003\npush,20,2,5,3,1,3,0.0045,0.004,0.008\n";
  EXPECT_DOUBLE_EQ(extract_metric(read_csv((dir_ / "geocell.csv").string()), m), 0.45);
  try {
    std::string typo = geocell_suite;
    typo.replace(typo.find("mean_tensile_strain"), 19, "mean_tensil_strain");
    parse_regress_suite(typo, suite_file());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'mean_tensile_strain'"), std::string::npos) << e.what();
  }
}

TEST_F(Regress, MissingReferenceSaysHowToMakeIt) {
  const Reducer world;
  try {
    run_regress(suite(), settings("out"), world, runner(1.0));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), refs_file());
    EXPECT_NE(std::string(e.what()).find("--update-references"), std::string::npos) << e.what();
  }
  EXPECT_EQ(runs_, 0);  // checked before anything runs
  EXPECT_FALSE(fs::exists(refs_file()));

  // A references file without one of the metrics.
  RegressSettings update = settings("make");
  update.update_references = true;
  update.only = {"other"};
  EXPECT_TRUE(run_regress(suite(), update, world, runner(1.0)).references_written);
  try {
    run_regress(suite(), settings("out2"), world, runner(1.0));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("case 'small'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--update-references"), std::string::npos) << e.what();
  }
  // --only the case that has references: it runs and passes.
  RegressSettings other = settings("out3");
  other.only = {"other"};
  EXPECT_TRUE(run_regress(suite(), other, world, runner(1.0)).all_pass());
  other.only = {"nosuch"};
  EXPECT_THROW(run_regress(suite(), other, world, runner(1.0)), InputError);
}

TEST_F(Regress, ReferencesAreWrittenOnlyOnRequestAndCompared) {
  const Reducer world;
  RegressSettings update = settings("make");
  update.update_references = true;
  const RegressOutcome made = run_regress(suite(), update, world, runner(1.0));
  EXPECT_TRUE(made.references_written);
  EXPECT_EQ(runs_, 2);
  const References refs = parse_references(
      [&] {
        std::ifstream in(refs_file());
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
      }(),
      refs_file());
  ASSERT_NE(refs.find("small"), nullptr);
  EXPECT_EQ(refs.find("small")->ranks, 1);
  EXPECT_FALSE(refs.find("small")->date.empty());
  ASSERT_NE(refs.find("small")->find("peak_kpa"), nullptr);
  EXPECT_DOUBLE_EQ(refs.find("small")->find("peak_kpa")->value, 0.04);
  EXPECT_DOUBLE_EQ(refs.find("small")->find("porosity")->value, 0.41);

  // The same run passes and writes its table; the references file is not touched.
  const fs::file_time_type written = fs::last_write_time(refs_file());
  const RegressOutcome same = run_regress(suite(), settings("same"), world, runner(1.0));
  EXPECT_TRUE(same.all_pass());
  EXPECT_FALSE(same.references_written);
  EXPECT_TRUE(fs::exists(dir_ / "same" / "regress.md"));
  EXPECT_TRUE(fs::exists(dir_ / "same" / "regress.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "same" / "small" / "timeseries.csv"));

  // Stresses 9 % higher pass (tolerance 10 %), 11 % higher fail; the references stay as they were.
  EXPECT_TRUE(run_regress(suite(), settings("up9"), world, runner(1.09)).all_pass());
  const RegressOutcome up = run_regress(suite(), settings("up11"), world, runner(1.11));
  EXPECT_FALSE(up.all_pass());
  int failed = 0;
  for (const auto& m : up.metrics) {
    if (m.pass) continue;
    ++failed;
    EXPECT_EQ(m.metric, "peak_kpa");
    ASSERT_TRUE(m.reference.has_value());
    EXPECT_NEAR(m.value, 0.0444, 1e-12);
  }
  EXPECT_EQ(failed, 1);
  EXPECT_EQ(fs::last_write_time(refs_file()), written);
  std::ifstream csv(dir_ / "up11" / "regress.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find("small,peak_kpa,"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find(",FAIL"), std::string::npos) << text.str();
  const std::string table = format_outcome_table(up.metrics);
  EXPECT_NE(table.find("FAIL"), std::string::npos) << table;

  // Updating one case keeps the other's stored values.
  RegressSettings only = settings("make_small");
  only.update_references = true;
  only.only = {"small"};
  run_regress(suite(), only, world, runner(2.0));
  std::ifstream in(refs_file());
  std::stringstream s;
  s << in.rdbuf();
  const References after = parse_references(s.str(), refs_file());
  EXPECT_DOUBLE_EQ(after.find("small")->find("peak_kpa")->value, 0.08);
  ASSERT_NE(after.find("other"), nullptr);
  EXPECT_DOUBLE_EQ(after.find("other")->find("bonds_broken")->value, 5.0);
}

// A case with seeds runs once per seed, each into its own folder with `seed` overridden, and
// compares the mean of the runs. The stand-in scales the stresses by the seed (1, 2, 6): the
// mean peak is (1 + 2 + 6) / 3 = 3 times one run's 40 kPa.
TEST_F(Regress, SeedsRunOnceEachAndCompareTheirMean) {
  const std::string seeded = [] {
    std::string text = suite_text;
    text.replace(text.find("    set: [\"stages.push.steps=20\"]\n"), 0, "    seeds: [1, 2, 6]\n");
    return text;
  }();
  const RegressSuite suite = parse_regress_suite(seeded, suite_file());
  ASSERT_EQ(suite.cases[0].seeds, (std::vector<std::int64_t>{1, 2, 6}));
  EXPECT_NE(suite.cases[0].scenario_hash, this->suite().cases[0].scenario_hash);
  std::vector<std::int64_t> seen;
  const RegressRunner base = runner(1.0);
  const RegressRunner by_seed = [&](const spec::Scenario& sc, const std::string& run_dir) {
    if (run_dir.find("small") == std::string::npos) return base(sc, run_dir);
    seen.push_back(static_cast<std::int64_t>(sc.seed));
    EXPECT_EQ(fs::path(run_dir).filename().string(), "seed_" + std::to_string(sc.seed));
    return runner(static_cast<double>(sc.seed))(sc, run_dir);
  };
  RegressSettings update = settings("make");
  update.update_references = true;
  update.only = {"small"};
  const RegressOutcome made = run_regress(suite, update, Reducer{}, by_seed);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{1, 2, 6}));
  const MetricOutcome* peak = nullptr;
  for (const auto& m : made.metrics)
    if (m.metric == "peak_kpa") peak = &m;
  ASSERT_NE(peak, nullptr);
  EXPECT_NEAR(peak->value, 0.12, 1e-15);
  ASSERT_EQ(peak->seed_values.size(), 3u);
  EXPECT_NEAR(peak->seed_values[2], 0.24, 1e-15);
  std::ifstream md(dir_ / "make" / "regress.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("mean over seeds 1 2 6"), std::string::npos) << text.str();
}

TEST_F(Regress, RepeatedSeedIsAnError) {
  const std::string what = suite_error("    set: [\"stages.push.steps=20\"]\n",
                                       "    set: [\"stages.push.steps=20\"]\n    seeds: [4, 4]\n");
  EXPECT_NE(what.find("cases[0].seeds[1]"), std::string::npos) << what;
  EXPECT_NE(what.find("listed twice"), std::string::npos) << what;
}

TEST_F(Regress, RefusesToOverwriteWithoutTheFlags) {
  const Reducer world;
  RegressSettings update = settings("make");
  update.update_references = true;
  run_regress(suite(), update, world, runner(1.0));
  const int runs = runs_;
  // The output directory holds a run: refused before anything runs, unless --overwrite.
  EXPECT_THROW(run_regress(suite(), update, world, runner(1.0)), std::runtime_error);
  EXPECT_EQ(runs_, runs);
  update.overwrite = true;
  EXPECT_TRUE(run_regress(suite(), update, world, runner(1.0)).references_written);

  // A changed metric definition makes its stored value stale: an error, not a silent compare.
  std::string text = suite_text;
  text.replace(text.find("scale: 1.0e-3"), 13, "scale: 1.0e+3");
  try {
    run_regress(parse_regress_suite(text, suite_file()), settings("stale"), world, runner(1.0));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("peak_kpa"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--update-references"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ballast::io
