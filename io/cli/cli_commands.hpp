#pragma once
// Sub-commands of the `ballast` executable.

#include <string>
#include <vector>

namespace ballast::cli {

/// Runs the sub-command named by args[0]; returns the process exit code.
int dispatch(const std::vector<std::string>& args);

}  // namespace ballast::cli
