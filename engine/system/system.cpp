#include "engine/system/system.hpp"
#include "engine/bond/nonlinear_bond.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_set>

namespace ballast {
namespace {

constexpr double infinite_radius = std::numeric_limits<double>::infinity();

bool translation_fixed(std::uint8_t fix) { return (fix & fix_translation) == fix_translation; }

/// Whether bond k is evaluated on this rank: both spheres are known, this rank owns the lower ID,
/// and the bond acts (intact, or broken with an incremental-contact overlap to cancel).
bool bond_acts_here(const BondStore& bonds, std::size_t n_owned, std::size_t k) {
  if (bonds.ia[k] < 0 || bonds.ib[k] < 0) return false;  // a broken pair that drifted apart
  if (static_cast<std::size_t>(bonds.ia[k]) >= n_owned) return false;
  return !bonds.broken[k] || bonds.section[k].overlap0 > 0.0;
}

/// Half kick of the components of sphere i that are not fixed.
void kick_free_components(Particles& p, std::size_t i, double half) {
  const std::uint8_t fix = p.fixity[i];
  for (int k = 0; k < 3; ++k) {
    if (!(fix & (1u << k))) p.v[i][k] += half * p.inv_mass[i] * p.f[i][k];
    if (!(fix & (8u << k))) p.w[i][k] += half * p.inv_inertia[i] * p.t[i][k];
  }
}

/// PFC local damping of sphere i: each force component is reduced by alpha |F| against the
/// velocity, using the mid-step velocity (the damped force is then used by both half kicks).
/// Adds the dissipated power to `dissipated`.
void damp_sphere(Particles& p, std::size_t i, double alpha, double& dissipated) {
  const std::uint8_t fix = p.fixity[i];
  for (int k = 0; k < 3; ++k) {
    // A fixed component is not integrated, so no damping force acts on it and nothing is
    // dissipated (its prescribed velocity would otherwise be booked as damping work).
    const double vk = (fix & (1u << k)) ? 0.0 : p.v[i][k];
    const double fk = p.f[i][k];
    if (vk != 0.0) {
      const double fd = -alpha * std::abs(fk) * (vk > 0.0 ? 1.0 : -1.0);
      p.f[i][k] = fk + fd;
      dissipated -= fd * vk;
    }
    const double wk = (fix & (8u << k)) ? 0.0 : p.w[i][k];
    const double tk = p.t[i][k];
    if (wk != 0.0) {
      const double td = -alpha * std::abs(tk) * (wk > 0.0 ? 1.0 : -1.0);
      p.t[i][k] = tk + td;
      dissipated -= td * wk;
    }
  }
}

// Viscous damping against the sphere's own velocity (inertial mass, so the decay rate is the
// same for every sphere); fixed components are not damped, as in damp_sphere.
void damp_viscous(Particles& p, std::size_t i, double rate, double& dissipated) {
  const std::uint8_t fix = p.fixity[i];
  const double c_tran = rate / p.inv_mass[i];
  const double c_rot = rate / p.inv_inertia[i];
  for (int k = 0; k < 3; ++k) {
    if (!(fix & (1u << k))) {
      const double fd = -c_tran * p.v[i][k];
      p.f[i][k] += fd;
      dissipated -= fd * p.v[i][k];
    }
    if (!(fix & (8u << k))) {
      const double td = -c_rot * p.w[i][k];
      p.t[i][k] += td;
      dissipated -= td * p.w[i][k];
    }
  }
}

// The pair loops read std::vector<Vec3> as one flat array of doubles (component c of entry i
// at 3 i + c): Eigen's fixed 3-vector is three unpadded doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));

ContactKey pair_key(ParticleId a, ParticleId b) {
  return a < b ? ContactKey{a, b, 0} : ContactKey{b, a, 0};
}

}  // namespace

double System::effective_mass(double inv_sum, std::size_t i, std::size_t j) const {
  // Both partners fixed in translation (but not fully frozen): fall back to the physical pair.
  if (inv_sum > 0.0) [[likely]] return 1.0 / inv_sum;
  return 1.0 / (particles.inv_mass[i] + particles.inv_mass[j]);
}

System::System()
    : halo_(&serial_halo_), batch_(std::make_unique<ContactBatch>()), bond_batch_(std::make_unique<BondBatch>()) {}

double System::ghost_cutoff() const {
  double rmax = 0.0;
  for (std::size_t i = 0; i < particles.n_owned; ++i) rmax = std::max(rmax, particles.radius[i]);
  rmax = reducer().max(rmax);
  // A ghost must be present for every pair within ri + rj + skin, and for every bond partner.
  double bond_reach = 0.0;
  for (const auto& law : laws.bond_laws) bond_reach = std::max(bond_reach, law.gap);
  return 2.0 * rmax + settings.skin + bond_reach;
}

void System::prepare() {
  if (settings.skin <= 0.0) throw std::invalid_argument("System: Verlet skin must be positive");
  const std::size_t nmat = laws.material_count();
  for (std::size_t i = 0; i < particles.n_owned; ++i) {
    if (particles.material[i] < 0 || static_cast<std::size_t>(particles.material[i]) >= nmat)
      throw std::invalid_argument("System: sphere with an unknown material index");
  }
  const double cut = ghost_cutoff();
  const Vec3 len = domain.length();
  for (int k = 0; k < 3; ++k) {
    if (domain.periodic[k] && len[k] <= 2.0 * cut)
      throw std::invalid_argument("System: a periodic box length must exceed twice the ghost cutoff");
  }
  effect_width_ = contact_effects_on() ? ContactEffects::history_size : 0;
  rebuild_requested_ = true;
  rebuild();
  prepared_ = true;
}

bool System::contact_effects_on() const {
  return std::any_of(laws.contact_laws.begin(), laws.contact_laws.end(),
                     [](const LinearContactLaw& law) { return law.effects.any(); });
}

void System::initialize() {
  if (!prepared_) prepare();
  if (settings.dt <= 0.0) throw std::invalid_argument("System: time step must be positive");
  // No time has passed: the history (shear springs, bond forces) describes the current
  // positions, so it must not be incremented by v dt here (that would count one step twice).
  compute_forces(0.0);
  if (!groups_.empty()) measure_groups();
  initialized_ = true;
}

void System::map_ids() {
  ids_.reset(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    ids_.insert(particles.id[i], static_cast<std::int64_t>(i));
  if (bonds.map_indices(ids_) != 0)
    throw std::runtime_error("System: a bonded sphere is missing from this rank (ghost cutoff too small)");
}

void System::save_contact_history(ContactHistory& history) const {
  history.clear();
  const Particles& p = particles;
  // The table's width decides what is kept: 3 (shear only, e.g. snapshots) or 3 + effects.
  const auto width = static_cast<std::size_t>(std::min(history.width(), history_width()));
  const auto ew = static_cast<std::size_t>(effect_width_);
  double values[3 + ContactEffects::history_size] = {};
  for (std::size_t i = 0; i < p.n_owned && !neighbors_.first.empty(); ++i) {
    for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
      if (pair_shear_[k].squaredNorm() == 0.0 && pair_fn_[k] == 0.0) continue;
      const Vec3& s = pair_shear_[k];
      values[0] = s[0];
      values[1] = s[1];
      values[2] = s[2];
      for (std::size_t c = 3; c < width; ++c) values[c] = pair_extra_[k * ew + c - 3];
      history.store(pair_key(p.id[i], p.id[neighbors_.partner[k]]), std::span<const double>(values, width));
    }
  }
}

void System::rebuild() {
  // 1. Keep the history of touching contacts by global key (effect history too, if any).
  if (saved_contacts_.width() != history_width()) saved_contacts_.set_width(history_width());
  if (saved_wall_contacts_.width() != history_width()) saved_wall_contacts_.set_width(history_width());
  save_contact_history(saved_contacts_);
  save_wall_contact_history(saved_wall_contacts_);
  if (domain.delete_outside) delete_spheres_outside();
  const bool sort = settings.sort_every > 0 && rebuilds_ % static_cast<std::int64_t>(settings.sort_every) == 0;
  rebuild_from_saved(sort);
}

void System::rebuild_from_saved(bool sort) {
  // 2. Work per owned sphere (1 + its listed pairs + its bonds) for the load balancer, from the
  //    list that is about to be replaced. Then reorder owned spheres for memory locality if
  //    asked, migrate and build ghosts.
  measure_work();
  particles.drop_ghosts();
  if (sort) {
    neighbors_.cell_order(particles, settings.skin, order_);
    particles.permute_owned(order_, sort_scratch_);
    work_scratch_.resize(work_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) work_scratch_[k] = work_[order_[k]];
    work_.swap(work_scratch_);
  }
  OwnedState owned{saved_contacts_, saved_wall_contacts_, bonds, work_};
  halo_->exchange(particles, domain, ghost_cutoff(), owned);

  // 3. New list (without the pairs no law evaluates), history restored by key; bonds find their
  //    spheres by ID.
  if (!exclusion_current()) neighbors_.set_exclusion(contact_exclusion());  // allocates: only on a change
  neighbors_.build(particles, settings.skin);
  restore_history();
  map_ids();
  contact_inv_mass_.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    contact_inv_mass_[i] = translation_fixed(particles.fixity[i]) ? 0.0 : particles.inv_mass[i];
  find_wall_candidates();

  x_at_rebuild_.assign(particles.x.begin(), particles.x.begin() + static_cast<std::ptrdiff_t>(particles.n_owned));
  for (auto& wall : walls) wall.mark_rebuild();
  ++rebuilds_;
  rebuild_requested_ = false;
}

void System::measure_work() {
  const std::size_t n = particles.n_owned;
  work_.assign(n, 1.0);
  if (neighbors_.first.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) work_[i] += neighbors_.first[i + 1] - neighbors_.first[i];
  }
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.broken[k] && bonds.ia[k] >= 0 && static_cast<std::size_t>(bonds.ia[k]) < n)
      work_[static_cast<std::size_t>(bonds.ia[k])] += 1.0;
  }
}

