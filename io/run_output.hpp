#pragma once
// What a run writes while it goes: the CSV time series, the bond-break log, progress lines with
// rate and ETA, and the closing performance summary.

#include "engine/scenario/runner.hpp"
#include "io/geocell_log.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io {

/// Creates `dir` for a new run. A directory that already holds files is refused (naming them)
/// unless `overwrite` is set, so no earlier result is lost without asking.
void prepare_output_directory(const std::filesystem::path& dir, bool overwrite);

/// Opens a run file for writing (runtime_error naming it when it cannot).
std::FILE* open_for_writing(const std::filesystem::path& file);

/// The time-series header: fixed columns, ten per wall (force, displacement, velocity, stress),
/// then one per porosity sphere and their mean.
std::vector<std::string> timeseries_columns(const std::vector<std::string>& wall_names, std::size_t porosity_columns);
/// Writes bodies.csv: one row per generated cluster body (ID, template index and name, sizes), so
/// post-processing can group a sphere's body by its template.
/// It is written at the run's start and again at each stage that adds particles.
void write_body_table(const std::filesystem::path& file, const std::vector<BodyRecord>& bodies);
/// Reads a table write_body_table wrote (as a report::CsvTable: errors name the file and line).
std::vector<BodyRecord> read_body_table(const std::filesystem::path& file);
/// Adds the records of `more` for bodies `records` does not list, ordered by body: a restart takes
/// the bodies its source run added in stages from the source's table.
void merge_body_records(std::vector<BodyRecord>& records, const std::vector<BodyRecord>& more);

/// Seconds left in a stage, from the time this process has spent on it and the fraction of it done
/// when the process took it up and now. A restart takes a stage up part-done, so the rate counts
/// only the fraction this process did; negative when no rate is known yet.
double stage_seconds_left(double elapsed, double fraction_at_start, double fraction_now);

/// CSV writer of one row per output step: step, time, stage, energies, counts, wall state.
class TimeSeriesWriter {
 public:
  /// `porosity_columns`: number of measurement spheres (a column each, then their mean).
  TimeSeriesWriter(const std::filesystem::path& file, const System& system, std::size_t porosity_columns = 0);
  ~TimeSeriesWriter();
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;
  void write(const System& system, const StageProgress& progress, const SystemStats& stats, const EnergyLedger& e,
             double ratio, const std::vector<double>& porosity = {});

 private:
  std::FILE* out_ = nullptr;
  std::filesystem::path path_;
  std::size_t porosity_columns_ = 0;
};

/// CSV writer of bond failures.
class BreakLogWriter {
 public:
  explicit BreakLogWriter(const std::filesystem::path& file);
  ~BreakLogWriter();
  BreakLogWriter(const BreakLogWriter&) = delete;
  BreakLogWriter& operator=(const BreakLogWriter&) = delete;
  /// Writes events (already ordered).
  void write(const std::vector<BreakEvent>& events);

 private:
  std::FILE* out_ = nullptr;
};

/// The observer a `ballast run` uses: files on rank 0, progress on rank 0's stdout.
class RunOutput final : public RunObserver {
 public:
  RunOutput(const spec::Scenario& scenario, const std::filesystem::path& dir, bool quiet);
  void run_started(const System& system) override;
  void stage_started(const System& system, const StageProgress& progress) override;
  void step_done(const System& system, const StageProgress& progress) override;
  void stage_finished(const System& system, const StageProgress& progress, bool met) override;
  void run_finished(const System& system) override;
  ~RunOutput() override;
  RunOutput(const RunOutput&) = delete;
  RunOutput& operator=(const RunOutput&) = delete;

 private:
  using Clock = std::chrono::steady_clock;
  void progress_line(const System& system, const StageProgress& progress);
  /// Reduces the statistics on every rank (collective), then rank 0 writes a row.
  void write_row(const System& system, const StageProgress& progress);
  /// Porosity in the scenario's measurement spheres (collective; empty without spheres).
  [[nodiscard]] std::vector<double> porosity_now(const System& system) const;

  const spec::Scenario& scenario_;
  std::filesystem::path dir_;
  bool quiet_;
  bool root_ = true;
  std::unique_ptr<TimeSeriesWriter> series_;
  std::unique_ptr<BreakLogWriter> breaks_;
  std::FILE* porosity_log_ = nullptr;  ///< porosity.csv: one row per stage end (rank 0)
  std::vector<bool> geocell_;           ///< per material; empty when the scenario has no geocell
  std::unique_ptr<GeocellLog> geocell_log_;  ///< geocell.csv: one row per stage end (rank 0)
  Clock::time_point run_start_, stage_start_, last_progress_;
  std::int64_t run_start_step_ = 0;
  std::int64_t run_start_rebuilds_ = 0;  // a restart's count includes the original run's
  double spheres_ = 0.0;  ///< global sphere count, for rates
  std::int64_t stage_start_step_ = 0;
  double stage_start_fraction_ = 0.0;  ///< the stage's fraction done when this process took it up
  std::size_t breaks_written_ = 0;  ///< this rank's events already sent to the log
  /// Gathers this rank's new break events to rank 0 (collective) and writes them in (step, IDs)
  /// order, so the log does not depend on the rank count.
  void write_breaks(const System& system);
};

}  // namespace ballast::io
