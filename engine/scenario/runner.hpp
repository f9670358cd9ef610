#pragma once
// Runs a scenario's stages on a built System: chooses and checks the time step, applies stage
// actions and wall motions, stops each stage on its criterion, and reports to an observer.

#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"

#include <csignal>
#include <cstdint>
#include <stdexcept>

namespace ballast {

/// Where a stage is, for progress lines and outputs.
struct StageProgress {
  std::size_t index = 0;           ///< stage number, 0-based
  const spec::Stage* stage = nullptr;
  std::int64_t steps = 0;          ///< steps done in this stage
  double fraction = -1.0;          ///< estimated fraction done (-1 when unknown)
  double solve_ratio = -1.0;       ///< last measured ratio (-1 when not measured)
  double start_time = 0.0;         ///< simulated time at the start of the stage, s
  Vec3 travel_start = Vec3::Zero();  ///< displacement of the stage's travel wall at its start
};

/// Where a restarted run picks up: inside stage `progress.index`, `progress.steps` steps done.
struct ResumePoint {
  StageProgress progress;
};

/// Receives the run's events. Every method has an empty default.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void run_started(const System& /*system*/) {}
  virtual void stage_started(const System& /*system*/, const StageProgress& /*progress*/) {}
  virtual void step_done(const System& /*system*/, const StageProgress& /*progress*/) {}
  virtual void stage_finished(const System& /*system*/, const StageProgress& /*progress*/,
                              bool /*criterion_met*/) {}
  /// The run is stopping early on request (a signal), after a completed step.
  virtual void run_interrupted(const System& /*system*/, const StageProgress& /*progress*/) {}
  virtual void run_finished(const System& /*system*/) {}
};

/// A time step above the critical one without permission, or another unsafe setting.
class UnsafeTimestep : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Drives the stages of one scenario.
class ScenarioRunner {
 public:
  ScenarioRunner(const spec::Scenario& scenario, System& system)
      : scenario_(scenario), system_(system), top_level_contact_laws_(system.laws.contact_laws) {}

  /// Builds neighbour lists, chooses the time step and computes the first forces.
  void prepare();
  /// Runs every stage from `first_stage` on.
  void run(RunObserver& observer, std::size_t first_stage = 0);
  /// Continues a restored run (System::restore) from `at` without repeating the stage's start
  /// actions: its wall drives, time step and masses come from the snapshot.
  void resume(RunObserver& observer, const ResumePoint& at);
  /// Requests a clean stop at the end of the current step.
  void request_stop() { stop_requested_ = true; }
  /// A flag a signal handler sets; checked every step (agreed over ranks every few steps).
  void watch_stop_flag(const volatile std::sig_atomic_t* flag) { stop_flag_ = flag; }
  [[nodiscard]] bool stopped() const { return stop_requested_; }

  /// How often (steps) the solve ratio is measured for settling stages.
  static constexpr std::int64_t ratio_interval = 10;

 private:
  void choose_timestep(const spec::Stage* stage);
  void start_stage(const spec::Stage& stage, std::size_t index);
  /// Defines the stage's groups, fixes rotation, sets group motions; with `select` false (resume)
  /// only the records are replayed, the spheres keep their restored state.
  void apply_group_actions(const spec::Stage& stage, bool select);
  /// Damping, gravity and contact laws of the stage (at its start, and on resuming inside it).
  void apply_stage_settings(const spec::Stage& stage);
  void run_from(RunObserver& observer, std::size_t first_stage, const ResumePoint* at);
  [[nodiscard]] Wall& wall_named(const std::string& name, const std::string& stage_name);

  const spec::Scenario& scenario_;
  System& system_;
  /// The laws as built from the scenario's top level; a stage's contact changes apply to these.
  std::vector<LinearContactLaw> top_level_contact_laws_;
  bool stop_requested_ = false;
  const volatile std::sig_atomic_t* stop_flag_ = nullptr;
};

}  // namespace ballast
