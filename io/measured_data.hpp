#pragma once
// Measured data for `ballast loop`: a CSV table (lines starting with '#' are comments; the first
// other line names the columns), filtered by column values and grouped into curves, one per
// combination of test conditions.

#include <map>
#include <string>
#include <vector>

namespace ballast::io {

/// A CSV table of named columns; cells kept as text so condition columns may be words.
struct CsvTable {
  std::string file;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  ///< 1-based file line of each row, for messages

  /// Index of a column; throws InputError naming the file and the known columns.
  [[nodiscard]] std::size_t column(const std::string& name, const std::string& key) const;
};

/// Reads a CSV file; an unreadable file, a ragged row or a missing header is an InputError.
CsvTable read_csv(const std::string& path);

/// One measured curve: the condition values it was measured at and its points.
struct MeasuredCurve {
  std::vector<double> conditions;  ///< in MeasuredData::condition_names order
  std::vector<double> x, y, sigma;
  bool held_out = false;           ///< kept out of the calibration, for testing
  /// "f_Hz=5, sigma3_kPa=30" style label.
  std::string label;
};

/// How to read curves out of a table.
struct DataSelection {
  std::string x, y;                          ///< column names
  std::vector<std::string> conditions;       ///< condition columns (numeric)
  /// Keep rows whose column equals one of the values (numbers compare as numbers: 5 = 5.0).
  std::map<std::string, std::vector<std::string>> where;
  std::string sigma_column;                  ///< per-point uncertainty column (optional)
  double sigma_absolute = 0.0;               ///< or an absolute uncertainty
  double sigma_relative = 0.0;               ///< plus a relative one (of |y|)
  double x_min = -1e300, x_max = 1e300;      ///< keep points with x in [x_min, x_max]
  std::string key = "data";                  ///< key path of the selection, for messages
};

/// Measured curves with their conditions.
struct MeasuredData {
  std::string file;
  std::string x_name, y_name;
  std::vector<std::string> condition_names;
  std::vector<MeasuredCurve> curves;
};

/// Filters and groups the table into curves (sorted by x); numbers that do not parse, a missing
/// uncertainty or an empty selection are InputErrors with file, column and line.
MeasuredData select_curves(const CsvTable& table, const DataSelection& selection);

}  // namespace ballast::io
