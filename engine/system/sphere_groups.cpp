// Sphere groups and sphere removal: the System operations behind stage actions that select,
// move and fix sets of spheres, and trim a generated packing to its surface.
#include "engine/system/system.hpp"

#include <algorithm>
#include <cstring>
#include <span>
#include <stdexcept>

namespace ballast {

const SphereGroup* System::find_group(const std::string& name) const {
  for (const auto& g : groups_)
    if (g.name == name) return &g;
  return nullptr;
}

std::int64_t System::define_group(const std::string& name, const Vec3& lo, const Vec3& hi) {
  register_group(name);
  SphereGroup& g = *const_cast<SphereGroup*>(find_group(name));
  const std::uint32_t mask = g.mask();
  std::int64_t count = 0;
  Particles& p = particles;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const bool inside = (p.x[i].array() >= lo.array()).all() && (p.x[i].array() <= hi.array()).all();
    if (inside) {
      p.group[i] |= mask;
      ++count;
    } else {
      p.group[i] &= ~mask;
    }
  }
  g.count = reducer().sum(count);
  g.displacement.setZero();
  // Ghost copies of the membership (and of the fixity it may bring) are refreshed by a rebuild.
  request_rebuild();
  return g.count;
}

void System::register_group(const std::string& name) {
  if (find_group(name) != nullptr) return;
  if (groups_.size() >= SphereGroup::max_groups)
    throw std::invalid_argument("System: at most " + std::to_string(SphereGroup::max_groups) +
                                " sphere groups; cannot add '" + name + "'");
  SphereGroup g;
  g.name = name;
  g.bit = static_cast<std::uint32_t>(groups_.size());
  std::int64_t count = 0;
  for (std::size_t i = 0; i < particles.n_owned; ++i) count += (particles.group[i] & g.mask()) != 0 ? 1 : 0;
  g.count = reducer().sum(count);
  groups_.push_back(g);
  group_reduce_.reserve(3 * SphereGroup::max_groups);
}

void System::set_group_motion(const std::string& name, std::uint8_t fixity, const Vec3& velocity, bool apply) {
  const SphereGroup* found = find_group(name);
  if (found == nullptr) throw std::invalid_argument("System: no sphere group named '" + name + "'");
  SphereGroup& g = *const_cast<SphereGroup*>(found);
  if (!apply) {
    g.fixity = fixity;
    g.velocity = velocity;
    return;
  }
  Particles& p = particles;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if ((p.group[i] & g.mask()) == 0) continue;
    std::uint8_t fix = static_cast<std::uint8_t>(p.fixity[i] & ~g.fixity);
    if (rotation_fixed_all_) fix = static_cast<std::uint8_t>(fix | fix_rotation);
    fix = static_cast<std::uint8_t>(fix | fixity);
    p.fixity[i] = fix;
    for (int k = 0; k < 3; ++k) {
      if (fixity & (1u << k)) p.v[i][k] = velocity[k];
      if (fixity & (8u << k)) p.w[i][k] = 0.0;
    }
  }
  g.fixity = fixity;
  g.velocity = velocity;
  // The contact effective masses and the ghosts' fixity follow at the rebuild.
  request_rebuild();
}

void System::fix_rotation_of_all(bool apply) {
  rotation_fixed_all_ = true;
  if (!apply) return;
  Particles& p = particles;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    p.fixity[i] = static_cast<std::uint8_t>(p.fixity[i] | fix_rotation);
    p.w[i].setZero();
  }
  request_rebuild();
}

void System::advance_groups() {
  const double dt = settings.dt;
  for (auto& g : groups_) {
    for (int k = 0; k < 3; ++k)
      if (g.fixity & (1u << k)) g.displacement[k] += g.velocity[k] * dt;
  }
}

