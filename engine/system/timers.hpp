#pragma once
// Per-phase wall-clock timers for the performance summary.

#include <array>
#include <chrono>
#include <cstddef>
#include <string>

namespace ballast {

/// The phases of a time step.
enum class Phase : std::size_t { integrate, neighbor, halo, contacts, bonds, walls, output, count };

/// Accumulated seconds per phase.
class PhaseTimers {
 public:
  using Clock = std::chrono::steady_clock;

  /// Adds the time since `since` to `phase` and returns the current time.
  Clock::time_point lap(Phase phase, Clock::time_point since) {
    const auto now = Clock::now();
    seconds_[static_cast<std::size_t>(phase)] += std::chrono::duration<double>(now - since).count();
    return now;
  }
  [[nodiscard]] double seconds(Phase phase) const {
    return seconds_[static_cast<std::size_t>(phase)];
  }
  [[nodiscard]] double total() const {
    double s = 0.0;
    for (double v : seconds_) s += v;
    return s;
  }
  void reset() { seconds_.fill(0.0); }
  static const char* name(Phase phase);
  /// "integrate 12.1% neighbor 8.0% ..." over the phases that took time.
  [[nodiscard]] std::string summary() const;

 private:
  std::array<double, static_cast<std::size_t>(Phase::count)> seconds_{};
};

}  // namespace ballast
