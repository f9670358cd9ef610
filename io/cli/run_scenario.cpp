#include "io/cli/run_scenario.hpp"

#include "decomposition/mpi_halo.hpp"
#include "decomposition/mpi_reducer.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "engine/system/system_state.hpp"
#include "io/measure_output.hpp"
#include "io/run_output.hpp"
#include "io/snapshot.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace ballast::cli {
namespace {

/// Builds the system, reporting builder errors against the scenario file.
void build(const spec::Scenario& sc, System& system) {
  try {
    build_system(sc, system);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(sc.source_file + ": " + e.what());
  }
}

/// Rank 0's metric values to every rank (the names are the fixed SpecimenResult order).
void share_metrics(const mpi::MpiReducer& world, std::vector<std::pair<std::string, double>>& metrics) {
  std::vector<char> bytes(metrics.size() * sizeof(double));
  for (std::size_t k = 0; k < metrics.size(); ++k) std::memcpy(bytes.data() + k * sizeof(double), &metrics[k].second, sizeof(double));
  world.broadcast(bytes);
  for (std::size_t k = 0; k < metrics.size(); ++k) std::memcpy(&metrics[k].second, bytes.data() + k * sizeof(double), sizeof(double));
}

/// Stops the run when it reaches a given step (--stop-at-step). Every rank sees the same step, so
/// all stop together, and the runner then writes its last snapshot as on a stop signal.
class StopAtStep final : public RunObserver {
 public:
  StopAtStep(ScenarioRunner& runner, std::int64_t step) : runner_(runner), step_(step) {}
  void step_done(const System& system, const StageProgress&) override {
    if (system.step >= step_) runner_.request_stop();
  }

 private:
  ScenarioRunner& runner_;
  std::int64_t step_;
};

}  // namespace

