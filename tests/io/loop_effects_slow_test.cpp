// `ballast loop` on engine-made data, one test per implemented effect of the library
// (engine/effects/README.md) besides Hertz-Mindlin (tests/io/loop_dem_slow_test.cpp): a tiny
// specimen whose measured curve depends on the effect, data made with the effect on plus 1 %
// noise, the effect left undeclared among competing candidates. The loop must rank it first,
// choose it and bring chi2 to the noise, while the declared model's chi2 is well above it.

#include "io/loop.hpp"
#include "io/scenario_yaml.hpp"
#include "tests/io/serial_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

namespace ballast::io {
namespace {

const std::string data_dir = std::string(BALLAST_SOURCE_DIR) + "/tests/io/data/";

using test::run_serial;

/// One measured curve: its condition values (CSV columns) and the overrides they stand for.
struct DataCurve {
  std::vector<double> conditions;
  std::vector<std::string> overrides;
};

/// The stress at `points` evenly spaced strains of a simulated curve (linear interpolation).
std::vector<std::pair<double, double>> sample(const std::vector<CurvePoint>& curve, int points) {
  std::vector<std::pair<double, double>> out;
  const double e_max = curve.back().strain;
  std::size_t k = 0;
  for (int i = 1; i <= points; ++i) {
    const double eps = e_max * i / (points + 0.5);
    while (k + 1 < curve.size() && curve[k + 1].strain < eps) ++k;
    const auto& a = curve[k];
    const auto& b = curve[std::min(k + 1, curve.size() - 1)];
    const double f = b.strain > a.strain ? (eps - a.strain) / (b.strain - a.strain) : 0.0;
    out.emplace_back(eps, a.stress + f * (b.stress - a.stress));
  }
  return out;
}

/// Engine-made data: 16 points per curve of `scenario` with the truth overrides, plus Gaussian
/// noise of 1 % of the largest stress of all curves. Returns the noise level.
double write_data(const std::filesystem::path& file, const std::string& scenario,
                  const std::vector<std::string>& condition_names, const std::vector<DataCurve>& curves,
                  const std::vector<std::string>& truth) {
  std::vector<std::vector<std::pair<double, double>>> clean;
  double top = 0.0;
  for (const auto& c : curves) {
    std::vector<std::string> ov = truth;
    ov.insert(ov.end(), c.overrides.begin(), c.overrides.end());
    const SimulatedRun run = run_serial(load_scenario(scenario, ov), "");
    EXPECT_TRUE(run.ok);
    clean.push_back(sample(run.curve, 16));
    for (const auto& [x, y] : clean.back()) top = std::max(top, std::abs(y));
  }
  const double sigma = 0.01 * top;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, sigma);
  std::ofstream csv(file);
  for (const auto& name : condition_names) csv << name << ",";
  csv << "strain,stress\n";
  csv.precision(10);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    for (const auto& [x, y] : clean[c]) {
      for (double v : curves[c].conditions) csv << v << ",";
      csv << x << "," << y + g(rng) << "\n";
    }
  }
  return sigma;
}

