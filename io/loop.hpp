#pragma once
// `ballast loop`: close the loop between a DEM model and measured data. Calibrate the declared
// parameters to every training condition at once, test the residual for structure, rank
// candidate effects (model extensions the base model lacks) by how much of the residual their
// sensitivity signature explains, recalibrate the best few with the effect added, and select by
// held-out error with a BIC penalty on the added parameters.

#include "engine/analysis/effect_ranking.hpp"
#include "engine/analysis/residual_diagnosis.hpp"
#include "engine/core/comm.hpp"
#include "engine/scenario/measure.hpp"
#include "io/measured_data.hpp"

#include <Eigen/Core>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ballast::io {

/// A searched scenario value: an override key with bounds.
struct LoopParameter {
  std::string key;        ///< override key path, e.g. bonds.0.tensile_strength
  double lower = 0.0, upper = 1.0;
  bool log = false;
  std::optional<double> start;
  double off = 0.0;       ///< effects only: the value that switches the effect off
  /// Keys that move with this one: key = ratio x value (e.g. cohesion with tensile strength).
  std::vector<std::pair<std::string, double>> tied;
};

/// A candidate effect: a model extension with its own parameters, documented signature.
struct LoopEffect {
  std::string name;
  std::string description;
  std::string signature;  ///< the residual signature it is expected to produce, in words
  std::vector<LoopParameter> parameters;
  std::vector<std::string> overrides;  ///< extra fixed overrides that enable it (e.g. a model switch)
};

/// Binds a data condition to a scenario value: key = offset + scale * condition^power
/// (power -1: a duration of so many periods of a frequency).
struct LoopBinding {
  std::string condition, key;
  double scale = 1.0, offset = 0.0, power = 1.0;
};

/// What is compared with the data: a column of measure.csv against another, or a metric.
struct LoopObservable {
  std::string x = "strain", y = "stress";  ///< measure.csv columns (curve comparison)
  std::string metric;                      ///< or a result.json metric (one value per condition)
  double x_scale = 1.0, y_scale = 1.0;     ///< simulation units -> data units
};

/// `path` with every `{name}` replaced by the value of condition `name` (integers without a
/// decimal point); throws std::invalid_argument for a name that is not a condition.
std::string scenario_for(const std::string& path, const std::vector<std::string>& condition_names,
                         const std::vector<double>& conditions);

/// The whole loop definition (parsed from LOOP.yaml by read_loop_config).
struct LoopConfig {
  std::string file;
  /// Template scenario, path resolved; `{name}` in it is replaced by the curve's value of
  /// condition `name` (one scenario file per condition value, e.g. pls_template{template}.yaml).
  std::string scenario;
  std::vector<std::string> overrides;        ///< fixed overrides (e.g. a reduced specimen)
  std::string data;                          ///< CSV path, resolved
  DataSelection selection;
  std::vector<LoopBinding> bindings;
  LoopObservable observable;
  std::vector<LoopParameter> parameters;
  std::vector<LoopEffect> effects;
  std::vector<std::map<std::string, double>> holdout;  ///< curves whose conditions match are held out
  int max_evaluations = 30;     ///< per calibration
  int recalibrate = 2;          ///< how many top-ranked effects are recalibrated
  double alpha = 0.01;          ///< family-wise level of the structure tests
  double step_fraction = 0.25;  ///< effect sensitivity step, as a fraction of its range from 'off'
  std::uint64_t seed = 1;
};

/// What one simulation gives back.
struct SimulatedRun {
  bool ok = false;
  std::string error;
  std::vector<CurvePoint> curve;
  SpecimenResult result;
};

/// Runs a scenario (with the overrides already applied) and returns its measure curve; `run_dir`
/// is where its output files may go (empty: nowhere). The command line passes one that runs on
/// all MPI ranks; tests pass a serial one.
using Simulate = std::function<SimulatedRun(const spec::Scenario&, const std::string& run_dir)>;

/// One calibrated model: the base, or the base with one effect.
struct LoopModel {
  std::string name;                       ///< "base" or the effect's name
  std::vector<LoopParameter> parameters;  ///< searched (base first, then the effect's)
  Eigen::VectorXd values, standard_error;
  double chi2_train = 0.0, chi2_holdout = 0.0;
  int n_train = 0, n_holdout = 0;
  double bic = 0.0;                       ///< chi2_train + k ln n_train
  double rms_train = 0.0, rms_holdout = 0.0;  ///< in data units
  int evaluations = 0;
  ResidualDiagnosis train_diagnosis, all_diagnosis;
  /// Simulated y at every measured point, per curve (held-out curves included).
  std::vector<std::vector<double>> simulated;
};

/// The outcome of the loop.
struct LoopResult {
  MeasuredData data;
  LoopModel as_declared;              ///< the declared model at its start values, not calibrated
  LoopModel base;
  std::vector<EffectScore> ranking;   ///< every candidate, best first
  std::vector<LoopModel> candidates;  ///< the recalibrated ones
  int chosen = -1;                    ///< index into candidates, -1 = keep the base model
  std::string criterion;              ///< the selection rule, in words
  int simulations = 0;                ///< DEM runs done (cache hits excluded)
  [[nodiscard]] const LoopModel& chosen_model() const { return chosen < 0 ? base : candidates[static_cast<std::size_t>(chosen)]; }
};

/// Progress lines (may be empty).
using LoopLog = std::function<void(const std::string&)>;

/// Runs the loop. `cache_dir`, if not empty, holds one CSV per distinct simulation (reused by a
/// later loop on the same scenario and overrides). Under MPI every rank calls it with the same
/// arguments; `comm` makes them agree on cache hits, and only its rank 0 writes files.
LoopResult run_loop(const LoopConfig& config, const MeasuredData& data, const Simulate& simulate,
                    const std::string& cache_dir, const LoopLog& log, const Reducer& comm);

/// Reads LOOP.yaml (paths relative to it); errors are InputErrors naming file, key and line.
LoopConfig read_loop_config(const std::string& path);

/// Writes DIR/loop.md, DIR/models.csv, DIR/effects.csv and DIR/points.csv (for the figures).
void write_loop_report(const std::string& dir, const LoopConfig& config, const LoopResult& result);

}  // namespace ballast::io