void System::restore_history() {
  const Particles& p = particles;
  const std::size_t npairs = neighbors_.pair_count();
  pair_shear_.resize(npairs);
  pair_fn_.resize(npairs);
  const auto ew = static_cast<std::size_t>(effect_width_);
  pair_extra_.assign(npairs * ew, 0.0);
  // A table of width 3 (a snapshot's) restores the shear only; the effect history restarts.
  const auto loaded = static_cast<std::size_t>(std::min(saved_contacts_.width(), history_width()));
  double values[3 + ContactEffects::history_size];
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
      pair_fn_[k] = 0.0;
      if (saved_contacts_.size() > 0 &&
          saved_contacts_.load(pair_key(p.id[i], p.id[neighbors_.partner[k]]), values)) {
        pair_shear_[k] = Vec3(values[0], values[1], values[2]);
        for (std::size_t c = 3; c < loaded; ++c) pair_extra_[k * ew + c - 3] = values[c];
        // Effect history alone (e.g. a rolling moment) must also survive: mark the pair.
        if (loaded > 3 && pair_shear_[k].isZero(0.0)) pair_fn_[k] = std::numeric_limits<double>::min();
      } else {
        pair_shear_[k].setZero();
      }
    }
  }
}

void System::find_wall_candidates() {
  wall_candidates_.clear();
  const Particles& p = particles;
  WallTouch touches[wall_slots];
  double values[3 + ContactEffects::history_size];
  const auto loaded = static_cast<std::size_t>(std::min(saved_wall_contacts_.width(), history_width()));
  for (std::uint32_t w = 0; w < walls.size(); ++w) {
    if (!walls[w].enabled()) continue;  // no candidates, so no contacts and no force
    const WallGeometry& g = walls[w].geometry();
    const Vec3 lo = g.lo();
    const Vec3 hi = g.hi();
    for (std::uint32_t i = 0; i < p.n_owned; ++i) {
      const double range = p.radius[i] + settings.skin;
      const Vec3& x = p.x[i];
      if ((x.array() < lo.array() - range).any() || (x.array() > hi.array() + range).any()) continue;
      const int nt = g.query(x, range, touches, wall_slots);
      if (nt == 0) continue;
      WallCandidate c;
      c.sphere = i;
      c.wall = w;
      for (int t = 0; t < nt; ++t) {
        if (saved_wall_contacts_.size() == 0) break;
        const ContactKey key{p.id[i], w, touches[t].feature};
        if (!saved_wall_contacts_.load(key, values)) continue;
        for (auto& s : c.slots) {
          if (s.used) continue;
          s = WallSlot{touches[t].feature, true, Vec3(values[0], values[1], values[2]), {}};
          for (std::size_t e = 3; e < loaded; ++e) s.extra[e - 3] = values[e];
          break;
        }
      }
      wall_candidates_.push_back(c);
    }
  }
}

