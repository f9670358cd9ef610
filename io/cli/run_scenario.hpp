#pragma once
// One in-process `ballast run` of a loaded scenario on every rank of MPI_COMM_WORLD: the run
// path of the `run` command, reusable by `calibrate` (and `loop`), returning the measure metrics.

#include "engine/scenario/measure.hpp"
#include "engine/scenario/spec.hpp"

#include <csignal>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ballast::cli {

/// How to run: where the files go, and the run command's flags.
struct RunRequest {
  std::string directory;    ///< output directory (created; refused if it holds files, unless overwrite)
  bool overwrite = false;
  bool quiet = false;       ///< no progress lines, summaries or measure line
  std::string restart;      ///< snapshot directory to continue from (empty: a fresh run)
  bool branch = false;      ///< the snapshot may come from a scenario that differs after its stage
  const volatile std::sig_atomic_t* stop_flag = nullptr;  ///< a signal handler's flag, or null
  /// Stop once the run reaches this step (-1: run to the end), as a stop signal does: the last
  /// snapshot is written there and the run continues from it with --restart.
  std::int64_t stop_at_step = -1;
};

/// What a run reports, identical on every rank.
struct RunReport {
  bool stopped = false;           ///< stopped early by the stop flag or at stop_at_step
  bool stopped_at_step = false;   ///< stopped at RunRequest::stop_at_step
  std::int64_t step = 0;          ///< the step the run ended at
  bool measured = false;          ///< the scenario has a measure block
  bool measure_complete = false;  ///< its stage ran to the end
  std::vector<std::pair<std::string, double>> metrics;  ///< SpecimenResult::metrics() (rank 0's)
  SpecimenResult result;           ///< the same as a struct (this rank's; identical on all ranks)
  std::vector<CurvePoint> curve;   ///< the measured stage's curve (identical on all ranks)
};

/// Builds and runs `scenario` (collective over MPI_COMM_WORLD). Throws std::runtime_error for a
/// refused output directory or a failed build/restart, UnsafeTimestep for an unsafe step.
RunReport run_scenario(const spec::Scenario& scenario, const RunRequest& request);

}  // namespace ballast::cli
