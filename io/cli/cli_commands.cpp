#include "cli_commands.hpp"

#include "decomposition/mpi_reducer.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/calibrate.hpp"
#include "io/cli/run_scenario.hpp"
#include "io/loop.hpp"
#include "io/regress.hpp"
#include "io/report/report.hpp"
#include "io/input_error.hpp"
#include "io/run_output.hpp"
#include "io/scenario_sources.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot_merge.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace ballast::cli {
namespace {

constexpr const char* usage_text =
    "usage:\n"
    "  ballast run SCENARIO.yaml [--set key.path=value]... [--output DIR] [--overwrite] [--quiet]\n"
    "              [--restart RUN_DIR/snapshots/step_NNNNNNNNN [--branch]] [--stop-at-step N]\n"
    "  ballast check SCENARIO.yaml [--set key.path=value]...\n"
    "  ballast merge RUN_DIR [--overwrite]\n"
    "  ballast calibrate CALIBRATION.yaml [--output DIR] [--overwrite] [--quiet]\n"
    "  ballast loop LOOP.yaml --output DIR [--overwrite] [--quiet]\n"
    "  ballast regress SUITE.yaml [--output DIR] [--overwrite] [--update-references] [--only NAME]...\n"
    "              [--quiet]\n"
    "  ballast report RUN_DIR [--output DIR] [--overwrite] [--scenario FILE] [--sleeper NAME] [--area A]\n"
    "              [--geocell-material NAME] [--monotonic-stage NAME] [--cyclic-stage NAME]\n"
    "              [--sieves MM,MM,...] [--floor-z Z] [--section-y Y] [--section-half-width H]\n"
    "              [--last-fraction F]\n"
    "  ballast version\n"
    "\n"
    "  --set      override any scenario value, e.g. --set contacts.0.friction=0.3 or\n"
    "             --set walls.top.motion.velocity=[0,0,-0.01] (lists by index or by name)\n"
    "  --output   output directory (default: the scenario's output.directory)\n"
    "  --restart  continue from a snapshot of the same scenario and overrides; at the rank count\n"
    "             that wrote it the continuation is bit-identical, at another it agrees within\n"
    "             the 1-vs-N-rank tolerance\n"
    "  --branch   with --restart: the snapshot may come from another scenario that agrees with\n"
    "             this one up to the stage it was written in (later stages may differ)\n"
    "  --stop-at-step  stop when the run reaches step N (counted from the run's start, as the\n"
    "             snapshot names count): the last snapshot is written there, as on SIGTERM, and\n"
    "             the exit status is 0; --restart from it continues the same scenario\n"
    "  --overwrite  replace the files of an earlier run in the output directory (merge: earlier\n"
    "             merged files)\n"
    "  calibrate  searches the calibration file's scenario parameters to hit its measure targets;\n"
    "             every evaluation is a full run (on all ranks), cached in DIR/runs/ (a rerun with\n"
    "             --overwrite reuses them); writes DIR/calibration.csv, result.md, result.json\n"
    "  regress    runs the suite's cases (each a scenario on all ranks, into DIR/<case>/, default\n"
    "             DIR out/regress), compares their metrics with the stored references and writes\n"
    "             DIR/regress.md and regress.csv; exit code 0 only if every metric is within its\n"
    "             tolerance. --update-references rewrites the references file from this run (the\n"
    "             only way it is written); --only runs the named case(s)\n"
    "  report     the seed's outputs of a chamber run (stress-settlement and stiffness, settlement\n"
    "             and breakages vs N, breakages by layer and shape, fragments and PSD, porosity,\n"
    "             geocell strain, section displacements and force chains): CSV, Markdown, PNG\n"
    "             and VTK in RUN_DIR/report (or --output DIR)\n"
    "  merge      checks the per-rank snapshots of RUN_DIR/snapshots and writes one file per step\n"
    "             (and an XDMF file for ParaView) to RUN_DIR/merged\n";

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int) { stop_signal = 1; }

