#include "cli_commands.hpp"

#include "decomposition/mpi_halo.hpp"
#include "decomposition/mpi_reducer.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/input_error.hpp"
#include "io/measure_output.hpp"
#include "io/run_output.hpp"
#include "io/scenario_sources.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"
#include "io/snapshot_merge.hpp"
#include "engine/system/system_state.hpp"

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <memory>
#include <cstdio>
#include <stdexcept>

namespace ballast::cli {
namespace {

constexpr const char* usage_text =
    "usage:\n"
    "  ballast run SCENARIO.yaml [--set key.path=value]... [--output DIR] [--overwrite] [--quiet]\n"
    "              [--restart RUN_DIR/snapshots/step_NNNNNNNNN]\n"
    "  ballast check SCENARIO.yaml [--set key.path=value]...\n"
    "  ballast merge RUN_DIR [--overwrite]\n"
    "  ballast version\n"
    "\n"
    "  --set      override any scenario value, e.g. --set contacts.0.friction=0.3 or\n"
    "             --set walls.top.motion.velocity=[0,0,-0.01] (lists by index or by name)\n"
    "  --output   output directory (default: the scenario's output.directory)\n"
    "  --restart  continue from a snapshot of the same scenario and overrides; at the rank count\n"
    "             that wrote it the continuation is bit-identical, at another it agrees within\n"
    "             the 1-vs-N-rank tolerance\n"
    "  --overwrite  replace the files of an earlier run in the output directory (merge: earlier\n"
    "             merged files)\n"
    "  merge      checks the per-rank snapshots of RUN_DIR/snapshots and writes one file per step\n"
    "             (and an XDMF file for ParaView) to RUN_DIR/merged\n";

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int) { stop_signal = 1; }

/// Options shared by the sub-commands.
struct Options {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string output;
  std::string restart;
  bool overwrite = false;
  bool quiet = false;
};

Options parse_options(const std::vector<std::string>& args, bool allow_run_flags) {
  Options o;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&](const char* flag) {
      if (k + 1 >= args.size()) throw std::invalid_argument(std::string(flag) + " needs a value");
      return args[++k];
    };
    if (a == "--set") o.overrides.push_back(value("--set"));
    else if (a.rfind("--set=", 0) == 0) o.overrides.push_back(a.substr(6));
    else if (allow_run_flags && a == "--output") o.output = value("--output");
    else if (allow_run_flags && a == "--overwrite") o.overwrite = true;
    else if (allow_run_flags && a == "--restart") o.restart = value("--restart");
    else if (allow_run_flags && a == "--quiet") o.quiet = true;
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'\n" + usage_text);
    else if (o.scenario.empty()) o.scenario = a;
    else throw std::invalid_argument("more than one scenario file given ('" + o.scenario + "', '" + a + "')");
  }
  if (o.scenario.empty()) throw std::invalid_argument(std::string("no scenario file given\n") + usage_text);
  return o;
}

spec::Scenario load(const Options& o) {
  spec::Scenario sc = io::load_scenario(o.scenario, o.overrides);
  io::resolve_file_sources(sc);
  return sc;
}

/// Builds the system, reporting builder errors against the scenario file.
void build(const spec::Scenario& sc, System& system) {
  try {
    build_system(sc, system);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(sc.source_file + ": " + e.what());
  }
}

int run_check(const std::vector<std::string>& args) {
  const Options o = parse_options(args, false);
  const spec::Scenario sc = load(o);
  System system;
  build(sc, system);
  system.settings.dt = 0.0;
  system.prepare();
  std::printf("%s: OK: scenario '%s', %zu materials, %zu spheres, %zu walls, %zu stages, critical time step %.4g s\n",
              sc.source_file.c_str(), sc.name.c_str(), sc.materials.size(), system.particles.n_owned,
              system.walls.size(), sc.stages.size(), system.critical_timestep());
  return 0;
}

