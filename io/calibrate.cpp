// The calibration driver: evaluations (cached runs), the optimiser, and the output files.
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels for dynamic vectors.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "io/calibrate.hpp"

#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/run_hash.hpp"
#include "io/run_output.hpp"
#include "io/scenario_sources.hpp"
#include "io/scenario_yaml.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace ballast::io {
namespace fs = std::filesystem;
namespace {

using Vec = Eigen::VectorXd;

std::string g4(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The record of a finished evaluation in its run directory, read back on a rerun. Values are
/// written with 17 digits, so a cached evaluation gives the optimiser the same bits as the run.
constexpr const char* record_name = "evaluation.txt";

void write_record(const fs::path& dir, const std::vector<std::string>& overrides, const ScenarioOutcome& r) {
  std::ofstream out(dir / record_name);
  out << "status " << (r.ok ? "ok" : "failed") << "\n";
  for (const auto& o : overrides) out << "override " << o << "\n";
  if (!r.ok) out << "failure " << r.failure << "\n";
  for (const auto& [name, value] : r.metrics) out << "metric " << name << " " << exact_number_text(value) << "\n";
}

bool read_record(const fs::path& dir, ScenarioOutcome& r) {
  std::ifstream in(dir / record_name);
  if (!in) return false;
  std::string line;
  bool status = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "status") {
      ls >> word;
      r.ok = word == "ok";
      status = true;
    } else if (word == "failure") {
      std::getline(ls, r.failure);
    } else if (word == "metric") {
      std::string name, value;
      ls >> name >> value;
      r.metrics.emplace_back(name, std::strtod(value.c_str(), nullptr));
    }
  }
  return status;
}

/// Rank 0's outcome to every rank (status, failure text, metric values).
void share(const Reducer& world, ScenarioOutcome& r, bool& cached) {
  if (world.size() == 1) return;
  std::ostringstream out;
  out << (r.ok ? 1 : 0) << " " << (r.stopped ? 1 : 0) << " " << (cached ? 1 : 0) << " " << r.metrics.size() << "\n";
  for (const auto& [name, value] : r.metrics) out << name << " " << exact_number_text(value) << "\n";
  out << r.failure;
  const std::string text = world.rank() == 0 ? out.str() : std::string();
  std::vector<char> bytes(text.begin(), text.end());
  world.broadcast(bytes);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  int ok = 0, stopped = 0, hit = 0;
  std::size_t count = 0;
  in >> ok >> stopped >> hit >> count;
  r.ok = ok != 0;
  r.stopped = stopped != 0;
  cached = hit != 0;
  r.metrics.clear();
  for (std::size_t k = 0; k < count; ++k) {
    std::string name, value;
    in >> name >> value;
    r.metrics.emplace_back(name, std::strtod(value.c_str(), nullptr));
  }
  std::getline(in >> std::ws, r.failure, '\0');
}

double metric(const std::vector<std::pair<std::string, double>>& metrics, const std::string& name) {
  for (const auto& [n, v] : metrics)
    if (n == name) return v;
  return std::numeric_limits<double>::quiet_NaN();
}

/// One evaluation as the CSV and the report need it.
struct Row {
  Vec x;
  ScenarioOutcome outcome;
  Vec residuals;  ///< empty when failed
  std::string run;
  bool cached = false;
};

/// Stopping calibration on a signal (every rank agrees, as the run's stop flag is agreed).
struct Stopped {};

class Driver {
 public:
  Driver(const Calibration& c, const CalibrationSettings& s, const Reducer& world, const ScenarioEvaluator& evaluate)
      : c_(c), dir_(s.output.empty() ? c.output : s.output), quiet_(s.quiet), world_(world), evaluate_(evaluate) {}
  ~Driver() {
    if (csv_) std::fclose(csv_);
  }
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// Prepares the output directory (rank 0) and writes the CSV header.
  void open(bool overwrite);
  /// One evaluation: from the cache or a run; returns the residuals (empty if it failed).
  Vec evaluate(const Vec& x);
  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  [[nodiscard]] const fs::path& dir() const { return dir_; }

