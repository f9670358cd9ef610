// `ballast loop` on data the engine itself made with an effect switched on and noise added, the
// effect left undeclared: a column of two spheres between platens loaded with Hertz-Mindlin
// contacts, fitted by the declared linear model. The loop must find the residual structured,
// rank Hertz-Mindlin above the competing effect (contact adhesion, a constant offset), choose it,
// and bring the misfit down to the noise; the same data made with the linear law must leave the
// declared model in place.

#include "io/loop.hpp"
#include "io/scenario_yaml.hpp"
#include "tests/io/serial_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace ballast::io {
namespace {

const std::string column = std::string(BALLAST_SOURCE_DIR) + "/tests/io/data/column.yaml";

using test::run_serial;

// Engine-made data: stress at 16 strains of the column with the given overrides, plus noise of
// 1 % of the largest stress. Returns the noise level.
double write_data(const std::filesystem::path& file, const std::vector<std::string>& truth) {
  const SimulatedRun run = run_serial(load_scenario(column, truth), "");
  double top = 0.0;
  for (const auto& p : run.curve) top = std::max(top, p.stress);
  const double sigma = 0.01 * top;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, sigma);
  std::ofstream csv(file);
  csv << "strain,stress\n";
  const double e_max = run.curve.back().strain;
  std::size_t k = 0;
  for (int i = 1; i <= 16; ++i) {
    const double eps = e_max * i / 16.5;
    while (k + 1 < run.curve.size() && run.curve[k + 1].strain < eps) ++k;
    const auto& a = run.curve[k];
    const auto& b = run.curve[std::min(k + 1, run.curve.size() - 1)];
    const double f = b.strain > a.strain ? (eps - a.strain) / (b.strain - a.strain) : 0.0;
    csv << eps << "," << a.stress + f * (b.stress - a.stress) + g(rng) << "\n";
  }
  return sigma;
}

LoopResult run_case(const std::string& name, const std::vector<std::string>& truth) {
  const auto dir = std::filesystem::temp_directory_path() / ("ballast_loop_dem_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const double sigma = write_data(dir / "data.csv", truth);
  const auto loop = dir / "loop.yaml";
  std::ofstream(loop) << "scenario: " << column << "\n"
                      << "data: {file: data.csv, x: strain, y: stress, sigma: {absolute: " << sigma << "}}\n"
                      << "parameters:\n"
                      << "  - {key: contacts.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
                      << "  - {key: contacts.1.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
                      << "effects:\n"
                      << "  - name: hertz_mindlin\n"
                      << "    signature: stiffening with strain\n"
                      << "    set: [contacts.0.model=hertz_mindlin, contacts.1.model=hertz_mindlin,\n"
                      << "          contacts.0.poisson=0.25, contacts.1.poisson=0.25, \"contacts.1.youngs_modulus=[1.0e9, rigid]\"]\n"
                      << "    parameters: [{key: contacts.0.youngs_modulus, lower: 1.0e8, upper: 1.0e11, log: true}]\n"
                      << "  - name: adhesion\n"
                      << "    signature: constant offset\n"
                      << "    parameters: [{key: contacts.1.adhesion, lower: 0, upper: 0.5, off: 0}]\n"
                      << "optimizer: {max_evaluations: 30}\n";
  const LoopConfig config = read_loop_config(loop.string());
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  LoopResult r = run_loop(config, data, run_serial, (dir / "runs").string(), {}, Reducer{});
  write_loop_report(dir.string(), config, r);
  return r;
}

TEST(LoopOnEngineData, NamesUndeclaredHertzContacts) {
  const LoopResult r = run_case("hertz", {"contacts.0.model=hertz_mindlin", "contacts.1.model=hertz_mindlin",
                                          "contacts.0.youngs_modulus=2.0e9", "contacts.0.poisson=0.25",
                                          "contacts.1.youngs_modulus=[2.0e9, rigid]", "contacts.1.poisson=0.25"});
  EXPECT_TRUE(r.base.train_diagnosis.structured);
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_EQ(r.ranking[0].name, "hertz_mindlin");
  ASSERT_GE(r.chosen, 0);
  const LoopModel& m = r.chosen_model();
  EXPECT_EQ(m.name, "hertz_mindlin");
  // At the noise: 16 points, chi2 within the 99 % band of a chi-square with ~13 dof.
  EXPECT_LT(m.chi2_train, 30.0);
  EXPECT_LT(m.chi2_train, 0.1 * r.base.chi2_train);
  EXPECT_FALSE(m.train_diagnosis.structured);
}

TEST(LoopOnEngineData, KeepsTheLinearModelOnLinearData) {
  const LoopResult r = run_case("linear", {"contacts.0.emod=2.0e8", "contacts.1.emod=1.5e8"});
  EXPECT_LT(r.chosen, 0);
  EXPECT_LT(r.base.chi2_train, 30.0);
}

}  // namespace
}  // namespace ballast::io
