#include "engine/walls/cycle_servo.hpp"

#include "engine/core/types.hpp"
#include "engine/walls/wall.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace ballast {
namespace {

using Basis = Eigen::Vector4d;

Basis basis(double s) { return Basis(1.0, s - 0.5, std::sin(2.0 * pi * s), std::cos(2.0 * pi * s)); }

/// Ends the cycle under way and sets the path of the next one.
void close_cycle(const WallDrive& d, CycleServoState& st) {
  const Eigen::Map<const Eigen::Matrix4d> normal(st.normal.data());
  const Eigen::Map<const Basis> rhs(st.rhs.data());
  const Eigen::LDLT<Eigen::Matrix4d> fit(normal);
  // A cycle of fewer samples than unknowns (a restart at its very end) keeps its path.
  const bool fitted = normal(0, 0) >= 8.0 && fit.info() == Eigen::Success;
  const double mean_centre = 0.5 * (st.centre_start + st.centre_end);
  double next_end = st.centre_end + (st.centre_end - st.centre_start);
  if (fitted) {
    const Basis c = fit.solve(rhs);
    const double force_amplitude = std::hypot(c[2], c[3]);
    const double k = force_amplitude > 0.0 ? force_amplitude / st.amplitude : st.stiffness;
    if (k > 0.0) {
      const double met = mean_centre + (d.target_force - c[0]) / k;
      const double settling = st.has_met ? met - st.met_previous : 0.0;
      st.met_previous = met;
      st.has_met = true;
      st.stiffness = k;
      next_end = met + 1.5 * settling;
    }
    // A wall that touched nothing this cycle keeps its amplitude and only closes in.
    if (force_amplitude > 0.0) st.amplitude *= std::clamp(d.cyclic_amplitude / force_amplitude, 0.5, 2.0);
  }
  st.centre_start = st.centre_end;
  st.centre_end = next_end;
  st.normal.fill(0.0);
  st.rhs.fill(0.0);
  ++st.cycle;
}

}  // namespace

std::vector<double> CycleServoState::packed() const {
  std::vector<double> v = {static_cast<double>(cycle), amplitude, centre_start, centre_end, met_previous,
                           has_met ? 1.0 : 0.0, stiffness};
  v.insert(v.end(), normal.begin(), normal.end());
  v.insert(v.end(), rhs.begin(), rhs.end());
  return v;
}

CycleServoState CycleServoState::unpacked(const double* v) {
  CycleServoState s;
  s.cycle = static_cast<std::int64_t>(v[0]);
  s.amplitude = v[1];
  s.centre_start = v[2];
  s.centre_end = v[3];
  s.met_previous = v[4];
  s.has_met = v[5] != 0.0;
  s.stiffness = v[6];
  std::copy(v + 7, v + 23, s.normal.begin());
  std::copy(v + 23, v + 27, s.rhs.begin());
  return s;
}

double cycle_servo_speed(const WallDrive& d, CycleServoState& st, double time, double dt, double travel, double force) {
  const double period = 1.0 / d.cyclic_frequency;
  const double phase = (time - d.start_time) / period;
  // A step that ends a cycle lands on its boundary only up to roundoff in the summed time.
  const auto cycle = static_cast<std::int64_t>(std::floor(phase + 1e-9));
  if (st.cycle < 0) {
    // First step: the path starts where the wall is, and its centre moves over the first cycle
    // to where the mean force would be met at the stiffness the first amplitude implies.
    st = CycleServoState{};
    st.cycle = cycle;
    st.amplitude = d.travel_amplitude;
    st.stiffness = d.cyclic_amplitude / d.travel_amplitude;
    st.centre_start = travel;
    st.centre_end = travel + (d.target_force - force) / st.stiffness;
  }
  while (st.cycle < cycle) close_cycle(d, st);
  const double s = phase - static_cast<double>(st.cycle);
  const Basis phi = basis(s);
  Eigen::Map<Eigen::Matrix4d>(st.normal.data()) += phi * phi.transpose();
  Eigen::Map<Basis>(st.rhs.data()) += force * phi;
  const double s_next = (time + dt - d.start_time) / period - static_cast<double>(st.cycle);
  const double target = st.centre_start + (st.centre_end - st.centre_start) * s_next +
                        st.amplitude * std::sin(2.0 * pi * s_next);
  double speed = (target - travel) / dt;
  if (d.max_speed > 0.0) speed = std::clamp(speed, -d.max_speed, d.max_speed);
  return speed;
}

}  // namespace ballast
