#pragma once
// `ballast regress`: the regression suite. A suite file names cases (a scenario with overrides)
// and the metrics to extract from each case's run (a reduction over one stage's rows of
// timeseries.csv or porosity.csv); a references file holds each metric's stored value, the commit,
// date and rank count it was made at. A run compares every metric with its reference under a
// tolerance |value - ref| <= max(absolute, relative |ref|). Schema: scenarios/chamber/README.md.

#include "engine/core/comm.hpp"
#include "engine/scenario/spec.hpp"
#include "io/measured_data.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ballast::io {

/// How a metric reduces a column over its rows.
enum class Reduction { last, first, max, min, mean, mean_last_half };

/// The names of the reductions, in enum order (as the suite file spells them).
const std::vector<std::string>& reduction_names();

/// Pass band of a metric: |value - reference| <= max(absolute, relative |reference|).
struct Tolerance {
  double relative = 0.0;
  double absolute = 0.0;
  /// The largest difference allowed against `reference`.
  [[nodiscard]] double allowed(double reference) const;
  /// False for a NaN value or reference.
  [[nodiscard]] bool passes(double value, double reference) const;
};

/// One number extracted from a case's run.
struct RegressMetric {
  std::string name;
  std::string file = "timeseries.csv";  ///< timeseries.csv or porosity.csv in the run directory
  std::string column;
  std::string stage;  ///< the rows of this stage only (empty: every row)
  Reduction at = Reduction::last;
  bool minus_stage_start = false;  ///< subtract the column's value in the first of those rows
  double scale = 1.0;              ///< then multiply by this
  Tolerance tolerance;
  std::string key;  ///< where it is in the suite file, for messages (`cases[0].metrics[1]`)
  int line = 0;
  /// A one-line description of what is extracted (stored with the reference, to detect a
  /// reference made for another definition).
  [[nodiscard]] std::string definition() const;
};

/// One scenario run of the suite.
struct RegressCase {
  std::string name;
  std::string scenario_file;  ///< resolved against the suite file's folder
  std::string scenario_text;  ///< read once
  std::vector<std::string> overrides;
  /// Run once per seed (`seed` overridden) and compare each metric's mean over the runs; empty:
  /// one run with the scenario's own seed. A chaotic pile's single run decides nothing.
  std::vector<std::int64_t> seeds;
  std::vector<RegressMetric> metrics;
  std::string scenario_hash;  ///< 16 hex digits over the scenario, the files it reads and the overrides
};

/// A parsed, validated suite file.
struct RegressSuite {
  std::string file;
  std::vector<RegressCase> cases;
  std::string references_file;  ///< resolved against the suite file's folder
};

/// Parses a suite (`file_name` names it in errors and resolves relative paths). Each case's
/// scenario is read and parsed with its overrides; stages and columns are checked against it.
/// Throws InputError naming file, key and line.
RegressSuite parse_regress_suite(const std::string& yaml_text, const std::string& file_name);
/// Reads the file and parses it as with parse_regress_suite.
RegressSuite load_regress_suite(const std::string& path);

/// The stored value of one metric.
struct MetricReference {
  std::string name;
  double value = 0.0;
  std::string definition;
};

/// The stored values of one case and where they came from.
struct CaseReference {
  std::string name;
  std::string commit, date;
  int ranks = 0;
  std::string scenario_hash;
  std::vector<MetricReference> metrics;
  [[nodiscard]] const MetricReference* find(const std::string& metric) const;
};

/// A references file.
struct References {
  std::vector<CaseReference> cases;
  [[nodiscard]] const CaseReference* find(const std::string& name) const;
};

/// Parses a references file's text (InputError naming file, key and line).
References parse_references(const std::string& yaml_text, const std::string& file_name);
/// The references file as text (values with 17 significant digits).
std::string format_references(const References& references);

/// The metric's value from a table of its file (read_csv, io/measured_data.hpp): the column over the stage's rows, reduced, minus
/// the first row if asked, scaled. Throws std::runtime_error for a missing column or stage.
double extract_metric(const CsvTable& table, const RegressMetric& metric);

/// One row of the result table.
struct MetricOutcome {
  std::string case_name, metric;
  double value = 0.0;
  std::optional<double> reference;
  Tolerance tolerance;
  bool pass = false;
  std::string note;  ///< why it failed, when not by the numbers (or "updated")
  std::vector<double> seed_values;  ///< each seed's value, when `value` is their mean
};

/// Where regress writes and what it does.
struct RegressSettings {
  std::string output = "out/regress";
  bool overwrite = false;
  bool update_references = false;
  std::vector<std::string> only;  ///< case names (empty: all)
  bool quiet = false;
};

/// Runs one case's scenario into `run_dir` on every rank (collective). Returns false if the run
/// was stopped by a signal.
using RegressRunner = std::function<bool(const spec::Scenario& scenario, const std::string& run_dir)>;

/// The result of a suite run (the same on every rank).
struct RegressOutcome {
  std::vector<MetricOutcome> metrics;
  bool stopped = false;
  bool references_written = false;
  [[nodiscard]] bool all_pass() const;
};

/// Runs the selected cases (collective: every rank calls it with the same arguments), compares
/// their metrics with the references and writes DIR/regress.md, DIR/regress.csv (rank 0). Checks
/// before running anything: unknown `only` names, a missing reference (unless updating), an
/// output directory holding files (unless overwrite). With update_references it rewrites the
/// references file from this run (cases not run keep their stored values).
RegressOutcome run_regress(const RegressSuite& suite, const RegressSettings& settings, const Reducer& world,
                           const RegressRunner& run);

/// The result table as fixed-width text (what regress prints).
std::string format_outcome_table(const std::vector<MetricOutcome>& rows);

}  // namespace ballast::io
