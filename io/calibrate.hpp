#pragma once
// `ballast calibrate`: search stated scenario values (micro-parameters) so that the measure
// metrics of a scenario's run (peak stress, modulus, ...) hit stated targets. The calibration file
// (schema in scenarios/README.md, "Calibration files") names a scenario, fixed overrides, the
// parameters with bounds and the targets; each evaluation is a full run of the scenario with
// overrides, cached in DIR/runs/ by a hash of the scenario text, the overrides and the rank count.

#include "engine/core/comm.hpp"
#include "engine/optimize/least_squares.hpp"
#include "engine/scenario/spec.hpp"

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ballast::io {

/// A scenario key that moves with a parameter: value = ratio * parameter value.
struct TiedKey {
  std::string key;
  double ratio = 1.0;
};

/// One searched scenario value.
struct CalibrationParameter {
  std::string name;
  std::string key;  ///< override key path, e.g. bonds.0.tensile_strength
  double lower = 0.0, upper = 0.0;
  bool log = false;
  std::optional<double> start;
  std::vector<TiedKey> tied;
};

/// One macro target: a measure metric and the value it should reach.
struct CalibrationTarget {
  std::string metric;  ///< a name of SpecimenResult::metrics()
  double value = 0.0;
  double tolerance = 0.05;                  ///< relative to |value|: the residual unit
  std::optional<double> absolute_tolerance;  ///< or in the metric's unit
  double weight = 1.0;
  /// The residual of an achieved value, in tolerances (times the weight).
  [[nodiscard]] double residual(double achieved) const;
};

/// A parsed, validated calibration file.
struct Calibration {
  std::string name;
  std::string file;           ///< the calibration file
  std::string scenario_file;  ///< resolved against the calibration file's folder
  std::string scenario_text;  ///< read once, so every evaluation runs the same text
  std::vector<std::string> fixed;  ///< `set:` overrides, applied first
  std::vector<CalibrationParameter> parameters;
  std::vector<CalibrationTarget> targets;
  optimize::LeastSquaresOptions optimizer;
  std::string output = "";    ///< default output directory (out/NAME)
};

/// Parses a calibration file's text; `file_name` names it in errors and resolves the scenario
/// path. Reads the scenario and checks every override against it (a bad key is an InputError at
/// the calibration key that gave it). Throws InputError naming file, key and line.
Calibration parse_calibration(const std::string& yaml_text, const std::string& file_name);
/// Reads the file and parses it as with parse_calibration.
Calibration load_calibration(const std::string& path);

/// The optimiser's view of the parameters (bounds, scale, start).
optimize::ParameterSpace parameter_space(const Calibration& calibration);

/// The overrides of one evaluation at physical parameter values x: the fixed ones, then each
/// parameter and its tied keys (values printed with 17 significant digits).
std::vector<std::string> evaluation_overrides(const Calibration& calibration, const Eigen::VectorXd& x);
/// The hex hash naming an evaluation's run directory: scenario text, overrides, rank count.
std::string evaluation_hash(const Calibration& calibration, const std::vector<std::string>& overrides, int ranks);

/// What one run of the scenario gave.
struct ScenarioOutcome {
  bool ok = false;       ///< false: the run failed (the message says why)
  bool stopped = false;  ///< interrupted by a signal: calibration stops
  std::string failure;
  std::vector<std::pair<std::string, double>> metrics;  ///< SpecimenResult::metrics()
};

/// Runs one loaded scenario with its output in `run_dir` (on every rank; collective). A failure
/// may be returned or thrown (except InputError, which stops the calibration).
using ScenarioEvaluator = std::function<ScenarioOutcome(const spec::Scenario& scenario, const std::string& run_dir)>;

/// Where calibrate writes and how much it prints.
struct CalibrationSettings {
  std::string output;  ///< output directory (default: the calibration's)
  bool overwrite = false;
  bool quiet = false;
};

/// The result of a calibration (the same on every rank).
struct CalibrationOutcome {
  optimize::LeastSquaresResult fit;
  std::vector<std::pair<std::string, double>> best_metrics;
  std::string best_run;  ///< run directory of the best evaluation
  int cached = 0, failed = 0;
  bool stopped = false;
};

/// Runs the calibration: every rank calls this with the same arguments; rank 0 writes
/// DIR/calibration.csv, DIR/result.md, DIR/result.json and the progress lines.
CalibrationOutcome calibrate(const Calibration& calibration, const CalibrationSettings& settings, const Reducer& world,
                             const ScenarioEvaluator& evaluate);

/// The names of the metrics a target may use.
std::vector<std::string> metric_names();

}  // namespace ballast::io