/// A positive step count given on the command line.
std::int64_t parse_step(const char* flag, const std::string& text) {
  std::size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n <= 0)
    throw std::invalid_argument(std::string(flag) + " needs a positive whole number of steps, not '" + text + "'");
  return n;
}

/// Options shared by the sub-commands.
struct Options {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string output;
  std::string restart;
  bool branch = false;
  std::int64_t stop_at_step = -1;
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
    else if (allow_run_flags && a == "--branch") o.branch = true;
    else if (allow_run_flags && a == "--stop-at-step") o.stop_at_step = parse_step("--stop-at-step", value("--stop-at-step"));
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
  const spec::Scenario sc = load(o);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  RunRequest req;
  req.directory = o.output.empty() ? sc.output.directory : o.output;
  req.overwrite = o.overwrite;
  req.quiet = o.quiet;
  req.restart = o.restart;
  req.branch = o.branch;
  if (o.branch && o.restart.empty()) throw std::invalid_argument("--branch needs --restart");
  req.stop_flag = &stop_signal;
  req.stop_at_step = o.stop_at_step;
  const RunReport report = run_scenario(sc, req);
  if (report.stopped_at_step) {
    std::fprintf(stderr, "ballast: stopped at step %lld (--stop-at-step)\n", static_cast<long long>(report.step));
    return 0;
  }
  if (report.stopped) {
    std::fprintf(stderr, "ballast: stopped by signal at step %lld\n", static_cast<long long>(report.step));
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

/// `ballast calibrate CALIBRATION.yaml`: every evaluation is an in-process run on all ranks.
int run_calibrate(const std::vector<std::string>& args) {
  std::string file;
  io::CalibrationSettings settings;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--overwrite") settings.overwrite = true;
    else if (a == "--quiet") settings.quiet = true;
    else if (a == "--output") {
      if (k + 1 >= args.size()) throw std::invalid_argument("--output needs a value");
      settings.output = args[++k];
    } else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'\n" + usage_text);
    else if (file.empty()) file = a;
    else throw std::invalid_argument("more than one calibration file given");
  }
  if (file.empty()) throw std::invalid_argument(std::string("no calibration file given\n") + usage_text);
  const mpi::MpiReducer world;
  const io::Calibration cal = io::load_calibration(file);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const io::ScenarioEvaluator evaluate = [](const spec::Scenario& sc, const std::string& run_dir) {
    RunRequest req;
    req.directory = run_dir;
    req.overwrite = true;  // an unfinished run left by an interrupted calibration is redone
    req.quiet = true;
    req.stop_flag = &stop_signal;
    const RunReport report = run_scenario(sc, req);
    io::ScenarioOutcome out;
    out.stopped = report.stopped;
    out.metrics = report.metrics;
    out.ok = report.measured && report.measure_complete && !report.stopped;
    if (!report.measure_complete) out.failure = "the measured stage did not finish";
    return out;
  };
  const io::CalibrationOutcome result = io::calibrate(cal, settings, world, evaluate);
  if (result.stopped) {
    std::fprintf(stderr, "ballast: calibration stopped by signal\n");
    return 130;
  }
  if (world.rank() == 0 && !settings.quiet) {
    const std::string dir = settings.output.empty() ? cal.output : settings.output;
    std::printf("calibrate: %s after %zu evaluations (%d cached, %d failed), objective %.4g\n",
                result.fit.stop_reason.c_str(), result.fit.history.size(), result.cached, result.failed,
                result.fit.objective);
    for (std::size_t i = 0; i < cal.parameters.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      std::printf("  %s = %.4g +- %.2g\n", cal.parameters[i].name.c_str(), result.fit.best[k],
                  result.fit.standard_error[k]);
    }
    std::printf("  -> %s/result.md, result.json, calibration.csv\n", dir.c_str());
  }
  return result.fit.best.size() > 0 ? 0 : 1;
}


/// `ballast loop LOOP.yaml --output DIR`: measured data against the model, residual, effect,
/// error before and after. Every simulation is an in-process run on all ranks, kept in DIR/runs.
int run_loop_command(const std::vector<std::string>& args) {
  std::string file, dir;
  bool overwrite = false, quiet = false;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--overwrite") overwrite = true;
    else if (a == "--quiet") quiet = true;
    else if (a == "--output") {
      if (k + 1 >= args.size()) throw std::invalid_argument("--output needs a value");
      dir = args[++k];
    } else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'\n" + usage_text);
    else if (file.empty()) file = a;
    else throw std::invalid_argument("more than one loop file given");
  }
  if (file.empty()) throw std::invalid_argument(std::string("no loop file given\n") + usage_text);
  if (dir.empty()) throw std::invalid_argument("ballast loop needs --output DIR (it keeps every simulation there)");
  const mpi::MpiReducer world;
  const io::LoopConfig config = io::read_loop_config(file);
  const io::MeasuredData data = io::select_curves(io::read_csv(config.data), config.selection);
  std::string refused;
  if (world.rank() == 0) {
    try {
      io::prepare_output_directory(dir, overwrite);
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (world.any(!refused.empty())) throw std::runtime_error(world.rank() == 0 ? refused : "output directory refused by rank 0");
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const io::Simulate simulate = [](const spec::Scenario& sc, const std::string& run_dir) {
    RunRequest req;
    req.directory = run_dir;
    req.overwrite = true;  // an unfinished run of an interrupted loop is redone
    req.quiet = true;
    req.stop_flag = &stop_signal;
    const RunReport report = run_scenario(sc, req);
    if (report.stopped) throw std::runtime_error("stopped by signal");
    io::SimulatedRun run;
    run.ok = report.measured && report.measure_complete;
    if (!report.measured) run.error = "the scenario has no measure block";
    else if (!report.measure_complete) run.error = "the measured stage did not finish";
    run.curve = report.curve;
    run.result = report.result;
    return run;
  };
  const io::LoopLog log = [&](const std::string& line) {
    if (world.rank() == 0 && !quiet) std::printf("%s\n", line.c_str()), std::fflush(stdout);
  };
  const io::LoopResult result = io::run_loop(config, data, simulate, dir + "/runs", log, world);
  if (world.rank() == 0) {
    io::write_loop_report(dir, config, result);
    // Figures: a missing Python or matplotlib costs the PNGs, not the report.
    const std::string plot = std::string("/usr/bin/python3 ") + BALLAST_PYTHON_DIR + "/plot_loop.py '" + dir + "'";
    if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "ballast loop: figures not drawn (%s failed)\n", plot.c_str());
    const io::LoopModel& chosen = result.chosen_model();
    if (!quiet)
      std::printf("loop: chosen model '%s': rms %.4g -> %.4g (training), %.4g -> %.4g (held out); %d simulations -> %s/loop.md\n",
                  chosen.name.c_str(), result.base.rms_train, chosen.rms_train, result.base.rms_holdout,
                  chosen.rms_holdout, result.simulations, dir.c_str());
  }
  return 0;
}

/// `ballast regress SUITE.yaml`: every case is an in-process run on all ranks.
int run_regress_command(const std::vector<std::string>& args) {
  std::string file;
  io::RegressSettings settings;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&](const char* flag) {
      if (k + 1 >= args.size()) throw std::invalid_argument(std::string(flag) + " needs a value");
      return args[++k];
    };
    if (a == "--overwrite") settings.overwrite = true;
    else if (a == "--quiet") settings.quiet = true;
    else if (a == "--update-references") settings.update_references = true;
    else if (a == "--output") settings.output = value("--output");
    else if (a == "--only") settings.only.push_back(value("--only"));
    else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'\n" + usage_text);
    else if (file.empty()) file = a;
    else throw std::invalid_argument("more than one suite file given");
  }
  if (file.empty()) throw std::invalid_argument(std::string("no suite file given\n") + usage_text);
  const mpi::MpiReducer world;
  const io::RegressSuite suite = io::load_regress_suite(file);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const io::RegressRunner run = [](const spec::Scenario& sc, const std::string& run_dir) {
    RunRequest req;
    req.directory = run_dir;
    req.overwrite = true;  // the suite's output directory was checked (or --overwrite given)
    req.quiet = true;
    req.stop_flag = &stop_signal;
    return !run_scenario(sc, req).stopped;
  };
  const io::RegressOutcome outcome = io::run_regress(suite, settings, world, run);
  if (outcome.stopped) {
    std::fprintf(stderr, "ballast: regression stopped by signal\n");
    return 130;
  }
  if (world.rank() == 0 && !settings.quiet) {
    std::size_t failed = 0;
    for (const auto& m : outcome.metrics) failed += m.pass ? 0 : 1;
    if (outcome.references_written)
      std::printf("regress: references written to %s (%zu metrics)\n", suite.references_file.c_str(),
                  outcome.metrics.size());
    else
      std::printf("regress: %zu of %zu metrics pass -> %s/regress.md, regress.csv\n", outcome.metrics.size() - failed,
                  outcome.metrics.size(), settings.output.c_str());
  }
  return outcome.all_pass() ? 0 : 1;
}

