// System operations outside the time step: bond installation, time-step and density-scaling
// queries, and reduced statistics.
#include "engine/system/system.hpp"
#include "engine/bond/nonlinear_bond.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace ballast {
namespace {

constexpr double infinite_radius = std::numeric_limits<double>::infinity();

struct PairHash {
  std::size_t operator()(const std::pair<ParticleId, ParticleId>& k) const {
    return std::hash<ParticleId>()(k.first) * 0x9e3779b97f4a7c15ULL ^ std::hash<ParticleId>()(k.second);
  }
};

}  // namespace

std::int64_t System::install_bonds() {
  if (!prepared_) prepare();
  rebuild();  // a fresh list: every pair now within the bond gap is in it
  double max_gap = 0.0;
  for (const auto& law : laws.bond_laws) max_gap = std::max(max_gap, law.gap);
  std::unordered_set<std::pair<ParticleId, ParticleId>, PairHash> existing;
  for (std::size_t k = 0; k < bonds.size(); ++k) existing.insert({bonds.a[k], bonds.b[k]});

  // The current list holds pairs within ri + rj + skin, without the pairs no contact law
  // evaluates (cluster mates are what bonds join); a larger bond gap needs a wider search.
  NeighborList wide;
  const bool own_list = max_gap >= settings.skin || neighbors_.exclusion().any();
  if (own_list) wide.build(particles, max_gap >= settings.skin ? max_gap * 1.001 : settings.skin);
  const NeighborList& list = own_list ? wide : neighbors_;

  const Particles& p = particles;
  std::int64_t added = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const ParallelBondLaw* law = laws.bond(p.material[i], p.material[j]);
      if (law == nullptr) continue;
      if (law->same_body_only && (p.body[i] < 0 || p.body[i] != p.body[j])) continue;
      const double gap = (p.x[j] - p.x[i]).norm() - p.radius[i] - p.radius[j];
      if (gap > law->gap) continue;
      const ParticleId a = std::min(p.id[i], p.id[j]);
      const ParticleId b = std::max(p.id[i], p.id[j]);
      if (!existing.insert({a, b}).second) continue;
      BondSection s = BondSection::make(
          law->radius_multiplier * std::min(p.radius[i], p.radius[j]), law->normal_stiffness(p.radius[i], p.radius[j]),
          law->shear_stiffness(p.radius[i], p.radius[j]), law->tensile_strength, law->cohesion,
          std::tan(law->friction_angle), law->moment_factor);
      // Only a contact that acts on this pair has an overlap force to cancel: under same_body: false
      // mates of one cluster never touch, and cancelling would pull the bond apart.
      const LinearContactLaw* contact = laws.contact(p.material[i], p.material[j]);
      const bool touches = contact != nullptr && contact->acts_between(p.body[i], p.body[j]);
      if (law->incremental_contact && gap < 0.0 && touches) {
        s.overlap0 = -gap;
        s.contact_kn = contact->normal_stiffness(p.radius[i], p.radius[j]);
      }
      bonds.add(a, b, s, p.body[i] == p.body[j] ? p.body[i] : -1);
      ++added;
    }
  }
  map_ids();
  // Incremental contacts change the forces at the current positions: the next kick must use them.
  std::int64_t relaxed = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) relaxed += bonds.section[k].overlap0 > 0.0 ? 1 : 0;
  if (initialized_ && reducer().sum(relaxed) > 0) compute_forces(0.0);
  return reducer().sum(added);
}