void System::measure_groups() {
  const std::size_t ng = groups_.size();
  group_reduce_.assign(3 * ng, 0.0);  // capacity reserved when the groups were registered
  const Particles& p = particles;
  const Vec3 g = settings.gravity;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const std::uint32_t member = p.group[i];
    if (member == 0) [[likely]] continue;
    // The force of this step without the sphere's weight: contacts, bonds and walls.
    const Vec3 fi = p.f[i] - p.mass[i] * g;
    for (std::size_t k = 0; k < ng; ++k) {
      if ((member & groups_[k].mask()) == 0) continue;
      group_reduce_[3 * k] += fi[0];
      group_reduce_[3 * k + 1] += fi[1];
      group_reduce_[3 * k + 2] += fi[2];
    }
  }
  reducer().sum(group_reduce_);
  for (std::size_t k = 0; k < ng; ++k)
    groups_[k].force = Vec3(group_reduce_[3 * k], group_reduce_[3 * k + 1], group_reduce_[3 * k + 2]);
}

namespace {

/// Drops the ghosts and keeps the owned spheres with keep[i] != 0, in order; returns how many went
/// on this rank. The caller rebuilds.
std::int64_t compact_owned(Particles& p, const std::vector<std::uint8_t>& keep) {
  p.drop_ghosts();
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (keep[i] == 0) continue;
    if (n != i) p.copy_entry(i, n);
    ++n;
  }
  const auto removed = static_cast<std::int64_t>(p.n_owned - n);
  p.n_owned = n;
  p.resize(n);
  return removed;
}

}  // namespace

std::int64_t System::remove_marked(const std::vector<std::uint8_t>& keep) {
  if (bonds.size() > 0)
    throw std::logic_error("System: spheres can only be removed before bonds are installed");
  // The pair histories are saved by global key while the list still matches the spheres.
  if (prepared_) {
    save_contact_history(saved_contacts_);
    save_wall_contact_history(saved_wall_contacts_);
  }
  const std::int64_t removed = compact_owned(particles, keep);
  rebuild_after_sphere_change();
  return reducer().sum(removed);
}

void System::delete_spheres_outside() {
  Particles& p = particles;
  std::vector<ParticleId> lost;  // stays empty, and unallocated, until a sphere leaves
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (domain.outside(p.x[i])) lost.push_back(p.id[i]);
  if (!reducer().any(!lost.empty())) return;

  // Every rank learns every lost ID: a bond is kept by its first sphere's rank, which need not
  // own the second.
  const auto* mine = reinterpret_cast<const char*>(lost.data());
  std::vector<char> bytes = reducer().gather_to_root(std::span<const char>(mine, lost.size() * sizeof(ParticleId)));
  reducer().broadcast(bytes);
  std::vector<ParticleId> ids(bytes.size() / sizeof(ParticleId));
  std::memcpy(ids.data(), bytes.data(), ids.size() * sizeof(ParticleId));
  std::sort(ids.begin(), ids.end());
  const auto is_lost = [&ids](ParticleId id) { return std::binary_search(ids.begin(), ids.end(), id); };

  std::vector<std::uint8_t> keep_bond(bonds.size(), 1);
  std::int64_t bonds_gone = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!is_lost(bonds.a[k]) && !is_lost(bonds.b[k])) continue;
    keep_bond[k] = 0;
    ++bonds_gone;
  }
  bonds.keep_only(keep_bond);

  std::vector<std::uint8_t> keep(p.n_owned, 1);
  for (std::size_t i = 0; i < p.n_owned; ++i) keep[i] = domain.outside(p.x[i]) ? 0 : 1;
  compact_owned(p, keep);
  // The list's indices (and its work estimate) are the old spheres'.
  neighbors_.first.clear();
  lost_spheres_ += static_cast<std::int64_t>(ids.size());
  lost_bonds_ += reducer().sum(bonds_gone);
}

void System::begin_adding() {
  if (prepared_) {
    save_contact_history(saved_contacts_);
    save_wall_contact_history(saved_wall_contacts_);
  }
  particles.drop_ghosts();
}

std::int64_t System::finish_adding(std::size_t owned_before) {
  const auto added = static_cast<std::int64_t>(particles.n_owned - owned_before);
  rebuild_after_sphere_change();
  return reducer().sum(added);
}

void System::rebuild_after_sphere_change() {
  // The old list's work estimate covers the old spheres only: the next rebuild starts afresh.
  neighbors_.first.clear();
  if (prepared_) {
    rebuild_from_saved(false);
    if (initialized_) {
      compute_forces(0.0);
      if (!groups_.empty()) measure_groups();
    }
  } else {
    rebuild_requested_ = true;
  }
}

}  // namespace ballast
