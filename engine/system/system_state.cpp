// System state for snapshots and restarts: the parts of the running model that live in private
// arrays (wall-contact history), read out by key. Kept apart from system.cpp, the time step.

#include "engine/system/system.hpp"

namespace ballast {

void System::save_wall_contact_history(ContactHistory& history) const {
  history.clear();
  for (const auto& c : wall_candidates_) {
    if (c.sphere >= particles.n_owned) continue;  // a ghost's wall contact belongs to its owner
    for (const auto& s : c.slots) {
      if (!s.used) continue;
      const double values[3] = {s.shear[0], s.shear[1], s.shear[2]};
      history.store(ContactKey{particles.id[c.sphere], c.wall, s.feature}, values);
    }
  }
}

}  // namespace ballast