void System::sphere_stiffness(std::vector<double>& k_tran, std::vector<double>& k_rot) const {
  const Particles& p = particles;
  k_tran.assign(p.size(), 0.0);
  k_rot.assign(p.size(), 0.0);
  // Current contacts: translational max(kn, ks); rotational ks r^2 (PFC's estimate).
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
      const std::uint32_t j = neighbors_.partner[k];
      const double rs = p.radius[i] + p.radius[j];
      if ((p.x[j] - p.x[i]).squaredNorm() >= rs * rs) continue;
      const LinearContactLaw* law = laws.contact(p.material[i], p.material[j]);
      if (law == nullptr) continue;
      if (!law->acts_between(p.body[i], p.body[j])) continue;
      const double kn = law->normal_stiffness(p.radius[i], p.radius[j]);
      const double ks = law->shear_stiffness(p.radius[i], p.radius[j]);
      const double kt = std::max(kn, ks);
      k_tran[i] += kt;
      k_tran[j] += kt;
      k_rot[i] += ks * p.radius[i] * p.radius[i];
      k_rot[j] += ks * p.radius[j] * p.radius[j];
    }
  }
  // Bonds add their section stiffness: kbar A in translation, kbar_n I + kbar_s A r^2 in rotation.
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.broken[k] || bonds.ia[k] < 0 || bonds.ib[k] < 0) continue;
    const auto& s = bonds.section[k];
    const double kt = std::max(s.kn, s.ks) * s.area();
    for (auto idx : {bonds.ia[k], bonds.ib[k]}) {
      const auto i = static_cast<std::size_t>(idx);
      k_tran[i] += kt;
      k_rot[i] += s.kn * s.inertia() + s.ks * s.area() * p.radius[i] * p.radius[i];
    }
  }
  // Contacts and bonds with a ghost partner left that partner's share on the ghost: add it to
  // the owner (on its rank, or the periodic original), or the result depends on the ghosts.
  halo_->reverse_sum(k_tran, 1);
  halo_->reverse_sum(k_rot, 1);
  // Walls: a sphere touching a wall gets that contact's stiffness.
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    // A sphere with no contact yet is given one contact with its own kind (or a wall), so the
    // step is safe once packing starts.
    double self_k = 0.0;
    double self_ks = 0.0;
    if (const LinearContactLaw* law = laws.contact(p.material[i], p.material[i])) {
      self_k = law->normal_stiffness(p.radius[i], p.radius[i]);
      self_ks = law->shear_stiffness(p.radius[i], p.radius[i]);
    }
    for (const auto& wall : walls) {
      if (const LinearContactLaw* law = laws.contact(wall.material(), p.material[i])) {
        self_k = std::max(self_k, law->normal_stiffness(p.radius[i], infinite_radius));
        self_ks = std::max(self_ks, law->shear_stiffness(p.radius[i], infinite_radius));
      }
    }
    k_tran[i] = std::max(k_tran[i], std::max(self_k, self_ks));
    k_rot[i] = std::max(k_rot[i], self_ks * p.radius[i] * p.radius[i]);
  }
}

double System::critical_timestep() const {
  std::vector<double> k_tran, k_rot;
  sphere_stiffness(k_tran, k_rot);
  const Particles& p = particles;
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.fixity[i] == fix_all) continue;
    if (k_tran[i] > 0.0) dt = std::min(dt, std::sqrt(1.0 / (p.inv_mass[i] * k_tran[i])));
    if (k_rot[i] > 0.0) dt = std::min(dt, std::sqrt(1.0 / (p.inv_inertia[i] * k_rot[i])));
  }
  return reducer().min(dt);
}

void System::scale_inertia(double factor) {
  Particles& p = particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.inv_mass[i] = 1.0 / (p.mass[i] * factor);
    p.inv_inertia[i] = 1.0 / (p.inertia[i] * factor);
  }
}

void System::scale_inertia_for_step(double dt, double safety) {
  std::vector<double> k_tran, k_rot;
  sphere_stiffness(k_tran, k_rot);
  Particles& p = particles;
  const double step2 = (dt / safety) * (dt / safety);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    p.inv_mass[i] = 1.0 / std::max(p.mass[i], k_tran[i] * step2);
    p.inv_inertia[i] = 1.0 / std::max(p.inertia[i], k_rot[i] * step2);
  }
  request_rebuild();  // ghosts carry inertial masses
}

double System::solve_ratio() const {
  double contact_sum = 0.0;
  double contact_count = 0.0;
  for (double fn : pair_fn_) {
    if (fn != 0.0) {
      contact_sum += std::abs(fn);
      contact_count += 1.0;
    }
  }
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.broken[k] || bonds.ia[k] >= static_cast<std::int64_t>(particles.n_owned)) continue;
    contact_sum += std::hypot(bonds.state[k].fn, bonds.state[k].fs.norm());
    contact_count += 1.0;
  }
  for (const auto& wall : walls) {
    if (wall.contact_stiffness > 0.0) {
      contact_sum += wall.force.norm();
      contact_count += 1.0;
    }
  }
  double v[4] = {unbalanced_sum_, static_cast<double>(unbalanced_count_), contact_sum, contact_count};
  reducer().sum(v);
  if (v[1] == 0.0) return 0.0;
  const double mean_unbalanced = v[0] / v[1];
  if (v[3] == 0.0) return mean_unbalanced > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  return mean_unbalanced / (v[2] / v[3]);
}