RunReport run_scenario(const spec::Scenario& sc, const RunRequest& req) {
  const mpi::MpiReducer world;
  System system;
  build(sc, system);
  mpi::DecompositionSettings ds;
  ds.method = sc.decomposition.method == spec::Decomposition::Method::metis ? mpi::PartitionMethod::metis
                                                                           : mpi::PartitionMethod::bisection;
  ds.rebalance_threshold = sc.decomposition.rebalance_threshold;
  ds.rebalance_every = static_cast<int>(sc.decomposition.rebalance_every);
  ds.cut_axes = sc.decomposition.cut_axes;
  ds.cells_per_cutoff = static_cast<int>(sc.decomposition.cells_per_cutoff);
  mpi::MpiHalo halo(MPI_COMM_WORLD, ds);
  system.set_halo(&halo);
  const std::string& dir = req.directory;
  if (!req.restart.empty()) {
    // --overwrite would delete the snapshots being restarted from.
    std::error_code ec;
    const auto from = std::filesystem::weakly_canonical(req.restart, ec);
    const auto out = std::filesystem::weakly_canonical(dir, ec);
    const auto rel = from.lexically_relative(out);
    if (!rel.empty() && rel.native().rfind("..", 0) != 0)
      throw std::invalid_argument("--restart " + req.restart + " lies inside the output directory " + dir +
                                  "; write the continued run elsewhere with --output DIR");
  }
  // Checked on rank 0 and agreed by all: a refusal on rank 0 alone would leave the others waiting.
  std::string refused;
  if (world.rank() == 0) {
    try {
      io::prepare_output_directory(dir, req.overwrite);
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (world.any(!refused.empty())) throw std::runtime_error(world.rank() == 0 ? refused : "output directory refused by rank 0");

  if (req.stop_at_step >= 0 && sc.output.snapshot_every <= 0)
    throw std::invalid_argument(sc.source_file + ": --stop-at-step " + std::to_string(req.stop_at_step) +
                                " leaves no state to continue from: set output.snapshot_every > 0");
  ScenarioRunner runner(sc, system);
  if (req.stop_flag != nullptr) runner.watch_stop_flag(req.stop_flag);
  StopAtStep stop_at(runner, req.stop_at_step);
  io::RunOutput output(sc, dir, req.quiet);
  io::SnapshotWriter snapshots(sc, dir, req.overwrite, req.quiet);
  io::ObserverFanOut observers;
  observers.add(output);
  observers.add(snapshots);
  std::unique_ptr<SpecimenProbe> probe;
  if (sc.measure) {
    try {
      probe = std::make_unique<SpecimenProbe>(sc, system);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(sc.source_file + ": " + e.what());
    }
    observers.add(*probe);
  }
  // Last, so that the other observers have seen the step the run stops at.
  if (req.stop_at_step >= 0) observers.add(stop_at);
  std::int64_t first_step = system.step;  // where this process took the run up
  if (req.restart.empty()) {
    runner.prepare();
    runner.run(observers);
  } else {
    RestoredState state;
    ResumePoint at;
    std::string failure;
    try {
      io::read_restart(req.restart, world.rank(), world.size(), sc, state, at, req.branch);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (world.any(!failure.empty())) throw std::runtime_error(failure.empty() ? "restart failed on another rank" : failure);
    system.restore(state);
    // Clusters added by stages before the snapshot are not generated again: their records come
    // from the source run's bodies.csv (RUN_DIR/snapshots/step_N -> RUN_DIR/bodies.csv).
    std::filesystem::path snapshot(req.restart);
    if (!snapshot.has_filename()) snapshot = snapshot.parent_path();  // a trailing '/'
    const auto source_bodies = snapshot.parent_path().parent_path() / "bodies.csv";
    if (std::filesystem::exists(source_bodies))
      io::merge_body_records(system.body_records, io::read_body_table(source_bodies));
    first_step = system.step;
    if (req.stop_at_step >= 0 && system.step >= req.stop_at_step)
      throw std::invalid_argument("--stop-at-step " + std::to_string(req.stop_at_step) + ": the snapshot " +
                                  req.restart + " is already at step " + std::to_string(system.step));
    if (world.rank() == 0 && !req.quiet)
      std::printf("restart: from %s at step %lld, stage %zu ('%s') after %lld of its steps\n", req.restart.c_str(),
                  static_cast<long long>(system.step), at.progress.index + 1, sc.stages[at.progress.index].name.c_str(),
                  static_cast<long long>(at.progress.steps));
    runner.resume(observers, at);
  }
  RunReport report;
  if (probe) {
    report.measured = true;
    report.measure_complete = probe->finished();
    report.metrics = probe->result().metrics();
    report.result = probe->result();
    report.curve = probe->curve();
    share_metrics(world, report.metrics);
    if (world.rank() == 0) {
      io::write_measure(dir, sc, *probe);
      if (!req.quiet)
        std::printf("measure: %s%s -> %s/measure.csv, result.json\n", io::measure_summary(probe->result()).c_str(),
                    probe->finished() ? "" : " (stage not finished)", dir.c_str());
    }
  }
  // Communication per rank (collective), for the weak-scaling check and the summary.
  const auto& hs = halo.stats();
  // Per step this process ran: a restart's halo counted only those (not the snapshot's steps).
  const double steps = std::max<double>(1.0, static_cast<double>(system.step - first_step));
  const double bytes = static_cast<double>(hs.ghost_bytes + hs.exchange_bytes) / steps;
  const double bytes_max = world.max(bytes);
  const double bytes_min = world.min(bytes);
  const double owned_max = world.max(static_cast<double>(system.particles.n_owned));
  const double owned_min = world.min(static_cast<double>(system.particles.n_owned));
  if (world.rank() == 0 && !req.quiet) {
    std::printf("decomposition: %d rank(s), %lld exchanges, %lld repartitions, work imbalance %.3f, owned spheres "
                "%.0f..%.0f per rank, %lld spheres migrated by rank 0, sent %.4g..%.4g bytes/step per rank\n",
                world.size(), static_cast<long long>(hs.exchanges), static_cast<long long>(hs.repartitions),
                hs.imbalance, owned_min, owned_max, static_cast<long long>(hs.migrated), bytes_min, bytes_max);
  }
  report.stopped = runner.stopped();
  report.step = system.step;
  report.stopped_at_step = report.stopped && req.stop_at_step >= 0 && system.step == req.stop_at_step;
  return report;
}

}  // namespace ballast::cli
