#include "engine/walls/cycle_servo.hpp"

#include "engine/core/types.hpp"
#include "engine/walls/wall.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballast {
namespace {

constexpr std::size_t terms = CycleServoState::terms;
using Basis = std::array<double, terms>;

Basis basis(double s) {
  Basis phi{1.0, s - 0.5};
  for (std::size_t h = 1; h <= 3; ++h) {
    phi[2 * h] = std::sin(2.0 * pi * static_cast<double>(h) * s);
    phi[2 * h + 1] = std::cos(2.0 * pi * static_cast<double>(h) * s);
  }
  return phi;
}

/// Solves the normal equations by Gaussian elimination with partial pivoting; false if singular.
bool solve(std::array<double, terms * terms> a, Basis b, Basis& x) {
  for (std::size_t col = 0; col < terms; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < terms; ++r)
      if (std::abs(a[r * terms + col]) > std::abs(a[pivot * terms + col])) pivot = r;
    if (!(std::abs(a[pivot * terms + col]) > 1e-12 * std::abs(a[0]))) return false;
    for (std::size_t c = 0; c < terms; ++c) std::swap(a[col * terms + c], a[pivot * terms + c]);
    std::swap(b[col], b[pivot]);
    for (std::size_t r = col + 1; r < terms; ++r) {
      const double m = a[r * terms + col] / a[col * terms + col];
      for (std::size_t c = col; c < terms; ++c) a[r * terms + c] -= m * a[col * terms + c];
      b[r] -= m * b[col];
    }
  }
  for (std::size_t r = terms; r-- > 0;) {
    double v = b[r];
    for (std::size_t c = r + 1; c < terms; ++c) v -= a[r * terms + c] * x[c];
    x[r] = v / a[r * terms + r];
  }
  return true;
}

double value(const Basis& phi, const Basis& c) {
  double v = 0.0;
  for (std::size_t k = 0; k < terms; ++k) v += phi[k] * c[k];
  return v;
}

/// The weight of a correction whose error this cycle is `error` (see cycle_servo.hpp).
double weight_for(double error, double& last_error, double& weight) {
  if (last_error != 0.0 && error * last_error < 0.0) weight = std::max(0.5 * weight, 0.125);
  else if (last_error != 0.0) weight = std::min(1.5 * weight, 1.0);
  last_error = error;
  return weight;
}

struct Peaks {
  double high = -std::numeric_limits<double>::infinity();
  double low = std::numeric_limits<double>::infinity();
  [[nodiscard]] double range() const { return high - low; }
};

/// Largest and smallest values over the cycle of a fitted waveform without its drift term.
Peaks peaks_of(Basis c) {
  c[1] = 0.0;
  Peaks p;
  for (int k = 0; k < 256; ++k) {
    const double v = value(basis((k + 0.5) / 256.0), c);
    p.high = std::max(p.high, v);
    p.low = std::min(p.low, v);
  }
  return p;
}

/// Ends the cycle under way and sets the path of the next one.
void close_cycle(const WallDrive& d, CycleServoState& st) {
  // A cycle of fewer samples than a few per unknown (a restart at its very end) keeps its path.
  Basis force{}, travel{};
  const bool fitted = st.normal[0] >= 4.0 * terms && solve(st.normal, st.rhs, force) &&
                      solve(st.normal, st.rhs_travel, travel);
  // The next path starts where this one left the wall, its skipped motion included.
  const double start = st.centre_end + st.hold;
  double next_end = start + (st.centre_end - st.centre_start);
  if (fitted) {
    const Peaks f = peaks_of(force), u = peaks_of(travel);
    const double k = f.range() > 0.0 && u.range() > 0.0 ? f.range() / u.range() : st.stiffness;
    if (k > 0.0) {
      // travel[0] is the mean travel over the cycle: the drift term and harmonics average out.
      const double off_centre = d.target_force - 0.5 * (f.high + f.low);
      const double met = travel[0] + off_centre / k;
      const double settling = st.has_met ? met - st.met_previous : 0.0;
      st.met_previous = met;
      st.has_met = true;
      st.stiffness = k;
      const double w = weight_for(off_centre, st.centre_error, st.centre_weight);
      // The weight damps the surprise, not the drift the last cycle already had.
      next_end += w * (met + 1.5 * settling - next_end);
    }
    // A wall that touched nothing this cycle keeps its amplitude and only closes in.
    if (f.range() > 0.0) {
      const double made = u.range() > 0.0 ? 0.5 * u.range() : st.amplitude;
      const double step = std::clamp(std::log(2.0 * d.cyclic_amplitude / f.range()), std::log(2.0 / 3.0), std::log(1.5));
      st.amplitude = made * std::exp(weight_for(step, st.amplitude_error, st.amplitude_weight) * step);
    }
  }
  st.centre_start = start;
  st.centre_end = next_end;
  st.hold = 0.0;
  st.normal.fill(0.0);
  st.rhs.fill(0.0);
  st.rhs_travel.fill(0.0);
  ++st.cycle;
}

/// The path's travel at phase s of the cycle under way, without the hold offset.
double path_at(const CycleServoState& st, double s) {
  return st.centre_start + (st.centre_end - st.centre_start) * s + st.amplitude * std::sin(2.0 * pi * s);
}

}  // namespace

std::vector<double> CycleServoState::packed() const {
  std::vector<double> v = {static_cast<double>(cycle), amplitude, centre_start, centre_end, met_previous,
                           has_met ? 1.0 : 0.0, stiffness, amplitude_weight, centre_weight, amplitude_error,
                           centre_error, hold};
  v.insert(v.end(), normal.begin(), normal.end());
  v.insert(v.end(), rhs.begin(), rhs.end());
  v.insert(v.end(), rhs_travel.begin(), rhs_travel.end());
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
  s.amplitude_weight = v[7];
  s.centre_weight = v[8];
  s.amplitude_error = v[9];
  s.centre_error = v[10];
  s.hold = v[11];
  const double* fit = v + scalars;
  std::copy(fit, fit + s.normal.size(), s.normal.begin());
  fit += s.normal.size();
  std::copy(fit, fit + terms, s.rhs.begin());
  std::copy(fit + terms, fit + 2 * terms, s.rhs_travel.begin());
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
  for (std::size_t r = 0; r < terms; ++r) {
    for (std::size_t k = 0; k < terms; ++k) st.normal[r * terms + k] += phi[r] * phi[k];
    st.rhs[r] += force * phi[r];
    st.rhs_travel[r] += travel * phi[r];
  }
  const double s_next = (time + dt - d.start_time) / period - static_cast<double>(st.cycle);
  const double next = path_at(st, s_next), ahead = next - path_at(st, s);
  // The hold (cycle_servo.hpp): no further in past the upper peak, no further out below the lower.
  const bool above = force > d.target_force + d.cyclic_amplitude, below = force < d.target_force - d.cyclic_amplitude;
  if ((above && ahead > 0.0) || (below && ahead < 0.0)) st.hold -= ahead;
  double speed = (next + st.hold - travel) / dt;
  if (d.max_speed > 0.0) speed = std::clamp(speed, -d.max_speed, d.max_speed);
  return speed;
}

}  // namespace ballast
