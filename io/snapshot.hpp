#pragma once
// Partitioned HDF5 snapshots: every rank writes its own file per snapshot,
// RUN_DIR/snapshots/step_NNNNNNNNN/rank_RRRR.h5, with no gather. Each file is written under a
// temporary name, flushed, closed and then renamed, so a killed run leaves every earlier
// snapshot intact. Layout and reasons: io/README.md.

#include "engine/scenario/runner.hpp"
#include "engine/system/system_state.hpp"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace ballast::io {

/// Version of the snapshot layout, written as attribute `format_version`.
inline constexpr std::int64_t snapshot_format_version = 1;

/// A snapshot or merged file that is missing, truncated, corrupt or inconsistent.
class SnapshotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Hash (FNV-1a 64, hex) of the scenario text and its overrides, to tie files to one scenario.
std::string scenario_hash(const spec::Scenario& scenario);
/// Engine version and the git revision the build was configured from ("unknown" outside git).
std::string engine_version();
std::string git_revision();

/// RUN_DIR/snapshots/step_NNNNNNNNN.
std::filesystem::path snapshot_step_dir(const std::filesystem::path& run_dir, std::int64_t step);
/// STEP_DIR/rank_RRRR.h5.
std::filesystem::path snapshot_rank_file(const std::filesystem::path& step_dir, int rank);

/// The root attributes of one rank file (or of a merged file, with rank = -1).
struct SnapshotHeader {
  std::int64_t step = 0;
  double time = 0.0;
  std::int64_t cycle = 0;
  int rank = 0;
  int ranks = 1;
  std::string scenario_hash;
  std::string engine_version;
  std::string git_revision;
  std::int64_t spheres = 0;        ///< in this file
  std::int64_t bonds = 0;
  std::int64_t breaks = 0;
  std::int64_t total_spheres = 0;  ///< over all ranks (merge checks the files add up)
  std::int64_t total_bonds = 0;
  std::int64_t total_breaks = 0;
};

/// Writes this rank's snapshot of `system` into `step_dir` (created if needed) and returns the
/// file. Collective: one small sum of counts over ranks. Refuses an existing rank file.
/// `progress` (stage and steps into it) lets a restart continue mid-stage.
std::filesystem::path write_snapshot(const System& system, const spec::Scenario& scenario,
                                     const std::filesystem::path& step_dir, const StageProgress* progress = nullptr);

/// Reads one rank file completely into `state` and the stage position into `at`.
void read_snapshot_state(const std::filesystem::path& file, RestoredState& state, ResumePoint& at);

/// Reads the snapshot directory `step_dir` for rank `rank` of a restart of `scenario` at `ranks`
/// ranks: the rank count and scenario hash must match (errors name the file). The state holds
/// every rank's spheres, bonds and histories (the halo keeps this rank's part) and this rank's
/// break log. With `branch` the snapshot may come from another scenario that agrees with this
/// one up to the stage the snapshot is in (scenario_branch.hpp).
void read_restart(const std::filesystem::path& step_dir, int rank, int ranks, const spec::Scenario& scenario,
                  RestoredState& state, ResumePoint& at, bool branch = false);

/// Reads and checks the header of a rank or merged file; throws SnapshotError naming the file.
SnapshotHeader read_snapshot_header(const std::filesystem::path& file);

/// A RunObserver writing a snapshot every `output.snapshot_every` steps and at the run's end,
/// timing each one.
class SnapshotWriter final : public RunObserver {
 public:
  /// `overwrite` lets the writer remove snapshots of an earlier run in `run_dir` (and says so);
  /// without it an existing snapshot directory stops the run.
  SnapshotWriter(const spec::Scenario& scenario, std::filesystem::path run_dir, bool overwrite, bool quiet);
  void run_started(const System& system) override;
  void step_done(const System& system, const StageProgress& progress) override;
  /// A signal stopped the run: the last completed step is written, so it can be continued.
  void run_interrupted(const System& system, const StageProgress& progress) override;
  /// The end of the last stage is written too, wherever it falls between the regular steps, so
  /// the report and the merge see the state the run ended in.
  void stage_finished(const System& system, const StageProgress& progress, bool criterion_met) override;
  void run_finished(const System& system) override;

  /// Snapshots written by this rank, and the wall-clock seconds this rank spent on them.
  [[nodiscard]] std::int64_t written() const { return written_; }
  [[nodiscard]] double seconds() const { return seconds_; }

 private:
  void write(const System& system, const StageProgress& progress);

  const spec::Scenario& scenario_;
  std::filesystem::path run_dir_;
  bool overwrite_;
  bool quiet_;
  std::int64_t written_ = 0;
  std::int64_t last_step_ = -1;
  double seconds_ = 0.0;
  double bytes_ = 0.0;
};

/// Forwards every event to several observers, in the order they were added.
class ObserverFanOut final : public RunObserver {
 public:
  void add(RunObserver& observer) { observers_.push_back(&observer); }
  void run_started(const System& s) override {
    for (auto* o : observers_) o->run_started(s);
  }
  void stage_started(const System& s, const StageProgress& p) override {
    for (auto* o : observers_) o->stage_started(s, p);
  }
  void step_done(const System& s, const StageProgress& p) override {
    for (auto* o : observers_) o->step_done(s, p);
  }
  void stage_finished(const System& s, const StageProgress& p, bool met) override {
    for (auto* o : observers_) o->stage_finished(s, p, met);
  }
  void run_interrupted(const System& s, const StageProgress& p) override {
    for (auto* o : observers_) o->run_interrupted(s, p);
  }
  void run_finished(const System& s) override {
    for (auto* o : observers_) o->run_finished(s);
  }

 private:
  std::vector<RunObserver*> observers_;
};

}  // namespace ballast::io
