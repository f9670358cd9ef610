#pragma once
// The error every input reader throws: it names the file, the key path, the line, and what was
// expected, so a user can fix the input without reading the source.

#include <stdexcept>
#include <string>

namespace ballast::io {

/// Bad input: a file that cannot be read, a missing or unknown key, a value of the wrong kind.
class InputError : public std::runtime_error {
 public:
  /// `line` and `column` are 1-based; 0 means unknown.
  InputError(std::string file, std::string key, int line, int column, std::string problem);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string file_, key_;
  int line_, column_;
  std::string problem_;
};

/// The whole text of the input file at `path`; an InputError naming the file and `what` it is
/// ("calibration file", ...) if it is missing or cannot be read.
std::string read_input_text(const std::string& path, const std::string& what);

}  // namespace ballast::io
