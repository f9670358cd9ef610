#pragma once
// The cache key of one simulation in `ballast calibrate` and `ballast loop`: a stable hash
// (std::hash is not stable across builds) of what decides the run's result.

#include "engine/scenario/spec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ballast::io {

/// FNV-1a, 64 bit, continuing from `h`.
std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull);

/// 16 hex digits of the hash of `tag`, the scenario text, its overrides in order and the MPI rank
/// count (a specimen settles differently at another rank count, so that is another run).
std::string run_hash(const std::string& tag, const std::string& scenario_text,
                     const std::vector<std::string>& overrides, int ranks);

/// The files a parsed scenario reads besides itself (cluster templates, LAMMPS data, STL meshes),
/// in a fixed order, without repeats.
std::vector<std::string> referenced_files(const spec::Scenario& sc);

/// The scenario text followed by the name and content of every file it reads, so that a cache
/// keyed on it misses when a template or mesh changes and the scenario text does not.
std::string scenario_inputs_text(const std::string& scenario_text, const spec::Scenario& sc);

}  // namespace ballast::io
