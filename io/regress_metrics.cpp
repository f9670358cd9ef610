// Regression metrics: a run's CSV file as a table, the reductions over one stage's rows, the
// tolerance rule and the result table.
#include "io/number_text.hpp"
#include "io/regress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace ballast::io {
double Tolerance::allowed(double reference) const { return std::max(absolute, relative * std::abs(reference)); }

bool Tolerance::passes(double value, double reference) const {
  // NaN compares false, so a NaN value or reference fails.
  return std::abs(value - reference) <= allowed(reference);
}

std::string RegressMetric::definition() const {
  std::string d = file + " " + column + " stage " + (stage.empty() ? "*" : stage) + " at " +
                  reduction_names()[static_cast<std::size_t>(at)];
  if (minus_stage_start) d += " minus stage_start";
  return d + " scale " + exact_number_text(scale);
}

bool RegressOutcome::all_pass() const {
  return !stopped && std::all_of(metrics.begin(), metrics.end(), [](const MetricOutcome& m) { return m.pass; });
}

double extract_metric(const CsvTable& t, const RegressMetric& m) {
  const auto column = std::find(t.columns.begin(), t.columns.end(), m.column);
  if (column == t.columns.end()) throw std::runtime_error(t.file + ": no column '" + m.column + "'");
  const auto c = static_cast<std::size_t>(column - t.columns.begin());
  std::size_t stage_column = t.columns.size();
  if (!m.stage.empty()) {
    const auto s = std::find(t.columns.begin(), t.columns.end(), "stage");
    if (s == t.columns.end()) throw std::runtime_error(t.file + ": no column 'stage' to select stage '" + m.stage + "'");
    stage_column = static_cast<std::size_t>(s - t.columns.begin());
  }
  std::vector<double> values;
  for (const auto& row : t.rows) {
    if (stage_column < t.columns.size() && row[stage_column] != m.stage) continue;
    char* end = nullptr;
    const double v = std::strtod(row[c].c_str(), &end);
    if (end == row[c].c_str()) throw std::runtime_error(t.file + ": column '" + m.column + "' holds '" + row[c] + "', not a number");
    values.push_back(v);
  }
  if (values.empty())
    throw std::runtime_error(t.file + ": no rows" + (m.stage.empty() ? std::string() : " of stage '" + m.stage + "'") +
                             " (did the run reach it?)");
  double r = 0.0;
  switch (m.at) {
    case Reduction::last: r = values.back(); break;
    case Reduction::first: r = values.front(); break;
    case Reduction::max: r = *std::max_element(values.begin(), values.end()); break;
    case Reduction::min: r = *std::min_element(values.begin(), values.end()); break;
    case Reduction::mean:
    case Reduction::mean_last_half: {
      // The last half: rows from index n/2 on (the middle row included when n is odd).
      const std::size_t from = m.at == Reduction::mean ? 0 : values.size() / 2;
      double sum = 0.0;
      for (std::size_t k = from; k < values.size(); ++k) sum += values[k];
      r = sum / static_cast<double>(values.size() - from);
      break;
    }
  }
  if (m.minus_stage_start) r -= values.front();
  return r * m.scale;
}

std::string format_outcome_table(const std::vector<MetricOutcome>& rows) {
  std::vector<std::vector<std::string>> cells = {
      {"case", "metric", "value", "reference", "difference", "tolerance", "result"}};
  for (const auto& r : rows) {
    const bool ref = r.reference.has_value();
    std::string result = r.pass ? "pass" : "FAIL";
    if (!r.note.empty()) result += " (" + r.note + ")";
    cells.push_back({r.case_name, r.metric, short_number_text(r.value), ref ? short_number_text(*r.reference) : "-",
                     ref ? short_number_text(r.value - *r.reference) : "-", ref ? short_number_text(r.tolerance.allowed(*r.reference)) : "-", result});
  }
  std::vector<std::size_t> width(cells[0].size(), 0);
  for (const auto& row : cells)
    for (std::size_t k = 0; k < row.size(); ++k) width[k] = std::max(width[k], row[k].size());
  std::string out;
  for (const auto& row : cells) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      out += row[k];
      if (k + 1 < row.size()) out += std::string(width[k] - row[k].size() + 2, ' ');
    }
    out += "\n";
  }
  return out;
}

}  // namespace ballast::io
