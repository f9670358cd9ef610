#pragma once
// A CSV file read as named columns of text, with numeric access (the run's timeseries.csv,
// breaks.csv, porosity.csv, bodies.csv).

#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io::report {

/// A header row and the data rows of a CSV file (no quoting: the run's files need none).
class CsvTable {
 public:
  /// Reads `file`; throws std::runtime_error naming the file (and line) if it is missing or a
  /// row has another number of fields than the header.
  static CsvTable read(const std::filesystem::path& file);
  /// Builds a table from text (tests).
  static CsvTable parse(const std::string& text, const std::string& name);

  [[nodiscard]] std::size_t rows() const { return cells_.size(); }
  [[nodiscard]] bool has(const std::string& column) const { return index_of(column) >= 0; }
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }
  /// The text of column `column` in row `row`.
  [[nodiscard]] const std::string& text(std::size_t row, const std::string& column) const;
  /// The number in column `column`, row `row`; throws naming the file, line and column if not one.
  [[nodiscard]] double number(std::size_t row, const std::string& column) const;
  /// The whole column as numbers.
  [[nodiscard]] std::vector<double> numbers(const std::string& column) const;

 private:
  [[nodiscard]] int index_of(const std::string& column) const;
  [[nodiscard]] int require(const std::string& column) const;
  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
};

}  // namespace ballast::io::report
