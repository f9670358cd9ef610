#pragma once
// A scenario run serially in the test process: returning its measure curve (the `Simulate` that
// the loop tests hand to run_loop; the command line runs on all MPI ranks instead), or writing
// the run's files as `ballast run` does.

#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/loop.hpp"
#include "io/run_output.hpp"

#include <filesystem>
#include <string>

namespace ballast::io::test {

inline SimulatedRun run_serial(const spec::Scenario& sc, const std::string& /*run_dir*/ = {}) {
  SimulatedRun out;
  System sys;
  build_system(sc, sys);
  SpecimenProbe probe(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  runner.run(probe);
  out.ok = probe.finished();
  out.curve = probe.curve();
  out.result = probe.result();
  return out;
}

/// Builds `sys` from the scenario and runs it serially with the observer `ballast run` uses,
/// writing the run's files into `dir` (quietly).
inline void run_with_output(const spec::Scenario& sc, const std::filesystem::path& dir, System& sys) {
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  RunOutput output(sc, dir, true);
  runner.run(output);
}

}  // namespace ballast::io::test