PairExclusion::Rule System::exclusion_rule(std::size_t a, std::size_t b) const {
  const LinearContactLaw* law = laws.contact(static_cast<MaterialIndex>(a), static_cast<MaterialIndex>(b));
  if (law == nullptr) return PairExclusion::skip;
  return law->same_body ? PairExclusion::keep : PairExclusion::skip_same_body;
}

PairExclusion System::contact_exclusion() const {
  const std::size_t nmat = laws.material_count();
  std::vector<std::uint8_t> rules(nmat * nmat);
  for (std::size_t a = 0; a < nmat; ++a)
    for (std::size_t b = 0; b < nmat; ++b) rules[a * nmat + b] = exclusion_rule(a, b);
  return {nmat, std::move(rules)};
}

bool System::exclusion_current() const {
  const PairExclusion& listed = neighbors_.exclusion();
  const std::size_t nmat = laws.material_count();
  if (listed.materials() != nmat) return false;
  for (std::size_t a = 0; a < nmat; ++a)
    for (std::size_t b = 0; b < nmat; ++b)
      if (listed.rule(a, b) != exclusion_rule(a, b)) return false;
  return true;
}

bool System::rebuild_needed() const {
  const double max_d2 = max_drift2_;  // measured by the drift of this step
  double wall_move = 0.0;
  for (const auto& wall : walls) wall_move = std::max(wall_move, wall.moved_since_rebuild());
  const double d = std::sqrt(max_d2);
  // The law table may change between steps (a stage's new law): the list must follow it.
  const bool local = rebuild_requested_ || 2.0 * d > settings.skin || d + wall_move > settings.skin ||
                     !exclusion_current();
  return reducer().any(local);
}

void System::advance() {
  if (!initialized_) initialize();
  auto t0 = PhaseTimers::Clock::now();
  first_half_kick_and_drift();
  for (auto& wall : walls) {
    wall.update_velocity(time, settings.dt);
    wall.advance(settings.dt);
  }
  t0 = timers.lap(Phase::integrate, t0);

  if (rebuild_needed()) {
    rebuild();
    t0 = timers.lap(Phase::neighbor, t0);
  } else {
    halo_->update_ghosts(particles);
    t0 = timers.lap(Phase::halo, t0);
  }

  compute_forces(settings.dt);
  if (!groups_.empty()) {
    advance_groups();
    measure_groups();
  }

  t0 = PhaseTimers::Clock::now();
  damp_and_second_half_kick();
  ++step;
  time += settings.dt;
  timers.lap(Phase::integrate, t0);
}

void System::compute_forces(double dt) {
  auto t0 = PhaseTimers::Clock::now();
  Particles& p = particles;
  // Owned spheres start from their weight, ghosts from zero. The drift already reset the owned
  // spheres unless the set of spheres changed since (a rebuild) or there was no drift.
  if (forces_reset_at_ != rebuilds_) {
    const Vec3 g = settings.gravity;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      p.f[i] = p.mass[i] * g;
      p.t[i].setZero();
    }
  }
  forces_reset_at_ = -1;
  for (std::size_t i = p.n_owned; i < p.size(); ++i) {
    p.f[i].setZero();
    p.t[i].setZero();
  }
  t0 = timers.lap(Phase::integrate, t0);
  compute_contacts(dt);
  t0 = timers.lap(Phase::contacts, t0);
  compute_bonds(dt);
  t0 = timers.lap(Phase::bonds, t0);
  compute_wall_contacts(dt);
  if (breaks_anywhere()) [[unlikely]] record_break_loads();
  t0 = timers.lap(Phase::walls, t0);
  halo_->reverse_forces(p);
  timers.lap(Phase::halo, t0);
}

const LinearContactLaw* System::batchable_contact_laws() {
  const std::size_t nmat = laws.material_count();
  if (materials_seen_at_ != rebuilds_ || material_present_.size() != nmat) {
    material_present_.assign(nmat, 0);
    for (std::size_t i = 0; i < particles.size(); ++i)
      material_present_[static_cast<std::size_t>(particles.material[i])] = 1;
    materials_seen_at_ = rebuilds_;
  }
  // Checked every call (a few comparisons): the law table may be edited between steps.
  const LinearContactLaw* first = nullptr;
  for (std::size_t a = 0; a < nmat; ++a) {
    for (std::size_t b = 0; b < nmat && material_present_[a] != 0; ++b) {
      if (material_present_[b] == 0) continue;
      const LinearContactLaw* law = laws.contact(static_cast<MaterialIndex>(a), static_cast<MaterialIndex>(b));
      // No law, or a law that leaves a body's own pairs alone: those pairs are not listed. The
      // batch carries each entry's stiffnesses and friction; the dashpots must be shared.
      if (law == nullptr) continue;
      if (law->effects.any()) return nullptr;
      if (first == nullptr) first = law;
      else if (law->beta_n != first->beta_n || law->beta_s != first->beta_s || law->gamma_n != first->gamma_n ||
               law->gamma_s != first->gamma_s || law->no_tension != first->no_tension)
        return nullptr;
    }
  }
  return first;
}