int run_run(const std::vector<std::string>& args) {
  const Options o = parse_options(args, true);
  const mpi::MpiReducer world;
  const spec::Scenario sc = load(o);
  System system;
  build(sc, system);
  mpi::DecompositionSettings ds;
  ds.method = sc.decomposition.method == spec::Decomposition::Method::metis ? mpi::PartitionMethod::metis
                                                                           : mpi::PartitionMethod::bisection;
  ds.rebalance_threshold = sc.decomposition.rebalance_threshold;
  ds.rebalance_every = static_cast<int>(sc.decomposition.rebalance_every);
  mpi::MpiHalo halo(MPI_COMM_WORLD, ds);
  system.set_halo(&halo);
  const std::string dir = o.output.empty() ? sc.output.directory : o.output;
  if (!o.restart.empty()) {
    // --overwrite would delete the snapshots being restarted from.
    std::error_code ec;
    const auto from = std::filesystem::weakly_canonical(o.restart, ec);
    const auto out = std::filesystem::weakly_canonical(dir, ec);
    const auto rel = from.lexically_relative(out);
    if (!rel.empty() && rel.native().rfind("..", 0) != 0)
      throw std::invalid_argument("--restart " + o.restart + " lies inside the output directory " + dir +
                                  "; write the continued run elsewhere with --output DIR");
  }
  // Checked on rank 0 and agreed by all: a refusal on rank 0 alone would leave the others waiting.
  std::string refused;
  if (world.rank() == 0) {
    try {
      io::prepare_output_directory(dir, o.overwrite);
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (world.any(!refused.empty())) throw std::runtime_error(world.rank() == 0 ? refused : "output directory refused by rank 0");

  ScenarioRunner runner(sc, system);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  runner.watch_stop_flag(&stop_signal);
  io::RunOutput output(sc, dir, o.quiet);
  io::SnapshotWriter snapshots(sc, dir, o.overwrite, o.quiet);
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
  if (o.restart.empty()) {
    runner.prepare();
    runner.run(observers);
  } else {
    RestoredState state;
    ResumePoint at;
    std::string failure;
    try {
      io::read_restart(o.restart, world.rank(), world.size(), sc, state, at);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (world.any(!failure.empty())) throw std::runtime_error(failure.empty() ? "restart failed on another rank" : failure);
    system.restore(state);
    if (world.rank() == 0 && !o.quiet)
      std::printf("restart: from %s at step %lld, stage %zu ('%s') after %lld of its steps\n", o.restart.c_str(),
                  static_cast<long long>(system.step), at.progress.index + 1, sc.stages[at.progress.index].name.c_str(),
                  static_cast<long long>(at.progress.steps));
    runner.resume(observers, at);
  }
  if (probe && world.rank() == 0) {
    io::write_measure(dir, sc, *probe);
    if (!o.quiet)
      std::printf("measure: %s%s -> %s/measure.csv, result.json\n", io::measure_summary(probe->result()).c_str(),
                  probe->finished() ? "" : " (stage not finished)", dir.c_str());
  }
  // Communication per rank (collective), for the weak-scaling check and the summary.
  const auto& hs = halo.stats();
  const double steps = std::max<double>(1.0, static_cast<double>(system.step));
  const double bytes = static_cast<double>(hs.ghost_bytes + hs.exchange_bytes) / steps;
  const double bytes_max = world.max(bytes);
  const double bytes_min = world.min(bytes);
  const double owned_max = world.max(static_cast<double>(system.particles.n_owned));
  const double owned_min = world.min(static_cast<double>(system.particles.n_owned));
  if (world.rank() == 0 && !o.quiet) {
    std::printf("decomposition: %d rank(s), %lld exchanges, %lld repartitions, work imbalance %.3f, owned spheres "
                "%.0f..%.0f per rank, %lld spheres migrated by rank 0, sent %.4g..%.4g bytes/step per rank\n",
                world.size(), static_cast<long long>(hs.exchanges), static_cast<long long>(hs.repartitions),
                hs.imbalance, owned_min, owned_max, static_cast<long long>(hs.migrated), bytes_min, bytes_max);
  }
  if (runner.stopped()) {
    std::fprintf(stderr, "ballast: stopped by signal at step %lld\n", static_cast<long long>(system.step));
    return 130;
  }
  return 0;
}

/// `ballast merge RUN_DIR`: serial, on rank 0 only (the other ranks of an mpirun have nothing to do).
int run_merge(const std::vector<std::string>& args) {
  std::string dir;
  bool overwrite = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    if (args[k] == "--overwrite") overwrite = true;
    else if (!args[k].empty() && args[k][0] == '-') throw std::invalid_argument("unknown option '" + args[k] + "'\n" + usage_text);
    else if (dir.empty()) dir = args[k];
    else throw std::invalid_argument("more than one run directory given");
  }
  if (dir.empty()) throw std::invalid_argument(std::string("no run directory given\n") + usage_text);
  const mpi::MpiReducer world;
  if (world.rank() != 0) return 0;
  const io::MergeReport report = io::merge_run(dir, overwrite);
  for (const auto& m : report.merged)
    std::printf("merged step %lld: %d rank file(s), %lld spheres, %lld bonds, %lld break events -> %s (+ %s)\n",
                static_cast<long long>(m.step), m.ranks, static_cast<long long>(m.spheres),
                static_cast<long long>(m.bonds), static_cast<long long>(m.breaks), m.h5.c_str(),
                m.xdmf.filename().c_str());
  for (const auto& p : report.problems) std::fprintf(stderr, "ballast merge: %s\n", p.c_str());
  return report.problems.empty() ? 0 : 1;
}

}  // namespace

int dispatch(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    std::fputs(usage_text, args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "version" || args[0] == "--version") {
    std::printf("ballast 0.1.0\n");
    return 0;
  }
  try {
    if (args[0] == "run") return run_run(args);
    if (args[0] == "check") return run_check(args);
    if (args[0] == "merge") return run_merge(args);
  } catch (const io::InputError& e) {
    std::fprintf(stderr, "ballast: %s\n", e.what());
    return 2;
  } catch (const UnsafeTimestep& e) {
    std::fprintf(stderr, "ballast: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "ballast: unknown command '%s'\n%s", args[0].c_str(), usage_text);
  return 2;
}

}  // namespace ballast::cli
