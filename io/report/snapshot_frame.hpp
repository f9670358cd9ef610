#pragma once
// One snapshot step of a run read whole, from either form: the per-rank files of
// RUN_DIR/snapshots/step_NNNNNNNNN/ or the merged RUN_DIR/merged/step_NNNNNNNNN.h5.

#include "engine/bond/bond_store.hpp"
#include "engine/core/particles.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ballast::io::report {

/// Where one snapshot step can be read.
struct SnapshotRef {
  std::int64_t step = 0;
  std::filesystem::path path;  ///< a step directory of rank files or a merged .h5 file
  bool merged = false;
};

/// Every snapshot step of a run, by step; a step present in both forms is read from the merged file.
std::vector<SnapshotRef> list_snapshots(const std::filesystem::path& run_dir);

/// The state of the whole model at one step.
struct SnapshotFrame {
  std::int64_t step = 0;
  double time = 0.0;
  Particles spheres;  ///< all spheres, by ID
  BondStore bonds;    ///< all bonds (with state and broken flag) and the break events of every rank
  std::vector<std::pair<ParticleId, ParticleId>> contacts;  ///< sphere pairs with a contact history
  std::string scenario_text;
  std::string scenario_file;  ///< the path the run was started with (rank files only)
  std::vector<std::string> overrides;
  /// Index of sphere `id` in `spheres`, or -1.
  [[nodiscard]] std::int64_t index_of(ParticleId id) const;
};

/// The scenario a snapshot was written for: its text, the path it was run from and the overrides.
struct ScenarioSource {
  std::string text, file;
  std::vector<std::string> overrides;
};
/// Reads only the scenario of a snapshot step (its first file).
ScenarioSource read_scenario_source(const SnapshotRef& ref);

/// Reads one step; throws std::runtime_error naming the file at fault.
SnapshotFrame read_frame(const SnapshotRef& ref);

}  // namespace ballast::io::report
