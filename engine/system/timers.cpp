#include "engine/system/timers.hpp"

#include <cstdio>

namespace ballast {

const char* PhaseTimers::name(Phase phase) {
  switch (phase) {
    case Phase::integrate: return "integrate";
    case Phase::neighbor: return "neighbor";
    case Phase::halo: return "halo";
    case Phase::contacts: return "contacts";
    case Phase::bonds: return "bonds";
    case Phase::walls: return "walls";
    case Phase::output: return "output";
    case Phase::count: break;
  }
  return "?";
}

std::string PhaseTimers::summary() const {
  const double all = total();
  std::string out;
  for (std::size_t k = 0; k < static_cast<std::size_t>(Phase::count); ++k) {
    if (seconds_[k] <= 0.0) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s %.1f%%", out.empty() ? "" : " ",
                  name(static_cast<Phase>(k)), all > 0.0 ? 100.0 * seconds_[k] / all : 0.0);
    out += buf;
  }
  return out;
}

}  // namespace ballast
