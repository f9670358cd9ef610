#include "io/input_error.hpp"

namespace ballast::io {
namespace {

std::string format_message(const std::string& file, const std::string& key, int line, int column,
                           const std::string& problem) {
  std::string msg = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    msg += ":" + std::to_string(line);
    if (column > 0) msg += ":" + std::to_string(column);
  }
  msg += ": ";
  if (!key.empty()) msg += "key '" + key + "': ";
  msg += problem;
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

}  // namespace ballast::io
