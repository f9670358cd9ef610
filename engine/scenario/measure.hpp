#pragma once
// The laboratory test a scenario performs (spec::Measure): a run observer that records the load
// curve during one stage, and the analysis of that curve into the numbers a lab reports
// (peak strength, strain at peak, secant modulus, point-load index).

#include "engine/scenario/runner.hpp"

#include <string>
#include <utility>
#include <vector>

namespace ballast {

/// One recorded point of a specimen's load curve.
struct CurvePoint {
  std::int64_t step = 0;
  double time = 0.0;          ///< s
  double displacement = 0.0;  ///< change of the gauge separation (shortening or lengthening), m
  double strain = 0.0;        ///< displacement / gauge length
  double force = 0.0;         ///< mean axial force magnitude on the force members, N
  double stress = 0.0;        ///< force / area, Pa (0 without an area)
  std::int64_t bonds_broken = 0;  ///< bonds broken since the run started, all ranks
  std::int64_t cycle = 0;         ///< cyclic tests: cycles completed (0 for the others)
};

/// The numbers of one specimen test, as a lab would report them.
struct SpecimenResult {
  std::string test;               ///< compression, tension or point_load
  double gauge_length = 0.0;      ///< m
  double peak_force = 0.0;        ///< N
  double peak_stress = 0.0;       ///< Pa
  double strain_at_peak = 0.0;
  double displacement_at_peak = 0.0;  ///< m
  double modulus = 0.0;           ///< secant between the stated fractions of the peak, Pa (0: n/a)
  double point_load_index = 0.0;  ///< Is = P / De^2, Pa (point load only)
  double final_strain = 0.0;      ///< strain at the last point (cyclic: the permanent strain)
  std::int64_t cycles = 0;        ///< cyclic: cycles completed
  double final_stress = 0.0;      ///< Pa
  double final_force = 0.0;       ///< N
  std::int64_t bonds_broken_at_peak = 0;
  std::int64_t bonds_broken_total = 0;
  std::int64_t points = 0;        ///< curve length

  /// The metrics by name, in a fixed order (result.json, calibration targets).
  [[nodiscard]] std::vector<std::pair<std::string, double>> metrics() const;
};

/// Peak, strain at peak, secant modulus and point-load index of a recorded curve. The modulus is
/// the secant between the first crossings of lo * peak and hi * peak on the rising branch, with
/// the strain interpolated linearly between recorded points.
SpecimenResult analyse_curve(const spec::Measure& measure, const std::vector<CurvePoint>& curve);

/// Cycles completed by `time` of the cyclic test `measure` whose stage started at `stage_start`.
/// A cycle ends at its load minimum: the servo target is mean + A sin(2 pi f t), so cycle k ends
/// at t = (k - 1/4) / f after the stage start.
std::int64_t cycles_completed(const spec::Measure& measure, double time, double stage_start);

/// The cycles completed of the scenario's cyclic test at `time` in the stage of `progress`: 0
/// without a cyclic measure or outside its stage (what a snapshot records as its cycle).
std::int64_t cycles_completed(const spec::Scenario& scenario, const StageProgress& progress, double time);

/// Records the curve of `scenario.measure` while its stage runs. Collective: every rank must
/// observe the run (the bond-break counts are summed over ranks when the stage ends).
class SpecimenProbe final : public RunObserver {
 public:
  /// Checks that the stage exists and that every member is a wall or a sphere group some stage
  /// defines; throws std::invalid_argument naming them. A group member's force is the group's
  /// reaction (SphereGroup::force) and its displacement the prescribed one.
  SpecimenProbe(const spec::Scenario& scenario, const System& system);

  void stage_started(const System& system, const StageProgress& progress) override;
  void step_done(const System& system, const StageProgress& progress) override;
  void stage_finished(const System& system, const StageProgress& progress, bool met) override;
  void run_interrupted(const System& system, const StageProgress& progress) override;

  /// True once the measured stage has ended (or the run stopped inside it).
  [[nodiscard]] bool finished() const { return finished_; }
  [[nodiscard]] const std::vector<CurvePoint>& curve() const { return curve_; }
  [[nodiscard]] const SpecimenResult& result() const { return result_; }

 private:
  /// Current separation of the two gauge members along the axis, m.
  [[nodiscard]] double separation(const System& system) const;
  void finish(const System& system);

  /// A wall or a sphere group; its extent along the axis (a wall's as placed by the scenario, a
  /// group's sphere centres at the stage start) and the member displacement that extent is at.
  struct Member {
    std::string name;
    bool group = false;
    std::size_t index = 0;  ///< into System::walls or System::groups()
    double lo = 0.0, hi = 0.0;
    double at = 0.0;        ///< displacement along the axis when lo, hi were taken, m
  };
  /// Finds group members in the system (they exist once a stage has defined them).
  void resolve_groups(const System& system);
  [[nodiscard]] double member_displacement(const System& system, const Member& m) const;
  [[nodiscard]] double member_force(const System& system, const Member& m) const;

  const spec::Measure& measure_;
  std::vector<Member> force_;
  std::array<Member, 2> gauge_{};
  bool recording_ = false, finished_ = false;
  double start_separation_ = 0.0, length_ = 0.0;
  std::int64_t last_cycle_ = 0;
  std::vector<CurvePoint> curve_;
  SpecimenResult result_;
};

}  // namespace ballast
