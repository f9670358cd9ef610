#pragma once
// `ballast merge`: checks the per-rank files of each snapshot step and combines them into one
// file per step (spheres by global ID, bonds by (a, b), break events by (step, a, b)) with an
// XDMF description beside it, so ParaView shows spheres as points and bonds as lines.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io {

/// One merged step.
struct MergedStep {
  std::int64_t step = 0;
  std::filesystem::path h5;    ///< RUN_DIR/merged/step_NNNNNNNNN.h5
  std::filesystem::path xdmf;  ///< the same name with .xmf
  std::int64_t spheres = 0;
  std::int64_t bonds = 0;
  std::int64_t breaks = 0;
  int ranks = 0;
};

/// What a whole-run merge did: the steps written and, per refused step, what was wrong.
struct MergeReport {
  std::vector<MergedStep> merged;
  std::vector<std::string> problems;  ///< one entry per refused step, naming files and faults
};

/// Checks and merges one step directory into `out_dir`. Throws SnapshotError listing every
/// missing, corrupt or inconsistent rank file; nothing is written then. An existing merged file
/// is refused unless `overwrite`.
MergedStep merge_step(const std::filesystem::path& step_dir, const std::filesystem::path& out_dir, bool overwrite);

/// Merges every step under RUN_DIR/snapshots into RUN_DIR/merged. Steps that fail are reported
/// in `problems` and skipped; the others are written. Throws if there are no snapshots at all.
MergeReport merge_run(const std::filesystem::path& run_dir, bool overwrite);

/// Writes the XDMF (2.0) file describing merged file `h5` (spheres as a polyvertex grid with
/// radius, velocity, ID, body and material; bonds as two-node polylines with a broken flag).
void write_xdmf(const std::filesystem::path& h5, const std::filesystem::path& xmf);

/// Shape of dataset `name` in HDF5 file `file` (used to check XDMF files against their data).
std::vector<std::uint64_t> dataset_shape(const std::filesystem::path& file, const std::string& name);

}  // namespace ballast::io