void System::compute_contacts(double dt) {
  // Plain linear laws (each pair's stiffness and friction, shared dashpots) are evaluated in SIMD
  // batches. The batches trust the list to hold only pairs a law evaluates, so a law table
  // changed since the last build (forces wanted before the next step's rebuild) takes the
  // per-pair checks of the scalar loop.
  if (const LinearContactLaw* dashpots = batchable_contact_laws(); dashpots != nullptr && exclusion_current()) {
    batched_contacts(dt, *dashpots);
    return;
  }
  if (effect_width_ > 0) {
    effect_contacts(dt);
    return;
  }
  const Particles& p = particles;
  sphere_contacts(dt, [this, &p](std::size_t i, std::size_t j) {
    const LinearContactLaw* law = laws.contact(p.material[i], p.material[j]);
    if (law == nullptr) return PairLaw{};
    if (!law->acts_between(p.body[i], p.body[j])) return PairLaw{};
    return PairLaw{law, law->normal_stiffness(p.radius[i], p.radius[j]), law->shear_stiffness(p.radius[i], p.radius[j])};
  });
}

void System::refresh_history_flags() {
  // After a rebuild the restored pairs carry history; mark them so a separation clears it.
  const std::size_t npairs = neighbors_.pair_count();
  if (history_flags_at_ == rebuilds_ && has_history_.size() == npairs) return;
  has_history_.resize(npairs);
  for (std::size_t k = 0; k < npairs; ++k)
    has_history_[k] = (pair_fn_[k] != 0.0 || !pair_shear_[k].isZero(0.0)) ? 1 : 0;
  if (touching_.size() < npairs) touching_.resize(npairs);
  history_flags_at_ = rebuilds_;
}

std::uint32_t System::touching_partners(std::size_t i, std::uint32_t* touching) {
  const double* x = particles.x.data()->data();
  const double* radius = particles.radius.data();
  const std::uint32_t* partner = neighbors_.partner.data();
  const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
  const double ri = radius[i];
  std::uint32_t count = 0;
  for (std::uint32_t k = neighbors_.first[i]; k < neighbors_.first[i + 1]; ++k) {
    const std::size_t j = partner[k];
    const double dx = x[3 * j] - xi, dy = x[3 * j + 1] - yi, dz = x[3 * j + 2] - zi;
    const double rsum = ri + radius[j];
    const bool touches = dx * dx + dy * dy + dz * dz < rsum * rsum;
    // Branch-free compaction: whether a listed pair touches is a coin flip for the predictor.
    touching[count] = k;
    count += touches ? 1u : 0u;
    // A pair that came apart loses its history (rare, so a predictable branch).
    if (has_history_[k] > static_cast<std::uint8_t>(touches)) [[unlikely]] {
      pair_shear_[k].setZero();
      pair_fn_[k] = 0.0;
      has_history_[k] = 0;
      const auto ew = static_cast<std::size_t>(effect_width_);
      std::fill_n(pair_extra_.begin() + static_cast<std::ptrdiff_t>(k * ew), ew, 0.0);
    }
  }
  return count;
}

void System::batched_contacts(double dt, const LinearContactLaw& law) {
  refresh_history_flags();
  ContactBatch& b = *batch_;
  const Particles& p = particles;
  const std::uint32_t* first = neighbors_.first.data();
  double slip = 0.0;
  double dash = 0.0;
  b.count = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    for (std::uint32_t k0 = first[i]; k0 < first[i + 1]; k0 += ContactBatch::chunk) {
      const std::uint32_t k1 = std::min(first[i + 1], k0 + ContactBatch::chunk);
      if (b.count + (k1 - k0) > ContactBatch::capacity) flush_batch(dt, law, slip, dash);
      const std::size_t start = b.count;
      gather_touching(i, k0, k1, b);
      gather_state(i, start, b);
    }
  }
  if (b.count > 0) flush_batch(dt, law, slip, dash);
  energy.slip += slip;
  energy.dashpot += dash;
}

void System::gather_touching(std::size_t i, std::uint32_t k0, std::uint32_t k1, ContactBatch& b) {
  const double* x = particles.x.data()->data();
  const double* radius = particles.radius.data();
  const std::uint32_t* partner = neighbors_.partner.data();
  const double xi = x[3 * i], yi = x[3 * i + 1], zi = x[3 * i + 2];
  const double ri = radius[i];
  std::size_t e = b.count;
  for (std::uint32_t k = k0; k < k1; ++k) {
    const std::uint32_t j = partner[k];
    const double dx = x[3 * j] - xi, dy = x[3 * j + 1] - yi, dz = x[3 * j + 2] - zi;
    const double rj = radius[j];
    const double rsum = ri + rj;
    const bool touches = dx * dx + dy * dy + dz * dz < rsum * rsum;
    // Branch-free compaction: every pair is written to slot e, which only advances when the
    // pair touches (whether a listed pair touches is a coin flip for the predictor).
    b.k[e] = k;
    b.j[e] = j;
    e += touches ? 1 : 0;
    // A pair that came apart loses its history (rare, so a predictable branch).
    if (has_history_[k] > static_cast<std::uint8_t>(touches)) [[unlikely]] {
      pair_shear_[k].setZero();
      pair_fn_[k] = 0.0;
      has_history_[k] = 0;
    }
  }
  b.count = e;
}

