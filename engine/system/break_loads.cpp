// The load on a body at the step one of its bonds breaks (BreakEvent::body_load): the largest
// normal force a sphere of another body or a wall presses on it with. Divided by the body's size
// squared it is the point-load index of that break, the reading a point-load test gives for a
// stone loaded between two tips, here taken inside the packing.

#include "engine/system/system.hpp"

#include <algorithm>
#include <cstring>

namespace ballast {

bool System::breaks_anywhere() const {
  if (breaks_counted_by_walls_ >= 0.0) return breaks_counted_by_walls_ > 0.0;
  const bool local = bonds.breaks.size() > breaks_before_;
  // Without walls no reduction runs per step; one is paid only where bonds can break at all
  // (the law table is the same on every rank, so every rank takes the same branch).
  if (reducer().size() == 1 || laws.bond_laws.empty()) return local;
  return reducer().any(local);
}

void System::record_break_loads() {
  broken_bodies_.clear();
  for (std::size_t e = breaks_before_; e < bonds.breaks.size(); ++e)
    if (bonds.breaks[e].body >= 0) broken_bodies_.push_back(bonds.breaks[e].body);
  if (reducer().size() > 1) {
    // Every rank learns the bodies that broke on any rank this step: their contacts may be
    // evaluated on a rank that did not see the break.
    std::vector<char> bytes = reducer().gather_to_root(std::span<const char>(
        reinterpret_cast<const char*>(broken_bodies_.data()), broken_bodies_.size() * sizeof(BodyId)));
    reducer().broadcast(bytes);
    broken_bodies_.resize(bytes.size() / sizeof(BodyId));
    if (!bytes.empty()) std::memcpy(broken_bodies_.data(), bytes.data(), bytes.size());
  }
  std::sort(broken_bodies_.begin(), broken_bodies_.end());
  broken_bodies_.erase(std::unique(broken_bodies_.begin(), broken_bodies_.end()), broken_bodies_.end());
  body_loads_.assign(broken_bodies_.size(), 0.0);

  auto slot_of = [this](BodyId body) -> std::ptrdiff_t {
    const auto it = std::lower_bound(broken_bodies_.begin(), broken_bodies_.end(), body);
    return (it == broken_bodies_.end() || *it != body) ? -1 : it - broken_bodies_.begin();
  };
  auto press = [this](std::ptrdiff_t slot, double fn) {
    if (slot >= 0) body_loads_[static_cast<std::size_t>(slot)] = std::max(body_loads_[static_cast<std::size_t>(slot)], fn);
  };
  const Particles& p = particles;
  // Each touching pair is listed once over all ranks (by the rank that evaluates it); its
  // normal force of this step is in pair_fn_. Pairs within one body are the body's own.
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
      const double fn = pair_fn_[k];
      if (fn <= 0.0) continue;
      const std::size_t j = neighbors_.partner[k];
      if (p.body[i] == p.body[j] && p.body[i] >= 0) continue;
      press(slot_of(p.body[i]), fn);
      press(slot_of(p.body[j]), fn);
    }
  }
  for (const WallCandidate& c : wall_candidates_) {
    const std::ptrdiff_t slot = slot_of(p.body[c.sphere]);
    if (slot < 0) continue;
    for (const WallSlot& s : c.slots)
      if (s.used) press(slot, s.normal_force);
  }
  reducer().max(body_loads_);
  for (std::size_t e = breaks_before_; e < bonds.breaks.size(); ++e) {
    const std::ptrdiff_t slot = slot_of(bonds.breaks[e].body);
    bonds.breaks[e].body_load = slot >= 0 ? body_loads_[static_cast<std::size_t>(slot)] : 0.0;
  }
}

}  // namespace ballast
