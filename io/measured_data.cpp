#include "io/measured_data.hpp"

#include "io/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>

namespace ballast::io {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double number(const CsvTable& t, std::size_t row, std::size_t col) {
  const std::string& s = t.rows[row][col];
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v))
    throw InputError(t.file, t.columns[col], t.lines[row], 0, "expected a number in column '" + t.columns[col] + "', got '" + s + "'");
  return v;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name, const std::string& key) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it != columns.end()) return static_cast<std::size_t>(it - columns.begin());
  std::string known;
  for (const auto& c : columns) known += (known.empty() ? "" : ", ") + c;
  throw InputError(file, key, 0, 0, "no column '" + name + "' in the data (columns: " + known + ")");
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", 0, 0, "cannot open the data file");
  CsvTable t;
  t.file = path;
  std::string line;
  int number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    auto cells = split(s);
    if (t.columns.empty()) {
      t.columns = std::move(cells);
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(path, "", number_of_line, 0, "expected " + std::to_string(t.columns.size()) + " cells, got " +
                                                       std::to_string(cells.size()));
    t.rows.push_back(std::move(cells));
    t.lines.push_back(number_of_line);
  }
  if (t.columns.empty()) throw InputError(path, "", 0, 0, "no header line (column names) in the data file");
  return t;
}

namespace {

// A cell matches a `where` value if the text is equal or both read as the same number.
bool cell_matches(const std::string& cell, const std::string& value) {
  if (cell == value) return true;
  char* end_cell = nullptr;
  char* end_value = nullptr;
  const double a = std::strtod(cell.c_str(), &end_cell);
  const double b = std::strtod(value.c_str(), &end_value);
  return end_cell != cell.c_str() && *end_cell == '\0' && end_value != value.c_str() && *end_value == '\0' && a == b;
}

}  // namespace

MeasuredData select_curves(const CsvTable& t, const DataSelection& sel) {
  MeasuredData d;
  d.file = t.file;
  d.x_name = sel.x;
  d.y_name = sel.y;
  d.condition_names = sel.conditions;
  const std::size_t cx = t.column(sel.x, sel.key + ".x"), cy = t.column(sel.y, sel.key + ".y");
  std::vector<std::size_t> cc;
  for (const auto& c : sel.conditions) cc.push_back(t.column(c, sel.key + ".conditions"));
  std::vector<std::pair<std::size_t, std::vector<std::string>>> filters;
  for (const auto& [col, values] : sel.where) filters.emplace_back(t.column(col, sel.key + ".where." + col), values);
  const bool sigma_col = !sel.sigma_column.empty();
  const std::size_t cs = sigma_col ? t.column(sel.sigma_column, sel.key + ".sigma") : 0;
  if (!sigma_col && !(sel.sigma_absolute > 0.0 || sel.sigma_relative > 0.0))
    throw InputError(t.file, sel.key + ".sigma", 0, 0,
                     "no uncertainty given: name a sigma column or an absolute and/or relative uncertainty");

  std::map<std::vector<double>, std::size_t> index;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (std::any_of(filters.begin(), filters.end(), [&](const auto& f) {
          return std::none_of(f.second.begin(), f.second.end(),
                              [&](const std::string& v) { return cell_matches(t.rows[r][f.first], v); });
        }))
      continue;
    const double x = number(t, r, cx);
    if (x < sel.x_min || x > sel.x_max) continue;
    std::vector<double> cond;
    for (const auto c : cc) cond.push_back(number(t, r, c));
    auto [it, added] = index.emplace(cond, d.curves.size());
    if (added) {
      MeasuredCurve curve;
      curve.conditions = cond;
      for (std::size_t k = 0; k < cond.size(); ++k) {
        std::ostringstream label;
        label << (k ? ", " : "") << sel.conditions[k] << "=" << cond[k];
        curve.label += label.str();
      }
      if (curve.label.empty()) curve.label = "all";
      d.curves.push_back(curve);
    }
    MeasuredCurve& curve = d.curves[it->second];
    const double y = number(t, r, cy);
    double sigma = sigma_col ? number(t, r, cs) : 0.0;
    sigma = std::hypot(sigma, std::hypot(sel.sigma_absolute, sel.sigma_relative * std::abs(y)));
    if (!(sigma > 0.0))
      throw InputError(t.file, sel.key + ".sigma", t.lines[r], 0, "the uncertainty of this point is not positive");
    curve.x.push_back(x);
    curve.y.push_back(y);
    curve.sigma.push_back(sigma);
  }
  if (d.curves.empty()) throw InputError(t.file, sel.key, 0, 0, "the selection keeps no rows of the data");
  for (auto& c : d.curves) {
    std::vector<std::size_t> order(c.x.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.x[a] < c.x[b]; });
    MeasuredCurve sorted = c;
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted.x[k] = c.x[order[k]];
      sorted.y[k] = c.y[order[k]];
      sorted.sigma[k] = c.sigma[order[k]];
    }
    c = std::move(sorted);
  }
  return d;
}

}  // namespace ballast::io