void System::gather_state(std::size_t i, std::size_t start, ContactBatch& b) const {
  const Particles& p = particles;
  const double* inv_m = contact_inv_mass_.data();
  for (std::size_t e = start; e < b.count; ++e) {
    const std::uint32_t j = b.j[e];
    const std::uint32_t k = b.k[e];
    b.i[e] = static_cast<std::uint32_t>(i);
    b.dx[e] = p.x[j][0] - p.x[i][0];
    b.dy[e] = p.x[j][1] - p.x[i][1];
    b.dz[e] = p.x[j][2] - p.x[i][2];
    b.rj[e] = p.radius[j];
    b.ri[e] = p.radius[i];
    b.vix[e] = p.v[i][0];
    b.viy[e] = p.v[i][1];
    b.viz[e] = p.v[i][2];
    b.vjx[e] = p.v[j][0];
    b.vjy[e] = p.v[j][1];
    b.vjz[e] = p.v[j][2];
    b.wix[e] = p.w[i][0];
    b.wiy[e] = p.w[i][1];
    b.wiz[e] = p.w[i][2];
    b.wjx[e] = p.w[j][0];
    b.wjy[e] = p.w[j][1];
    b.wjz[e] = p.w[j][2];
    const double inv_sum = inv_m[i] + inv_m[j];
    // Both partners fixed in translation: the physical pair (as effective_mass()).
    b.inv_mass_sum[e] = inv_sum > 0.0 ? inv_sum : p.inv_mass[i] + p.inv_mass[j];
    b.sx[e] = pair_shear_[k][0];
    b.sy[e] = pair_shear_[k][1];
    b.sz[e] = pair_shear_[k][2];
    // Listed pairs all have a law (exclusion_current()); one without would carry no force.
    const LinearContactLaw* law = laws.contact(p.material[i], p.material[j]);
    b.kn[e] = law != nullptr ? law->normal_stiffness(p.radius[i], p.radius[j]) : 0.0;
    b.ks[e] = law != nullptr ? law->shear_stiffness(p.radius[i], p.radius[j]) : 0.0;
    b.mu[e] = law != nullptr ? law->mu : 0.0;
  }
}

void System::flush_batch(double dt, const LinearContactLaw& law, double& slip, double& dash) {
  ContactBatch& b = *batch_;
  b.pad();
  evaluate_linear_batch(law, dt, b);
  Particles& p = particles;
  for (std::size_t c = 0; c < b.count; ++c) {
    const std::uint32_t i = b.i[c];
    const std::uint32_t j = b.j[c];
    const std::uint32_t k = b.k[c];
    pair_shear_[k] = Vec3(b.sx[c], b.sy[c], b.sz[c]);
    pair_fn_[k] = b.fn[c];
    has_history_[k] = 1;
    const Vec3 force(b.fx[c], b.fy[c], b.fz[c]);
    const Vec3 nxf(b.nfx[c], b.nfy[c], b.nfz[c]);
    p.f[j] += force;
    p.f[i] -= force;
    p.t[i] -= b.arm_i[c] * nxf;
    p.t[j] -= b.arm_j[c] * nxf;
    slip += b.slip[c];
    dash += b.dash[c];
  }
  b.count = 0;
}

