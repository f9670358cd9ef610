#include "io/report/csv_table.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ballast::io::report {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

CsvTable CsvTable::read(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string());
}

CsvTable CsvTable::parse(const std::string& text, const std::string& name) {
  CsvTable t;
  t.name_ = name;
  std::istringstream in(text);
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (t.header_.empty()) {
      t.header_ = split(line);
      continue;
    }
    std::vector<std::string> cells = split(line);
    if (cells.size() != t.header_.size())
      throw std::runtime_error(name + ":" + std::to_string(number) + ": " + std::to_string(cells.size()) +
                               " fields, the header has " + std::to_string(t.header_.size()));
    t.cells_.push_back(std::move(cells));
  }
  if (t.header_.empty()) throw std::runtime_error(name + ": empty (no header row)");
  return t;
}

int CsvTable::index_of(const std::string& column) const {
  const auto it = std::find(header_.begin(), header_.end(), column);
  return it == header_.end() ? -1 : static_cast<int>(it - header_.begin());
}

int CsvTable::require(const std::string& column) const {
  const int k = index_of(column);
  if (k < 0) throw std::runtime_error(name_ + ": no column '" + column + "'");
  return k;
}

const std::string& CsvTable::text(std::size_t row, const std::string& column) const {
  return cells_.at(row)[static_cast<std::size_t>(require(column))];
}

double CsvTable::number(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw std::runtime_error(name_ + ": data row " + std::to_string(row + 1) + ", column '" + column + "': '" + s +
                             "' is not a number");
  return v;
}

std::vector<double> CsvTable::numbers(const std::string& column) const {
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < rows(); ++r) out[r] = number(r, column);
  return out;
}

}  // namespace ballast::io::report