SystemStats System::stats() const {
  const Particles& p = particles;
  SystemStats s;
  double e[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    e[0] += 0.5 * p.mass[i] * p.v[i].squaredNorm() + 0.5 * p.inertia[i] * p.w[i].squaredNorm();
    e[1] -= p.mass[i] * settings.gravity.dot(p.x[i]);
  }
  std::int64_t counts[5] = {static_cast<std::int64_t>(p.n_owned), 0, 0, 0, 0};
  double max_ratio = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
      const std::uint32_t j = neighbors_.partner[k];
      const double rs = p.radius[i] + p.radius[j];
      const double r = (p.x[j] - p.x[i]).norm();
      if (r >= rs) continue;
      const LinearContactLaw* law = laws.contact(p.material[i], p.material[j]);
      if (law == nullptr) continue;
      if (!law->acts_between(p.body[i], p.body[j])) continue;
      ++counts[1];
      const double kn = law->normal_stiffness(p.radius[i], p.radius[j]);
      const double ks = law->shear_stiffness(p.radius[i], p.radius[j]);
      // ks = 0 (smooth spheres) stores nothing in shear; guard the 0/0.
      e[2] += 0.5 * kn * (rs - r) * (rs - r);
      if (ks > 0.0) e[2] += 0.5 * pair_shear_[k].squaredNorm() / ks;
      max_ratio = std::max(max_ratio, (rs - r) / std::min(p.radius[i], p.radius[j]));
    }
  }
  for (const auto& c : wall_candidates_) {
    const std::size_t i = c.sphere;
    const Wall& wall = walls[c.wall];
    const LinearContactLaw* law = laws.contact(wall.material(), p.material[i]);
    if (law == nullptr) continue;
    WallTouch touches[wall_slots];
    const int nt = wall.geometry().query(p.x[i], p.radius[i], touches, wall_slots);
    const double kn = law->normal_stiffness(p.radius[i], infinite_radius);
    const double ks = law->shear_stiffness(p.radius[i], infinite_radius);
    for (int t = 0; t < nt; ++t) {
      const double overlap = p.radius[i] - touches[t].distance;
      if (overlap <= 0.0) continue;
      ++counts[2];
      e[2] += 0.5 * kn * overlap * overlap;
      for (const auto& slot : c.slots)
        if (slot.used && slot.feature == touches[t].feature && ks > 0.0)
          e[2] += 0.5 * slot.shear.squaredNorm() / ks;
      max_ratio = std::max(max_ratio, overlap / p.radius[i]);
    }
  }
  // A crack-closure bond's normal energy is not fn^2 / (2 k): look its law up only then.
  const bool cracked = std::any_of(laws.bond_laws.begin(), laws.bond_laws.end(),
                                   [](const ParallelBondLaw& l) { return NonlinearBondParams::of(l).cracked(); });
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.ia[k] >= static_cast<std::int64_t>(p.n_owned) || bonds.ia[k] < 0) continue;
    if (bonds.broken[k]) {
      ++counts[4];
      continue;
    }
    ++counts[3];
    e[3] += cracked ? bond_energy(k) : bond_strain_energy(bonds.section[k], bonds.state[k]);
  }
  reducer().sum(std::span<double>(e, 5));
  reducer().sum(std::span<std::int64_t>(counts, 5));
  s.kinetic = e[0];
  s.potential = e[1];
  s.contact_strain = e[2];
  s.bond_strain = e[3];
  s.spheres = counts[0];
  s.contacts = counts[1];
  s.wall_contacts = counts[2];
  s.bonds_intact = counts[3];
  s.bonds_broken = counts[4];
  s.max_overlap_ratio = reducer().max(max_ratio);
  return s;
}

}  // namespace ballast