template <class LawOf>
void System::sphere_contacts(double dt, const LawOf& law_of) {
  Particles& p = particles;
  double slip = 0.0;
  double dash = 0.0;
  // Raw double pointers, component by component (see Scalar3 for why not Eigen here). The
  // stores to forces cannot then be assumed to move the arrays.
  const std::uint32_t* partner = neighbors_.partner.data();
  const double* inv_m = contact_inv_mass_.data();
  const double* x = p.x.data()->data();
  const double* v = p.v.data()->data();
  const double* w = p.w.data()->data();
  const double* radius = p.radius.data();
  double* f = p.f.data()->data();
  double* t = p.t.data()->data();
  double* shear = pair_shear_.data()->data();
  double* fn = pair_fn_.data();
  refresh_history_flags();
  std::uint32_t* touching = touching_.data();
  std::uint8_t* has_history = has_history_.data();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    // Two passes per sphere: find the touching partners, then evaluate only those, so the
    // evaluation loop has no unpredictable branch and consecutive contacts can overlap.
    const std::uint32_t count = touching_partners(i, touching);
    if (count == 0) continue;
    const Scalar3 xi{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    const Scalar3 vi{v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    const Scalar3 wi{w[3 * i], w[3 * i + 1], w[3 * i + 2]};
    const double ri = radius[i];
    const double inv_mi = inv_m[i];
    // Sphere i's force and torque are summed here and stored once, not once per pair.
    Scalar3 fi{0.0, 0.0, 0.0};
    Scalar3 ti{0.0, 0.0, 0.0};
    for (std::uint32_t c = 0; c < count; ++c) {
      const std::uint32_t k = touching[c];
      const std::size_t j = partner[k];
      const double dx = x[3 * j] - xi.x;
      const double dy = x[3 * j + 1] - xi.y;
      const double dz = x[3 * j + 2] - xi.z;
      const double rj = radius[j];
      const double rsum = ri + rj;
      const double r2 = dx * dx + dy * dy + dz * dz;
      double* sk = shear + 3 * k;
      const PairLaw pl = law_of(i, j);
      if (pl.law == nullptr) continue;
      const double r = std::sqrt(r2);
      const double inv_r = 1.0 / r;
      const Scalar3 n{dx * inv_r, dy * inv_r, dz * inv_r};
      const double overlap = rsum - r;
      const double arm_i = ri - 0.5 * overlap;
      const double arm_j = rj - 0.5 * overlap;
      // Velocity of j relative to i at the contact point: v_j - w_j x (arm_j n) - v_i - w_i x (arm_i n).
      const double* wj = w + 3 * j;
      const double* vj = v + 3 * j;
      const Scalar3 v_rel{
          vj[0] - arm_j * (wj[1] * n.z - wj[2] * n.y) - vi.x - arm_i * (wi.y * n.z - wi.z * n.y),
          vj[1] - arm_j * (wj[2] * n.x - wj[0] * n.z) - vi.y - arm_i * (wi.z * n.x - wi.x * n.z),
          vj[2] - arm_j * (wj[0] * n.y - wj[1] * n.x) - vi.z - arm_i * (wi.x * n.y - wi.y * n.x)};
      const ScalarContactResult res = evaluate_linear_scalar(
          *pl.law, n, overlap, v_rel, effective_mass(inv_mi + inv_m[j], i, j), pl.kn, pl.ks, dt, sk);
      fn[k] = res.normal_force;
      has_history[k] = 1;
      const Scalar3& fc = res.force;
      double* fj = f + 3 * j;
      fj[0] += fc.x;
      fj[1] += fc.y;
      fj[2] += fc.z;
      fi.x -= fc.x;
      fi.y -= fc.y;
      fi.z -= fc.z;
      // Torques: -arm (n x F) on both spheres.
      const Scalar3 nxf{n.y * fc.z - n.z * fc.y, n.z * fc.x - n.x * fc.z, n.x * fc.y - n.y * fc.x};
      ti.x -= arm_i * nxf.x;
      ti.y -= arm_i * nxf.y;
      ti.z -= arm_i * nxf.z;
      double* tj = t + 3 * j;
      tj[0] -= arm_j * nxf.x;
      tj[1] -= arm_j * nxf.y;
      tj[2] -= arm_j * nxf.z;
      slip += res.slip_energy;
      dash += res.dashpot_energy;
    }
    f[3 * i] += fi.x;
    f[3 * i + 1] += fi.y;
    f[3 * i + 2] += fi.z;
    t[3 * i] += ti.x;
    t[3 * i + 1] += ti.y;
    t[3 * i + 2] += ti.z;
  }
  energy.slip += slip;
  energy.dashpot += dash;
}

void System::compute_bonds(double dt) {
  Particles& p = particles;
  // Stress corrosion needs each bond's law; looked up only when some bond law has it on.
  const bool corrosion = dt > 0.0 && std::any_of(laws.bond_laws.begin(), laws.bond_laws.end(),
                                                 [](const ParallelBondLaw& l) { return l.psc_rate > 0.0; });
  const bool viscous = std::any_of(laws.bond_laws.begin(), laws.bond_laws.end(), [](const ParallelBondLaw& l) {
    return l.damping_normal > 0.0 || l.damping_shear > 0.0;
  });
  const bool nonlinear = std::any_of(laws.bond_laws.begin(), laws.bond_laws.end(),
                                     [](const ParallelBondLaw& l) { return NonlinearBondParams::of(l).on(); });
  breaks_before_ = bonds.breaks.size();
  // The linear bond with no dashpot and no stress corrosion (every chamber model) goes through
  // the SIMD batch.
  if (!corrosion && !viscous && !nonlinear) {
    batched_bonds(dt);
    return;
  }
  // Pass 1, the bond axes: one root and one division per bond, independent of one another, so
  // the core overlaps many bonds; in one loop they would head every bond's long chain.
  bond_axis_.resize(bonds.size());
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bond_acts_here(bonds, p.n_owned, k)) continue;
    const auto i = static_cast<std::size_t>(bonds.ia[k]);
    const auto j = static_cast<std::size_t>(bonds.ib[k]);
    const Vec3 d = domain.minimum_image(p.x[j] - p.x[i]);
    const double r = d.norm();
    bond_axis_[k] = BondAxis{d / r, r};
  }
  // Pass 2, the bonds themselves.
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bond_acts_here(bonds, p.n_owned, k)) continue;
    const auto i = static_cast<std::size_t>(bonds.ia[k]);
    const auto j = static_cast<std::size_t>(bonds.ib[k]);
    const double overlap0 = bonds.section[k].overlap0;
    const Vec3 nrm = bond_axis_[k].n;
    const double r = bond_axis_[k].r;
    const Vec3 d = r * nrm;
    const double gap = r - p.radius[i] - p.radius[j];
    if (overlap0 > 0.0 && gap < 0.0) {
      // Incremental contact: cancel the contact force of the overlap the pair had when bonded.
      const Vec3 fc = (bonds.section[k].contact_kn * std::min(-gap, overlap0)) * nrm;
      p.f[i] += fc;
      p.f[j] -= fc;
    }
    if (bonds.broken[k]) continue;
    const Vec3 arm_i = (p.radius[i] + 0.5 * gap) * nrm;
    const Vec3 arm_j = arm_i - d;
    const Vec3 v_rel = (p.v[j] + p.w[j].cross(arm_j)) - (p.v[i] + p.w[i].cross(arm_i));
    const Vec3 w_rel = p.w[j] - p.w[i];
    const BondResult res = nonlinear ? evaluate_bond_law(k, nrm, v_rel, w_rel, dt)
                                     : evaluate_parallel_bond(bonds.section[k], nrm, v_rel, w_rel, dt, bonds.state[k], corrosion);
    if (res.failure != BondFailure::none) {
      break_bond(k, p.x[i] + arm_i, res, dt, nonlinear ? bond_energy(k) : bond_strain_energy(bonds.section[k], bonds.state[k]));
      continue;
    }
    if (corrosion) [[unlikely]] corrode_bond(k, res.sigma, dt);
    const Vec3 force = viscous ? Vec3(res.force + bond_dashpot(k, nrm, v_rel, dt)) : res.force;
    p.f[j] += force;
    p.f[i] -= force;
    p.t[j] += arm_j.cross(force) + res.moment;
    p.t[i] -= arm_i.cross(force) + res.moment;
  }
}

void System::break_bond(std::size_t k, const Vec3& centre, const BondResult& res, double dt, double released) {
  BreakEvent e;
  e.time = time + dt;
  e.step = dt > 0.0 ? step + 1 : step;
  e.position = centre;
  e.mode = res.failure;
  e.sigma = res.sigma;
  e.tau = res.tau;
  e.radius = bonds.section[k].radius;
  e.a = bonds.a[k];
  e.b = bonds.b[k];
  e.body = bonds.body[k];
  energy.bond_released += released;
  bonds.mark_broken(k, e);
}