 private:
  void write_row(const Row& row);
  void progress(const Row& row, double seconds);

  const Calibration& c_;
  fs::path dir_;
  bool quiet_;
  const Reducer& world_;
  const ScenarioEvaluator& evaluate_;
  std::FILE* csv_ = nullptr;
  std::vector<Row> rows_;
  double best_ = std::numeric_limits<double>::infinity();
};

void Driver::open(bool overwrite) {
  std::string refused;
  if (world_.rank() == 0) {
    try {
      prepare_output_directory(dir_, overwrite);
      fs::create_directories(dir_ / "runs");
      csv_ = std::fopen((dir_ / "calibration.csv").c_str(), "w");
      if (!csv_) throw std::runtime_error("cannot write " + (dir_ / "calibration.csv").string());
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (world_.any(!refused.empty()))
    throw std::runtime_error(world_.rank() == 0 ? refused : "calibration output refused by rank 0");
  if (!csv_) return;
  std::fprintf(csv_, "evaluation");
  for (const auto& p : c_.parameters) {
    std::fprintf(csv_, ",%s", p.name.c_str());
    for (const auto& t : p.tied) std::fprintf(csv_, ",%s", t.key.c_str());
  }
  for (const auto& name : metric_names()) std::fprintf(csv_, ",%s", name.c_str());
  for (const auto& t : c_.targets) std::fprintf(csv_, ",residual_%s", t.metric.c_str());
  std::fprintf(csv_, ",objective,status,cached,run\n");
  std::fflush(csv_);
}

Vec Driver::evaluate(const Vec& x) {
  const auto t0 = std::chrono::steady_clock::now();
  Row row;
  row.x = x;
  const std::vector<std::string> overrides = evaluation_overrides(c_, x);
  row.run = evaluation_hash(c_, overrides, world_.size());
  const fs::path run_dir = dir_ / "runs" / row.run;
  if (world_.rank() == 0) row.cached = read_record(run_dir, row.outcome);
  share(world_, row.outcome, row.cached);
  if (!row.cached) {
    if (world_.rank() == 0) fs::create_directories(run_dir);
    spec::Scenario sc = parse_scenario(c_.scenario_text, c_.scenario_file, overrides);
    resolve_file_sources(sc);
    try {
      row.outcome = evaluate_(sc, run_dir.string());
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      row.outcome = {};
      row.outcome.failure = e.what();
    }
    // A failure on any rank is a failure on all.
    if (world_.any(!row.outcome.ok)) row.outcome.ok = false;
    if (world_.any(row.outcome.stopped)) throw Stopped{};
    if (world_.rank() == 0) write_record(run_dir, overrides, row.outcome);
    bool dummy = false;
    share(world_, row.outcome, dummy);
  }
  if (row.outcome.ok) {
    row.residuals.resize(static_cast<Eigen::Index>(c_.targets.size()));
    for (std::size_t k = 0; k < c_.targets.size(); ++k)
      row.residuals[static_cast<Eigen::Index>(k)] = c_.targets[k].residual(metric(row.outcome.metrics, c_.targets[k].metric));
    if (!row.residuals.allFinite()) row.residuals.resize(0);
  }
  rows_.push_back(row);
  write_row(row);
  progress(row, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return row.residuals;
}

void Driver::write_row(const Row& row) {
  if (!csv_) return;
  std::fprintf(csv_, "%zu", rows_.size());
  for (std::size_t i = 0; i < c_.parameters.size(); ++i) {
    const double v = row.x[static_cast<Eigen::Index>(i)];
    std::fprintf(csv_, ",%.9g", v);
    for (const auto& t : c_.parameters[i].tied) std::fprintf(csv_, ",%.9g", t.ratio * v);
  }
  for (const auto& name : metric_names()) std::fprintf(csv_, ",%.9g", metric(row.outcome.metrics, name));
  for (std::size_t k = 0; k < c_.targets.size(); ++k)
    std::fprintf(csv_, ",%.6g", row.residuals.size() ? row.residuals[static_cast<Eigen::Index>(k)] : std::nan(""));
  const double objective = row.residuals.size() ? row.residuals.squaredNorm() : std::numeric_limits<double>::infinity();
  std::fprintf(csv_, ",%.6g,%s,%d,runs/%s\n", objective, row.outcome.ok ? "ok" : "failed", row.cached ? 1 : 0,
               row.run.c_str());
  std::fflush(csv_);
}

void Driver::progress(const Row& row, double seconds) {
  const double objective = row.residuals.size() ? row.residuals.squaredNorm() : std::numeric_limits<double>::infinity();
  const bool best = objective < best_;
  best_ = std::min(best_, objective);
  if (quiet_ || world_.rank() != 0) return;
  std::string line = "calibrate [" + std::to_string(rows_.size()) + "/" + std::to_string(c_.optimizer.max_evaluations) + "]";
  for (std::size_t i = 0; i < c_.parameters.size(); ++i)
    line += " " + c_.parameters[i].name + "=" + g4(row.x[static_cast<Eigen::Index>(i)]);
  line += " |";
  if (!row.outcome.ok) {
    line += " failed: " + row.outcome.failure;
  } else {
    for (std::size_t k = 0; k < c_.targets.size(); ++k) {
      const auto& t = c_.targets[k];
      const double a = metric(row.outcome.metrics, t.metric);
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s %.4g (%+.2f%%)", t.metric.c_str(), a, 100.0 * (a - t.value) / std::abs(t.value));
      line += buf;
    }
    line += " | objective " + g4(objective) + (best ? " (best)" : "");
  }
  char tail[64];
  std::snprintf(tail, sizeof tail, " %s %.1f s", row.cached ? "[cached]" : "[run]", seconds);
  std::printf("%s%s\n", line.c_str(), tail);
  std::fflush(stdout);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? exact_number_text(v) : "null"; }

void write_reports(const Calibration& c, const fs::path& dir, const CalibrationOutcome& out) {
  const auto& fit = out.fit;
  const auto n = static_cast<Eigen::Index>(c.parameters.size());
  const Eigen::MatrixXd& cov = fit.covariance;
  auto correlation = [&](Eigen::Index i, Eigen::Index j) {
    const double d = std::sqrt(cov(i, i) * cov(j, j));
    return std::isfinite(d) && d > 0.0 ? cov(i, j) / d : std::nan("");
  };
  std::ostringstream js;
  js << "{\n  \"calibration\": " << json_string(c.name) << ",\n  \"scenario\": " << json_string(c.scenario_file)
     << ",\n  \"evaluations\": " << fit.history.size() << ",\n  \"cached\": " << out.cached << ",\n  \"failed\": "
     << out.failed << ",\n  \"stop_reason\": " << json_string(fit.stop_reason) << ",\n  \"objective\": "
     << json_number(fit.objective) << ",\n  \"best_run\": " << json_string(out.best_run) << ",\n  \"parameters\": [\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = c.parameters[static_cast<std::size_t>(i)];
    js << "    {\"name\": " << json_string(p.name) << ", \"key\": " << json_string(p.key)
       << ", \"value\": " << json_number(fit.best[i]) << ", \"standard_error\": " << json_number(fit.standard_error[i])
       << ", \"lower\": " << json_number(p.lower) << ", \"upper\": " << json_number(p.upper) << ", \"tied\": [";
    for (std::size_t j = 0; j < p.tied.size(); ++j)
      js << (j ? ", " : "") << "{\"key\": " << json_string(p.tied[j].key)
         << ", \"value\": " << json_number(p.tied[j].ratio * fit.best[i]) << "}";
    js << "]}" << (i + 1 < n ? ",\n" : "\n");
  }
  js << "  ],\n  \"correlation\": [";
  for (Eigen::Index i = 0; i < n; ++i) {
    js << (i ? ", " : "") << "[";
    for (Eigen::Index j = 0; j < n; ++j) js << (j ? ", " : "") << json_number(correlation(i, j));
    js << "]";
  }
  js << "],\n  \"targets\": [\n";
  for (std::size_t k = 0; k < c.targets.size(); ++k) {
    const auto& t = c.targets[k];
    const double a = metric(out.best_metrics, t.metric);
    js << "    {\"metric\": " << json_string(t.metric) << ", \"target\": " << json_number(t.value)
       << ", \"achieved\": " << json_number(a) << ", \"relative_error\": " << json_number((a - t.value) / std::abs(t.value))
       << ", \"residual\": " << json_number(t.residual(a)) << "}" << (k + 1 < c.targets.size() ? ",\n" : "\n");
  }
  js << "  ]\n}\n";
  std::ofstream(dir / "result.json") << js.str();

  std::ostringstream md;
  md << "# Calibration `" << c.name << "`\n\nScenario `" << c.scenario_file << "`";
  if (!c.fixed.empty()) {
    md << " with";
    for (const auto& f : c.fixed) md << " `" << f << "`";
  }
  md << ".\n\n" << fit.history.size() << " evaluations (" << out.cached << " from the cache, " << out.failed
     << " failed); stopped: " << fit.stop_reason << ". Best run: `" << out.best_run << "`.\n\n";
  md << "| parameter | key | fitted | standard error | bounds |\n|---|---|---|---|---|\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = c.parameters[static_cast<std::size_t>(i)];
    md << "| " << p.name << " | `" << p.key << "`";
    for (const auto& t : p.tied) md << " (+ `" << t.key << "` x " << g4(t.ratio) << ")";
    char se[64];
    std::snprintf(se, sizeof se, "%.3g (%.1f %%)", fit.standard_error[i], 100.0 * fit.standard_error[i] / std::abs(fit.best[i]));
    md << " | " << g4(fit.best[i]) << " | " << se << " | [" << g4(p.lower) << ", " << g4(p.upper) << "]"
       << (p.log ? " log" : "") << " |\n";
  }
  md << "\nThe standard errors are the linearised sqrt(diag((J^T J)^-1)) with the residuals in units of "
        "each target's tolerance, i.e. the parameter change that moves the fit by one tolerance; they do "
        "not include the packing-to-packing scatter of the specimen.";
  if (n > 1) md << " Correlation of the first two: " << g4(correlation(0, 1)) << ".";
  md << "\n\n| target | wanted | achieved | relative error | residual (tolerances) |\n|---|---|---|---|---|\n";
  for (const auto& t : c.targets) {
    const double a = metric(out.best_metrics, t.metric);
    char rel[32];
    std::snprintf(rel, sizeof rel, "%+.2f %%", 100.0 * (a - t.value) / std::abs(t.value));
    md << "| " << t.metric << " | " << g4(t.value) << " | " << g4(a) << " | " << rel << " | " << g4(t.residual(a)) << " |\n";
  }
  std::ofstream(dir / "result.md") << md.str();
}

}  // namespace

