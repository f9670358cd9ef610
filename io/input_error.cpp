#include "io/input_error.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

namespace ballast::io {
namespace {

std::string format_message(const std::string& file, const std::string& key, int line, int column,
                           const std::string& problem) {
  // Built by appending: GCC 12 reports a false -Wrestrict on operator+ chains here.
  std::string msg;
  msg.append(file.empty() ? std::string_view("<input>") : std::string_view(file));
  if (line > 0) {
    msg.append(":").append(std::to_string(line));
    if (column > 0) msg.append(":").append(std::to_string(column));
  }
  msg.append(": ");
  if (!key.empty()) msg.append("key '").append(key).append("': ");
  msg.append(problem);
  return msg;
}

}  // namespace

InputError::InputError(std::string file, std::string key, int line, int column, std::string problem)
    : std::runtime_error(format_message(file, key, line, column, problem)),
      file_(std::move(file)),
      key_(std::move(key)),
      line_(line),
      column_(column),
      problem_(std::move(problem)) {}

std::string read_input_text(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "", 0, 0, "cannot read the " + what + ": no such file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path, "", 0, 0, "error while reading the " + what);
  return text.str();
}

}  // namespace ballast::io
