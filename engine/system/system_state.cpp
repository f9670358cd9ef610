// System state for snapshots and restarts: the parts of the running model that live in private
// arrays (wall-contact history), read out by key, and the restore of a snapshot. Kept apart
// from system.cpp, the time step.

#include "engine/system/system.hpp"
#include "engine/system/system_state.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ballast {

void System::save_wall_contact_history(ContactHistory& history) const {
  history.clear();
  const auto width = static_cast<std::size_t>(std::min(history.width(), history_width()));
  double values[3 + ContactEffects::history_size] = {};
  for (const auto& c : wall_candidates_) {
    if (c.sphere >= particles.n_owned) continue;  // a ghost's wall contact belongs to its owner
    for (const auto& s : c.slots) {
      if (!s.used) continue;
      values[0] = s.shear[0];
      values[1] = s.shear[1];
      values[2] = s.shear[2];
      for (std::size_t e = 3; e < width; ++e) values[e] = s.extra[e - 3];
      history.store(ContactKey{particles.id[c.sphere], c.wall, s.feature}, std::span<const double>(values, width));
    }
  }
}

}  // namespace ballast

namespace ballast {

void System::restore(const RestoredState& s) {
  if (s.walls.size() != walls.size())
    throw std::invalid_argument("System::restore: the snapshot has " + std::to_string(s.walls.size()) +
                                " walls, the scenario " + std::to_string(walls.size()));
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const RestoredWall& w = s.walls[k];
    if (w.name != walls[k].name())
      throw std::invalid_argument("System::restore: wall " + std::to_string(k) + " is '" + w.name +
                                  "' in the snapshot, '" + walls[k].name() + "' in the scenario");
    walls[k].restore_motion(w.offset, w.lo, w.hi, w.displacement, w.velocity);
    walls[k].force = w.force;
    walls[k].contact_stiffness = w.contact_stiffness;
    walls[k].set_drive(w.drive);
    walls[k].restore_cycle_servo(w.cycle_servo);
    walls[k].set_enabled(w.enabled);
  }
  particles = s.particles;
  particles.n_ghost = 0;
  particles.resize(particles.n_owned);
  bonds = s.bonds;
  saved_contacts_ = s.pair_history;
  saved_wall_contacts_ = s.wall_history;
  step = s.step;
  time = s.time;
  settings.dt = s.dt;
  energy = s.energy;

  // The rebuild the original run did at this step (snapshots follow a forced rebuild), from the
  // restored histories instead of a live list. No cell sort: the file holds the spheres in the
  // order that rebuild left them.
  rebuilds_ = s.rebuilds - 1;
  rebuild_from_saved(false);
  prepared_ = true;
  initialized_ = true;  // forces and torques are the snapshot's, no force pass
}

}  // namespace ballast