std::string evaluation_hash(const Calibration& c, const std::vector<std::string>& overrides, int ranks) {
  // The files the scenario reads (templates, meshes) belong to the key as much as its text.
  const spec::Scenario sc = parse_scenario(c.scenario_text, c.scenario_file, overrides);
  return run_hash("ballast calibrate v1", scenario_inputs_text(c.scenario_text, sc), overrides, ranks);
}

CalibrationOutcome calibrate(const Calibration& c, const CalibrationSettings& s, const Reducer& world,
                             const ScenarioEvaluator& evaluate) {
  Driver driver(c, s, world, evaluate);
  driver.open(s.overwrite);
  CalibrationOutcome out;
  const optimize::ParameterSpace space = parameter_space(c);
  try {
    out.fit = optimize::minimize_least_squares(
        space, optimize::ResidualFunction([&](const Vec& x) { return driver.evaluate(x); }), c.optimizer);
  } catch (const Stopped&) {
    out.stopped = true;
    return out;
  }
  const Row& best = driver.rows()[out.fit.best_index];
  out.best_metrics = best.outcome.metrics;
  out.best_run = "runs/" + best.run;
  for (const auto& r : driver.rows()) {
    out.cached += r.cached ? 1 : 0;
    out.failed += r.outcome.ok ? 0 : 1;
  }
  if (world.rank() == 0 && out.fit.best.size() > 0) write_reports(c, driver.dir(), out);
  return out;
}

}  // namespace ballast::io