void System::batched_bonds(double dt) {
  constexpr std::size_t prefetch_ahead = 8;
  BondBatch& b = *bond_batch_;
  const Particles& p = particles;
  b.count = 0;
  const std::size_t n = bonds.size();
  for (std::size_t k = 0; k < n; ++k) {
    // The loads that stall this loop are the first touches of a bond's record and of sphere j:
    // ask for those of the bond eight ahead.
    if (k + prefetch_ahead < n) {
      const std::size_t q = k + prefetch_ahead;
      // A record may straddle two cache lines: touch its first and its last byte.
      const auto* section = reinterpret_cast<const char*>(bonds.section.data() + q);
      const auto* state = reinterpret_cast<const char*>(bonds.state.data() + q);
      __builtin_prefetch(section);
      __builtin_prefetch(section + sizeof(BondSection) - 1);
      __builtin_prefetch(state);
      __builtin_prefetch(state + sizeof(BondState) - 1);
      if (const std::int64_t jq = bonds.ib[q]; jq >= 0) {
        __builtin_prefetch(&p.x[static_cast<std::size_t>(jq)]);
        __builtin_prefetch(&p.v[static_cast<std::size_t>(jq)]);
        __builtin_prefetch(&p.w[static_cast<std::size_t>(jq)]);
      }
    }
    if (!bond_acts_here(bonds, p.n_owned, k)) continue;
    const auto i = static_cast<std::size_t>(bonds.ia[k]);
    const auto j = static_cast<std::size_t>(bonds.ib[k]);
    const BondSection& s = bonds.section[k];
    const std::size_t c = b.count++;
    b.k[c] = static_cast<std::uint32_t>(k);
    const Vec3 d = domain.minimum_image(p.x[j] - p.x[i]);
    b.dx[c] = d[0], b.dy[c] = d[1], b.dz[c] = d[2];
    b.ri[c] = p.radius[i], b.rj[c] = p.radius[j];
    b.vix[c] = p.v[i][0], b.viy[c] = p.v[i][1], b.viz[c] = p.v[i][2];
    b.vjx[c] = p.v[j][0], b.vjy[c] = p.v[j][1], b.vjz[c] = p.v[j][2];
    b.wix[c] = p.w[i][0], b.wiy[c] = p.w[i][1], b.wiz[c] = p.w[i][2];
    b.wjx[c] = p.w[j][0], b.wjy[c] = p.w[j][1], b.wjz[c] = p.w[j][2];
    b.radius[c] = s.radius, b.kn[c] = s.kn, b.ks[c] = s.ks;
    b.sigma_c[c] = s.sigma_c, b.cohesion[c] = s.cohesion, b.tan_phi[c] = s.tan_phi, b.beta[c] = s.beta;
    const BondState& st = bonds.state[k];
    b.fn[c] = st.fn, b.fsx[c] = st.fs[0], b.fsy[c] = st.fs[1], b.fsz[c] = st.fs[2];
    b.mt[c] = st.mt, b.mbx[c] = st.mb[0], b.mby[c] = st.mb[1], b.mbz[c] = st.mb[2];
    if (b.count == BondBatch::capacity) flush_bond_batch(dt);
  }
  if (b.count > 0) flush_bond_batch(dt);
}

void System::flush_bond_batch(double dt) {
  BondBatch& b = *bond_batch_;
  b.pad();
  evaluate_parallel_bond_batch(dt, b);
  Particles& p = particles;
  // In bond order, as the scalar loop: each sphere's forces are summed in the same order.
  for (std::size_t c = 0; c < b.count; ++c) {
    const std::size_t k = b.k[c];
    const auto i = static_cast<std::size_t>(bonds.ia[k]);
    const auto j = static_cast<std::size_t>(bonds.ib[k]);
    const BondSection& s = bonds.section[k];
    const Vec3 nrm(b.nx[c], b.ny[c], b.nz[c]);
    const double gap = b.gap[c];
    if (s.overlap0 > 0.0 && gap < 0.0) {
      // Incremental contact: cancel the contact force of the overlap the pair had when bonded.
      const Vec3 fc = (s.contact_kn * std::min(-gap, s.overlap0)) * nrm;
      p.f[i] += fc;
      p.f[j] -= fc;
    }
    if (bonds.broken[k]) continue;
    BondState& st = bonds.state[k];
    st.fn = b.fn[c];
    st.fs = Vec3(b.fsx[c], b.fsy[c], b.fsz[c]);
    st.mt = b.mt[c];
    st.mb = Vec3(b.mbx[c], b.mby[c], b.mbz[c]);
    const Vec3 arm_i = (p.radius[i] + 0.5 * gap) * nrm;
    const Vec3 arm_j = arm_i - b.r[c] * nrm;
    if (b.failure[c] != 0.0) [[unlikely]] {
      BondResult res;
      res.failure = static_cast<BondFailure>(static_cast<int>(b.failure[c]));  // BondBatch::failure holds its value
      parallel_bond_stresses(s, st, res.sigma, res.tau);
      break_bond(k, p.x[i] + arm_i, res, dt, bond_strain_energy(s, st));
      continue;
    }
    const Vec3 force(b.fx[c], b.fy[c], b.fz[c]);
    const Vec3 moment(b.mx[c], b.my[c], b.mz[c]);
    p.f[j] += force;
    p.f[i] -= force;
    p.t[j] += arm_j.cross(force) + moment;
    p.t[i] -= arm_i.cross(force) + moment;
  }
  b.count = 0;
}

