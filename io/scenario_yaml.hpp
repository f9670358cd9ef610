#pragma once
// The scenario file reader: YAML text -> validated spec::Scenario, in one pass, before anything
// runs. The schema is documented in scenarios/README.md.

#include "engine/scenario/spec.hpp"

#include <string>
#include <vector>

namespace ballast::io {

/// Parses and validates a scenario. `file_name` is used in messages and to resolve relative
/// file paths (STL meshes, LAMMPS data). `overrides` are `key.path=value` strings applied to the
/// YAML tree first, in order. Throws InputError on any problem.
spec::Scenario parse_scenario(const std::string& yaml_text, const std::string& file_name,
                              const std::vector<std::string>& overrides = {});

/// Reads the file at `path` and parses it as with parse_scenario; a missing or unreadable file
/// is an InputError naming it.
spec::Scenario load_scenario(const std::string& path,
                             const std::vector<std::string>& overrides = {});

}  // namespace ballast::io