/// Writes the data and LOOP.yaml (the declared part plus `rest`: effects, bindings, ...) and
/// runs the loop serially.
LoopResult run_case(const std::string& name, const std::string& scenario,
                    const std::vector<std::string>& condition_names, const std::vector<DataCurve>& curves,
                    const std::vector<std::string>& truth, const std::string& rest) {
  const auto dir = std::filesystem::temp_directory_path() / ("ballast_loop_effects_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const double sigma = write_data(dir / "data.csv", scenario, condition_names, curves, truth);
  std::string conditions;
  for (const auto& c : condition_names) conditions += (conditions.empty() ? "" : ", ") + c;
  const auto loop = dir / "loop.yaml";
  std::ofstream(loop) << "scenario: " << scenario << "\n"
                      << "data: {file: data.csv, x: strain, y: stress, conditions: [" << conditions
                      << "], sigma: {absolute: " << sigma << "}}\n"
                      << rest << "optimizer: {max_evaluations: 30}\n";
  const LoopConfig config = read_loop_config(loop.string());
  const MeasuredData data = select_curves(read_csv(config.data), config.selection);
  LoopResult r = run_loop(config, data, run_serial, (dir / "runs").string(), {}, Reducer{});
  write_loop_report(dir.string(), config, r);
  return r;
}

/// Prints the numbers the report quotes and checks the effect was found and fitted to the noise.
void expect_found(const LoopResult& r, const std::string& effect) {
  for (const auto& s : r.ranking)
    std::printf("  rank %s chi2_removed %.4g match %.3f bic_gain %.4g\n", s.name.c_str(), s.chi2_removed, s.match,
                s.bic_gain);
  for (const auto& m : r.candidates)
    std::printf("  model %s chi2 %.4g (n %d)\n", m.name.c_str(), m.chi2_train, m.n_train);
  std::printf("  base chi2 %.4g (n %d), simulations %d\n", r.base.chi2_train, r.base.n_train, r.simulations);
  if (r.chosen >= 0)
    for (std::size_t j = 0; j < r.chosen_model().parameters.size(); ++j)
      std::printf("  fitted %s = %.4g +- %.2g\n", r.chosen_model().parameters[j].key.c_str(),
                  r.chosen_model().values(static_cast<Eigen::Index>(j)),
                  r.chosen_model().standard_error.size() > static_cast<Eigen::Index>(j)
                      ? r.chosen_model().standard_error(static_cast<Eigen::Index>(j))
                      : 0.0);
  EXPECT_TRUE(r.base.train_diagnosis.structured);
  ASSERT_FALSE(r.ranking.empty());
  EXPECT_EQ(r.ranking[0].name, effect);
  ASSERT_GE(r.chosen, 0);
  const LoopModel& m = r.chosen_model();
  EXPECT_EQ(m.name, effect);
  // At the noise: chi2 within the 99 % band of a chi-square with n - k dof; the base far above.
  const double dof = m.n_train - static_cast<double>(m.parameters.size());
  EXPECT_LT(m.chi2_train, dof + 2.6 * std::sqrt(2.0 * dof));
  EXPECT_GT(r.base.chi2_train, 3.0 * dof);
  EXPECT_FALSE(m.train_diagnosis.structured);
}

/// Checks the chosen model's value of `key` is within three of its standard errors and within
/// `tolerance` (relative) of the truth.
void expect_fitted(const LoopResult& r, const std::string& key, double truth, double tolerance) {
  ASSERT_GE(r.chosen, 0);
  const LoopModel& m = r.chosen_model();
  for (std::size_t j = 0; j < m.parameters.size(); ++j)
    if (m.parameters[j].key == key) {
      const auto i = static_cast<Eigen::Index>(j);
      EXPECT_NEAR(m.values(i) / truth, 1.0, tolerance) << key;
      ASSERT_GT(m.standard_error.size(), i);
      EXPECT_LT(std::abs(m.values(i) - truth), 3.0 * m.standard_error(i)) << key;
      return;
    }
  ADD_FAILURE() << key << " is not a parameter of the chosen model";
}

// The bonded pair pulled at two rates over the same strain (the duration bound with the rate).
const std::vector<std::string> rate_conditions = {"rate", "duration"};
const std::vector<DataCurve> rate_curves = {
    {{0.08, 2.5e-4}, {"stages.pull.group_motion.high.velocity.2=0.08", "stages.pull.duration=2.5e-4"}},
    {{0.32, 6.25e-5}, {"stages.pull.group_motion.high.velocity.2=0.32", "stages.pull.duration=6.25e-5"}}};
const std::string rate_loop =
    "bind:\n"
    "  - {condition: rate, key: stages.pull.group_motion.high.velocity.2}\n"
    "  - {condition: duration, key: stages.pull.duration}\n"
    "parameters:\n"
    "  - {key: bonds.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
    "effects:\n"
    "  - name: viscous_bond\n"
    "    signature: stiffer at the higher rate, an offset proportional to the rate\n"
    "    parameters: [{key: bonds.0.damping_normal, lower: 0, upper: 0.9, off: 0}]\n"
    "  - name: bond_stress_corrosion\n"
    "    signature: softer at the lower rate (longer under stress), softening with strain\n"
    "    parameters: [{key: bonds.0.psc_rate, lower: 0, upper: 1.0, off: 0}]\n"
    "  - name: adhesion\n"
    "    signature: constant offset\n"
    "    parameters: [{key: contacts.0.adhesion, lower: 0, upper: 0.5, off: 0}]\n";

TEST(LoopEffects, NamesUndeclaredViscousBond) {
  const LoopResult r = run_case("viscous", data_dir + "bonded_pair.yaml", rate_conditions, rate_curves,
                                {"bonds.0.emod=2.0e8", "bonds.0.damping_normal=0.5"}, rate_loop);
  expect_found(r, "viscous_bond");
}

TEST(LoopEffects, NamesUndeclaredBondStressCorrosion) {
  const LoopResult r = run_case("psc", data_dir + "bonded_pair.yaml", rate_conditions, rate_curves,
                                {"bonds.0.emod=2.0e8", "bonds.0.psc_rate=0.3"}, rate_loop);
  expect_found(r, "bond_stress_corrosion");
}

// The bonded pair pulled at the same two rates past the yield of an elasto-plastic bond: the
// kink is the same at both rates, where a dashpot adds an offset growing with the rate and
// stress corrosion softens more at the slower rate. Yield 0 switches the bond law off; the
// hardening ratio only acts once the bond yields, so its own signature column is empty.
const std::string plastic_loop =
    "bind:\n"
    "  - {condition: rate, key: stages.pull.group_motion.high.velocity.2}\n"
    "  - {condition: duration, key: stages.pull.duration}\n"
    "parameters:\n"
    "  - {key: bonds.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
    "effects:\n"
    "  - name: nonlinear_bond\n"
    "    signature: a kink to a lower slope at the same stress at every rate\n"
    "    parameters: [{key: bonds.0.yield_stress, lower: 0, upper: 4.0e6, off: 0},\n"
    "                 {key: bonds.0.hardening_ratio, lower: 0, upper: 1, off: 0}]\n"
    "  - name: bond_stress_corrosion\n"
    "    signature: softer at the lower rate (longer under stress), softening with strain\n"
    "    parameters: [{key: bonds.0.psc_rate, lower: 0, upper: 1.0, off: 0}]\n"
    "  - name: viscous_bond\n"
    "    signature: stiffer at the higher rate, an offset proportional to the rate\n"
    "    parameters: [{key: bonds.0.damping_normal, lower: 0, upper: 0.9, off: 0}]\n";

TEST(LoopEffects, NamesUndeclaredNonlinearBond) {
  const LoopResult r = run_case("plastic", data_dir + "bonded_pair.yaml", rate_conditions, rate_curves,
                                {"bonds.0.emod=2.0e8", "bonds.0.yield_stress=8.0e5", "bonds.0.hardening_ratio=0.3"},
                                plastic_loop);
  expect_found(r, "nonlinear_bond");
  expect_fitted(r, "bonds.0.yield_stress", 8.0e5, 0.1);
  expect_fitted(r, "bonds.0.hardening_ratio", 0.3, 0.15);
}

// The bonded pair pushed together by 30 um from touching and from a 10 um gap: initially open
// cracks soften the bond at small compressive strain and close by a few eps_c, so both curves
// are concave up from the start, where a Hertz contact stiffens only from touching (halfway
// along the gapped curve). crack_density 0 switches the law off; closure_strain's 'off' is only
// the reference value crack_density's signature is taken at (the geometric mean of its range).
TEST(LoopEffects, NamesUndeclaredCrackClosure) {
  const std::vector<DataCurve> curves = {{{0.0}, {"particles.0.spheres.1.position.2=0.003"}},
                                         {{1.0e-5}, {"particles.0.spheres.1.position.2=0.00301"}}};
  const LoopResult r = run_case(
      "crack", data_dir + "bonded_pair_compression.yaml", {"gap"}, curves,
      {"bonds.0.emod=2.0e8", "bonds.0.crack_density=0.6", "bonds.0.closure_strain=2.0e-3"},
      "bind: [{condition: gap, key: particles.0.spheres.1.position.2, offset: 0.003}]\n"
      "parameters:\n"
      "  - {key: bonds.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
      "effects:\n"
      "  - name: crack_closure\n"
      "    signature: softer at small bond strain, the slope rising to a limit\n"
      "    parameters: [{key: bonds.0.crack_density, lower: 0, upper: 0.9, off: 0},\n"
      "                 {key: bonds.0.closure_strain, lower: 1.0e-4, upper: 1.0e-2, off: 1.0e-3, log: true}]\n"
      "  - name: hertz_mindlin\n"
      "    signature: stiffening with overlap\n"
      "    set: [contacts.0.model=hertz_mindlin, contacts.0.poisson=0.25]\n"
      "    parameters: [{key: contacts.0.youngs_modulus, lower: 1.0e8, upper: 1.0e11, log: true}]\n"
      "  - name: nonlinear_bond\n"
      "    signature: a kink to a lower slope\n"
      "    parameters: [{key: bonds.0.yield_stress, lower: 0, upper: 4.0e6, off: 0},\n"
      "                 {key: bonds.0.hardening_ratio, lower: 0, upper: 1, off: 0}]\n");
  expect_found(r, "crack_closure");
  expect_fitted(r, "bonds.0.crack_density", 0.6, 0.2);
  expect_fitted(r, "bonds.0.closure_strain", 2.0e-3, 0.5);
}

// The leaning column and the same two spheres stacked straight, rotation held: the straight one
// fixes the contact stiffness, the leaning one stands on friction, and a friction loss softens it
// (partial slip) where a stiffer or softer contact would change both alike.
const std::vector<std::string> column_conditions = {"upper_x", "upper_z", "top_z"};
DataCurve column_curve(double x, double z, double top) {
  return {{x, z, top},
          {"particles.0.spheres.1.position.0=" + std::to_string(x),
           "particles.0.spheres.1.position.2=" + std::to_string(z), "walls.top.point.2=" + std::to_string(top)}};
}
const std::vector<DataCurve> column_curves = {column_curve(0.001, 0.0027320508, 0.0037320508),
                                              column_curve(0.0, 0.003, 0.004)};
const std::string held = "stages.squeeze.rotation_fixed=true";
const std::string column_loop =
    "set: [" + held + "]\n"
    "bind:\n"
    "  - {condition: upper_x, key: particles.0.spheres.1.position.0}\n"
    "  - {condition: upper_z, key: particles.0.spheres.1.position.2}\n"
    "  - {condition: top_z, key: walls.top.point.2}\n"
    "parameters:\n"
    "  - {key: contacts.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
    "effects:\n"
    "  - name: fouling\n"
    "    signature: softer where contacts are close to sliding\n"
    "    parameters: [{key: contacts.0.fouling_friction_loss, lower: 0, upper: 0.9, off: 0}]\n"
    "  - name: rolling_resistance\n"
    "    signature: stiffer where the spheres roll\n"
    "    parameters: [{key: contacts.0.rolling_friction, lower: 0, upper: 0.5, off: 0}]\n"
    "  - name: adhesion\n"
    "    signature: constant offset\n"
    "    parameters: [{key: contacts.0.adhesion, lower: 0, upper: 0.5, off: 0}]\n";

TEST(LoopEffects, NamesUndeclaredFoulingFrictionLoss) {
  const LoopResult r = run_case("fouling", data_dir + "leaning_column.yaml", column_conditions, column_curves,
                                {held, "contacts.0.emod=2.0e8", "contacts.0.fouling_friction_loss=0.4"},
                                column_loop);
  expect_found(r, "fouling");
}

// A sphere pushed along a plane (one curve): rolling freely it needs no push, with rolling
// resistance the push is mu_r times its weight; adhesion or a friction loss at the plane change
// nothing while it rolls.
TEST(LoopEffects, NamesUndeclaredRollingResistance) {
  const LoopResult r = run_case("rolling", data_dir + "rolling_sphere.yaml", {}, {{{}, {}}},
                                {"contacts.0.emod=2.0e8", "contacts.0.rolling_friction=0.1"},
                                "parameters:\n"
                                "  - {key: contacts.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
                                "effects:\n"
                                "  - name: rolling_resistance\n"
                                "    signature: a steady push where the sphere rolls\n"
                                "    parameters: [{key: contacts.0.rolling_friction, lower: 0, upper: 0.5, off: 0}]\n"
                                "  - name: adhesion\n"
                                "    signature: constant offset\n"
                                "    parameters: [{key: contacts.0.adhesion, lower: 0, upper: 1.0e-4, off: 0}]\n"
                                "  - name: fouling\n"
                                "    signature: less friction\n"
                                "    set: [contacts.0.fouling_index=1.0]\n"
                                "    parameters: [{key: contacts.0.fouling_friction_loss, lower: 0, upper: 0.9, off: 0}]\n");
  expect_found(r, "rolling_resistance");
}

// The same sphere under two gravities with rolling resistance declared: the push is
// mu_r (W + F_a), so an adhesion F_a at the plane adds a push that does not scale with the weight.
// (A shear dashpot at the plane, not in the library, has the same linearised signature at one
// pushing rate; its recalibration does not fit, so it is left out of the ranking asserted here.)
TEST(LoopEffects, NamesUndeclaredAdhesion) {
  const std::vector<DataCurve> curves = {{{9.81}, {"gravity.2=-9.81"}}, {{19.62}, {"gravity.2=-19.62"}}};
  const LoopResult r = run_case("adhesion", data_dir + "rolling_sphere.yaml", {"g"}, curves,
                                {"contacts.0.emod=2.0e8", "contacts.0.rolling_friction=0.1", "contacts.0.adhesion=5.0e-5"},
                                "bind: [{condition: g, key: gravity.2, scale: -1}]\n"
                                "parameters:\n"
                                "  - {key: contacts.0.emod, lower: 1.0e7, upper: 1.0e9, log: true}\n"
                                "  - {key: contacts.0.rolling_friction, lower: 0.01, upper: 0.5}\n"
                                "effects:\n"
                                "  - name: adhesion\n"
                                "    signature: a push that does not scale with the weight\n"
                                "    parameters: [{key: contacts.0.adhesion, lower: 0, upper: 2.0e-4, off: 0}]\n"
                                "  - name: fouling\n"
                                "    signature: less friction\n"
                                "    set: [contacts.0.fouling_index=1.0]\n"
                                "    parameters: [{key: contacts.0.fouling_friction_loss, lower: 0, upper: 0.9, off: 0}]\n"
                                "  - name: hertz_mindlin\n"
                                "    signature: stiffening with load\n"
                                "    set: [contacts.0.model=hertz_mindlin, contacts.0.poisson=0.25]\n"
                                "    parameters: [{key: contacts.0.youngs_modulus, lower: 1.0e8, upper: 1.0e11, log: true}]\n");
  expect_found(r, "adhesion");
}

}  // namespace
}  // namespace ballast::io
