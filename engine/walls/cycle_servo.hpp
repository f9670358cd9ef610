#pragma once
// A stress-controlled cyclic load that follows the resilient travel: the wall moves on a
// sinusoidal path, and once per cycle the path's amplitude and centre are corrected from the
// force the spheres gave back, so that the force cycles between the target's peaks. A servo
// that reacts to the force step by step (PFC's) lags a packing whose response travels at wave
// speed; this one only needs the packing to respond the same way from one cycle to the next.
//
// Per cycle (period 1 / f, from the drive's start time) the wall's travel u along the drive
// direction is u(s) = c0 + (c1 - c0) s + A sin(2 pi s), s in [0, 1). The resisting force of
// the cycle is fitted by least squares with F(s) = a + b (s - 1/2) + p sin(2 pi s) + q cos(2 pi s),
// which DEM noise and a drifting centre do not bias as peak readings would. Then:
// - the resilient stiffness k = |(p, q)| / A;
// - the amplitude is scaled by the target amplitude over |(p, q)| (by 0.5 to 2 per cycle; not at
//   all after a cycle without force);
// - the travel at which the mean force is met is u* = (c0 + c1) / 2 + (F_mean - a) / k, and the
//   next centre ends at u* plus 1.5 times the change of u* since the last cycle (the packing
//   settles on under the load; the prediction keeps the mean force where it would be met).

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
  double met_previous = 0.0;   ///< u* of the last closed cycle, m
  bool has_met = false;        ///< whether a cycle has closed
  double stiffness = 0.0;      ///< resilient stiffness of the last closed cycle, N/m
  std::array<double, 16> normal{};  ///< sum of phi phi^T over this cycle's samples
  std::array<double, 4> rhs{};      ///< sum of phi F

  static constexpr std::size_t packed_size = 7 + 16 + 4;
  [[nodiscard]] std::vector<double> packed() const;
  static CycleServoState unpacked(const double* values);
};

/// Travel velocity (m/s along the drive direction) for the step from `time` to `time + dt`,
/// given the wall's travel `travel` (m) and the resisting force `force` (N) measured at `time`.
/// Updates `state`: samples the force and closes a cycle when `time` passes its end.
[[nodiscard]] double cycle_servo_speed(const WallDrive& drive, CycleServoState& state, double time, double dt,
                                       double travel, double force);

}  // namespace ballast