/// A number option of `ballast report`.
double number_value(const std::string& flag, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument(flag + " expects a number, got '" + text + "'");
  return v;
}

/// `ballast report RUN_DIR`: serial, on rank 0 only.
int run_report(const std::vector<std::string>& args) {
  io::report::ReportOptions o;
  bool overwrite = false;
  std::string dir;
  for (std::size_t k = 1; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> const std::string& {
      if (k + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++k];
    };
    if (a == "--overwrite") overwrite = true;
    else if (a == "--output") o.output = value();
    else if (a == "--scenario") o.scenario_file = value();
    else if (a == "--sleeper") o.sleeper = value();
    else if (a == "--area") o.area = number_value(a, value());
    else if (a == "--geocell-material") o.geocell_material = value();
    else if (a == "--monotonic-stage") o.monotonic_stage = value();
    else if (a == "--cyclic-stage") o.cyclic_stage = value();
    else if (a == "--floor-z") o.floor_z = number_value(a, value());
    else if (a == "--section-y") o.section_y = number_value(a, value());
    else if (a == "--section-half-width") o.section_half_width = number_value(a, value());
    else if (a == "--last-fraction") o.last_fraction = number_value(a, value());
    else if (a == "--sieves") {
      o.sieves.clear();
      std::string item;
      std::istringstream list(value());
      while (std::getline(list, item, ',')) o.sieves.push_back(1e-3 * number_value("--sieves", item));
      if (o.sieves.empty()) throw std::invalid_argument("--sieves expects sizes in mm, e.g. 58,53,37.5");
    } else if (!a.empty() && a[0] == '-') throw std::invalid_argument("unknown option '" + a + "'\n" + usage_text);
    else if (dir.empty()) dir = a;
    else throw std::invalid_argument("more than one run directory given");
  }
  if (dir.empty()) throw std::invalid_argument(std::string("no run directory given\n") + usage_text);
  o.run_dir = dir;
  const mpi::MpiReducer world;
  if (world.rank() != 0) return 0;
  const io::report::ReportSummary r = io::report::write_report(o, overwrite);
  std::printf("report: %zu files in %s", r.files.size(), r.directory.c_str());
  if (r.stiffness.valid)
    std::printf("; normal stiffness %.4g kPa/mm (stress/settlement at %.3g mm)", r.stiffness.seed * 1e-6,
                r.stiffness.settlement_end * 1e3);
  std::printf("; %lld breakages", static_cast<long long>(r.breaks_total));
  if (r.snapshot_step >= 0) std::printf("; %zu fragments at step %lld", r.fragments, static_cast<long long>(r.snapshot_step));
  std::printf("\n");
  return 0;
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
    if (args[0] == "calibrate") return run_calibrate(args);
    if (args[0] == "loop") return run_loop_command(args);
    if (args[0] == "regress") return run_regress_command(args);
    if (args[0] == "report") return run_report(args);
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
