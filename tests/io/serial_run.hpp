#pragma once
// A scenario run serially in the test process, returning its measure curve: the `Simulate` that
// the loop tests hand to run_loop (the command line runs on all MPI ranks instead).

#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/loop.hpp"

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

}  // namespace ballast::io::test
