#pragma once
// A stress-controlled cyclic load that follows the resilient travel: the wall moves on a
// sinusoidal path, and once per cycle the path's amplitude and centre are corrected from the
// force the spheres gave back, so that the force cycles between the target's peaks. A servo
// that reacts to the force step by step (PFC's) lags a packing whose response travels at wave
// speed; this one only needs the packing to respond the same way from one cycle to the next.
//
// Per cycle (period 1 / f, from the drive's start time) the wall follows the path
// u(s) = c0 + (c1 - c0) s + A sin(2 pi s), s in [0, 1), plus a hold offset (below). The resisting
// force and the travel actually made are fitted by least squares with a + b (s - 1/2) + the
// first three harmonics of s, which DEM force noise does not bias as raw peak readings would;
// the largest and smallest values of each waveform (without the drift term) are its peaks. Then:
// - the resilient stiffness k = (F+ - F-) / (u+ - u-), from the travel made, not the path;
// - the next amplitude is half the travel made, scaled by the target range over F+ - F- (by 2/3
//   to 3/2 per cycle, so a packing that stiffens as it compacts is not overshot; not at all after
//   a cycle without force);
// - the travel at which the peaks are centred on the target mean is
//   u* = mean travel + (F_mean - (F+ + F-) / 2) / k, and the next centre ends at u* plus 1.5
//   times the change of u* since the last cycle (the packing settles on under the load; the
//   prediction keeps the mean where it would be met).
// Each of the two corrections (for the centre: the departure from continuing the last cycle's
// drift) is taken with a weight that halves (down to 1/8) when its error
// changes sign from one cycle to the next, the mark of an overshoot, and grows by half again (up
// to 1) while the sign holds: a packing whose stiffness changes with the load is not driven into
// a cycle-to-cycle oscillation.
//
// Within the cycle the force never passes the target's peaks while the wall causes it to: while
// the force is above the upper peak the wall does not follow the path further in, and while it
// is below the lower peak it does not follow it out; the path's motion it skipped accumulates in
// the hold offset, which the next cycle's path starts from. A loose pile compacts fastest in the
// first cycles, and its stiffness can grow several-fold from one cycle to the next, faster than
// any correction made once per cycle can follow; the hold keeps those cycles inside the target
// as a load-controlled actuator would. Once the path has been learnt the peaks are met on it and
// the hold only trims noise.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ballast {

struct WallDrive;

/// What a cycle servo carries from step to step and cycle to cycle (saved by snapshots).
struct CycleServoState {
  std::int64_t cycle = -1;     ///< the cycle under way; -1 before the first step
  double amplitude = 0.0;      ///< travel amplitude A of this cycle, m
  double centre_start = 0.0;   ///< centre travel c0 at this cycle's start, m
  double centre_end = 0.0;     ///< centre travel c1 at its end, m
  double hold = 0.0;           ///< path motion skipped at the peaks this cycle, m
  double met_previous = 0.0;   ///< u* of the last closed cycle, m
  bool has_met = false;        ///< whether a cycle has closed
  double stiffness = 0.0;      ///< resilient stiffness of the last closed cycle, N/m
  double amplitude_weight = 1.0, centre_weight = 1.0;  ///< step weights of the two corrections
  double amplitude_error = 0.0, centre_error = 0.0;    ///< their errors in the last closed cycle
  static constexpr std::size_t terms = 8;  ///< a, b and three harmonics
  std::array<double, terms * terms> normal{};  ///< sum of phi phi^T over this cycle's samples
  std::array<double, terms> rhs{};             ///< sum of phi F
  std::array<double, terms> rhs_travel{};      ///< sum of phi u

  static constexpr std::size_t scalars = 12;
  static constexpr std::size_t packed_size = scalars + terms * terms + 2 * terms;
  [[nodiscard]] std::vector<double> packed() const;
  static CycleServoState unpacked(const double* values);
};

/// Travel velocity (m/s along the drive direction) for the step from `time` to `time + dt`,
/// given the wall's travel `travel` (m) and the resisting force `force` (N) measured at `time`.
/// Updates `state`: samples the force and closes a cycle when `time` passes its end.
[[nodiscard]] double cycle_servo_speed(const WallDrive& drive, CycleServoState& state, double time, double dt,
                                       double travel, double force);

}  // namespace ballast