void System::compute_wall_contacts(double dt) {
  Particles& p = particles;
  for (auto& wall : walls) {
    wall.force.setZero();
    wall.contact_stiffness = 0.0;
  }
  WallTouch touches[wall_slots];
  double slip = 0.0;
  double dash = 0.0;
  double work = 0.0;
  for (auto& c : wall_candidates_) {
    const std::size_t i = c.sphere;
    Wall& wall = walls[c.wall];
    const double ri = p.radius[i];
    const int nt = wall.geometry().query(p.x[i], ri, touches, wall_slots);
    bool seen[wall_slots] = {false, false, false, false};
    for (int t = 0; t < nt; ++t) {
      const double overlap = ri - touches[t].distance;
      if (overlap <= 0.0) continue;
      const LinearContactLaw* law = laws.contact(wall.material(), p.material[i]);
      if (law == nullptr) continue;
      int slot = -1;
      for (int s = 0; s < wall_slots; ++s)
        if (c.slots[static_cast<std::size_t>(s)].used && c.slots[static_cast<std::size_t>(s)].feature == touches[t].feature) slot = s;
      if (slot < 0) {
        for (int s = 0; s < wall_slots && slot < 0; ++s)
          if (!c.slots[static_cast<std::size_t>(s)].used && !seen[s]) slot = s;
        if (slot < 0) continue;
        c.slots[static_cast<std::size_t>(slot)] = WallSlot{touches[t].feature, true, Vec3::Zero()};
      }
      seen[slot] = true;
      WallSlot& s = c.slots[static_cast<std::size_t>(slot)];
      // The wall is body i of the law (n from wall to sphere), the sphere is body j.
      const Vec3& nrm = touches[t].normal;
      const double arm = ri - 0.5 * overlap;
      const Vec3 v_rel = (p.v[i] - p.w[i].cross(arm * nrm)) - wall.velocity();
      const double kn = law->normal_stiffness(ri, infinite_radius);
      const double ks = law->shear_stiffness(ri, infinite_radius);
      ContactResult res;
      if (law->effects.any()) [[unlikely]] {
        // A wall is a partner of infinite radius at rest in rotation: R* = Rbar = ri.
        const EffectContactInput in{Scalar3{nrm[0], nrm[1], nrm[2]}, overlap, Scalar3{v_rel[0], v_rel[1], v_rel[2]},
                                    Scalar3{p.w[i][0], p.w[i][1], p.w[i][2]}, 1.0 / p.inv_mass[i], ri, kn, ks};
        const EffectContactResult r = evaluate_contact_effects(*law, in, dt, s.shear.data(), s.extra.data());
        res.force = Vec3(r.force.x, r.force.y, r.force.z);
        res.slip_energy = r.slip_energy;
        res.dashpot_energy = r.dashpot_energy;
        p.t[i] += Vec3(r.moment.x, r.moment.y, r.moment.z);
      } else {
        res = evaluate_linear(*law, nrm, overlap, v_rel, 1.0 / p.inv_mass[i], kn, ks, dt, s.shear);
      }
      s.normal_force = res.force.dot(nrm);
      p.f[i] += res.force;
      p.t[i] -= arm * nrm.cross(res.force);
      wall.force -= res.force;
      wall.contact_stiffness += kn;
      slip += res.slip_energy;
      dash += res.dashpot_energy;
      work += res.force.dot(wall.velocity()) * dt;
    }
    for (int s = 0; s < wall_slots; ++s) {
      if (!seen[s]) c.slots[static_cast<std::size_t>(s)] = WallSlot{};
    }
  }
  energy.slip += slip;
  energy.dashpot += dash;
  energy.wall_work += work;
  breaks_counted_by_walls_ = -1.0;
  if (walls.empty()) return;
  // Every rank must see the same wall force to move the wall the same way. The last slot
  // counts this step's breaks, so that finding them costs no reduction of its own.
  wall_reduce_.resize(walls.size() * 4 + 1);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    wall_reduce_[4 * w + 0] = walls[w].force[0];
    wall_reduce_[4 * w + 1] = walls[w].force[1];
    wall_reduce_[4 * w + 2] = walls[w].force[2];
    wall_reduce_[4 * w + 3] = walls[w].contact_stiffness;
  }
  wall_reduce_.back() = static_cast<double>(bonds.breaks.size() - breaks_before_);
  reducer().sum(wall_reduce_);
  breaks_counted_by_walls_ = wall_reduce_.back();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = Vec3(wall_reduce_[4 * w], wall_reduce_[4 * w + 1], wall_reduce_[4 * w + 2]);
    walls[w].contact_stiffness = wall_reduce_[4 * w + 3];
  }
}

void System::first_half_kick_and_drift() {
  Particles& p = particles;
  const double half = 0.5 * settings.dt;
  const double dt = settings.dt;
  // The displacement since the last rebuild is measured here, while x is in registers.
  const Vec3 g = settings.gravity;
  const bool tracked = x_at_rebuild_.size() == p.n_owned;
  double max_d2 = tracked ? 0.0 : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const std::uint8_t fix = p.fixity[i];
    if (fix == 0) [[likely]] {
      p.v[i] += (half * p.inv_mass[i]) * p.f[i];
      p.w[i] += (half * p.inv_inertia[i]) * p.t[i];
    } else {
      kick_free_components(p, i, half);
    }
    p.x[i] += dt * p.v[i];
    if (tracked) max_d2 = std::max(max_d2, (p.x[i] - x_at_rebuild_[i]).squaredNorm());
    // The force of this step starts from the weight; set here, while the lines are in cache,
    // instead of in another pass in compute_forces().
    p.f[i] = p.mass[i] * g;
    p.t[i].setZero();
  }
  max_drift2_ = max_d2;
  forces_reset_at_ = rebuilds_;
}

void System::damp_and_second_half_kick() {
  Particles& p = particles;
  const double half = 0.5 * settings.dt;
  const double alpha = settings.local_damping;
  const double viscous = settings.viscous_damping;
  double unbalanced = 0.0;
  std::int64_t free_count = 0;
  double dissipated = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const std::uint8_t fix = p.fixity[i];
    // The unbalanced force (before damping) feeds the solve ratio.
    if (!translation_fixed(fix)) {
      unbalanced += p.f[i].norm();
      ++free_count;
    }
    if (alpha > 0.0) damp_sphere(p, i, alpha, dissipated);
    if (viscous > 0.0) damp_viscous(p, i, viscous, dissipated);
    if (fix == 0) [[likely]] {
      p.v[i] += (half * p.inv_mass[i]) * p.f[i];
      p.w[i] += (half * p.inv_inertia[i]) * p.t[i];
    } else {
      kick_free_components(p, i, half);
    }
  }
  unbalanced_sum_ = unbalanced;
  unbalanced_count_ = free_count;
  if (alpha > 0.0 || viscous > 0.0) energy.local_damping += dissipated * settings.dt;
}

}  // namespace ballast
