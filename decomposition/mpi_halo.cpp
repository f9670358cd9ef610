#include "decomposition/mpi_halo.hpp"

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/core/id_map.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <stdexcept>
#include <string>

namespace ballast::mpi {
namespace {

constexpr int tag_migrate = 101;
constexpr int tag_ghost_build = 102;
constexpr int tag_update = 103;
constexpr int tag_reverse = 104;
constexpr int tag_reverse_sum = 105;

/// Appends every field of sphere i to `buf`.
void pack_sphere(Particles& p, std::size_t i, ByteBuffer& buf) {
  p.for_each_field([&](const FieldInfo&, auto& vec) { buf.put(vec[i]); });
}

/// Reads every field of one sphere from `buf` into entry k.
void unpack_sphere(Particles& p, std::size_t k, ByteBuffer& buf) {
  p.for_each_field([&](const FieldInfo&, auto& vec) {
    using T = typename std::decay_t<decltype(vec)>::value_type;
    vec[k] = buf.get<T>();
  });
}

void pack_history(const ContactHistory& h, const IdMap& leaving, int rank_count, std::vector<ByteBuffer>& out,
                  std::vector<std::int64_t>& counts, const std::vector<int>& dest_of) {
  std::fill(counts.begin(), counts.end(), 0);
  // Two passes: count per destination first so the count can lead the entries.
  h.for_each([&](const ContactKey& key, std::span<const double>) {
    const std::int64_t slot = leaving.find(key.a);
    if (slot != IdMap::npos) ++counts[static_cast<std::size_t>(dest_of[static_cast<std::size_t>(slot)])];
  });
  for (int r = 0; r < rank_count; ++r) out[static_cast<std::size_t>(r)].put(counts[static_cast<std::size_t>(r)]);
  h.for_each([&](const ContactKey& key, std::span<const double> values) {
    const std::int64_t slot = leaving.find(key.a);
    if (slot == IdMap::npos) return;
    ByteBuffer& b = out[static_cast<std::size_t>(dest_of[static_cast<std::size_t>(slot)])];
    b.put(key);
    for (double v : values) b.put(v);
  });
}

void unpack_history(ContactHistory& h, ByteBuffer& buf) {
  const auto n = buf.get<std::int64_t>();
  std::vector<double> values(static_cast<std::size_t>(h.width()));
  for (std::int64_t e = 0; e < n; ++e) {
    const auto key = buf.get<ContactKey>();
    for (double& v : values) v = buf.get<double>();
    h.store(key, values);
  }
}

void put_state(ByteBuffer& b, const BondState& st) {
  b.put(st.fn);
  b.put(st.fs);
  b.put(st.mt);
  b.put(st.mb);
  b.put(st.un);
  b.put(st.up);
}

BondState get_state(ByteBuffer& b) {
  BondState st;
  st.fn = b.get<double>();
  st.fs = b.get<Vec3>();
  st.mt = b.get<double>();
  st.mb = b.get<Vec3>();
  st.un = b.get<double>();
  st.up = b.get<double>();
  return st;
}

}  // namespace

MpiHalo::MpiHalo(MPI_Comm comm, DecompositionSettings settings)
    : reducer_(comm), comm_(comm), settings_(settings) {
  rank_ = reducer_.rank();
  size_ = reducer_.size();
  send_.resize(static_cast<std::size_t>(size_));
  recv_.resize(static_cast<std::size_t>(size_));
  // The per-step update sends exactly position, velocity and angular velocity.
  for (const FieldInfo& f : Particles::fields()) {
    const bool per_step = (f.uses & use_ghost) != 0;
    const bool expected = f.name == "position" || f.name == "velocity" || f.name == "angular_velocity";
    if (per_step != expected) throw std::logic_error("MpiHalo: the per-step ghost fields changed");
  }
}

std::vector<double> MpiHalo::cell_work(const Particles& p, std::span<const double> work) const {
  std::vector<double> w(partition_.cell_count(), 0.0);
  for (std::size_t i = 0; i < p.n_owned; ++i) w[partition_.cell_of(p.x[i])] += i < work.size() ? work[i] : 1.0;
  return w;
}

void MpiHalo::setup_partition(const Particles& p, const Domain& domain, double cutoff, std::span<const double> work,
                              bool first) {
  const bool new_grid = cutoff > grid_cutoff_ || domain.lo != grid_domain_.lo || domain.hi != grid_domain_.hi ||
                        domain.periodic != grid_domain_.periodic;
  const bool check = new_grid || rebalance_due_ ||
                     (settings_.rebalance_every > 0 && stats_.exchanges % settings_.rebalance_every == 0);
  if (new_grid) {
    // Cells at least cutoff / m wide, so a stencil of m cells around finds every partner.
    grid_cutoff_ = cutoff;
    grid_domain_ = domain;
    partition_.set_grid(domain, cutoff / settings_.cells_per_cutoff, size_);
  }
  if (!check) return;
  rebalance_due_ = false;
  std::vector<double> w = cell_work(p, work);
  // Before the first distribution every rank holds every sphere: the work is already global.
  if (!first) reducer_.sum(w);
  stats_.imbalance = partition_.imbalance(w);
  if (new_grid || stats_.imbalance > settings_.rebalance_threshold) {
    partition_.assign(w, settings_.method, settings_.cut_axes);
    if (!new_grid) ++stats_.repartitions;
    stats_.imbalance = partition_.imbalance(w);
  }
}

void MpiHalo::exchange(Particles& p, const Domain& domain, double ghost_cutoff, OwnedState& owned) {
  p.drop_ghosts();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    domain.wrap(p.x[i]);
    // Wrapping lo - tiny rounds to exactly hi, the same point as lo. Left at hi, the sphere would
    // be owned and imaged as one of cell 0 while sitting a box length away from it, and its
    // contacts across the periodic face would be missed: store it at lo.
    for (int k = 0; k < 3; ++k)
      if (domain.periodic[k] && p.x[i][k] >= domain.hi[k]) p.x[i][k] = domain.lo[k];
  }
  const bool first = !distributed_;
  setup_partition(p, domain, ghost_cutoff, owned.work, first);
  if (first) {
    keep_own(p, owned);
    distributed_ = true;
  } else {
    migrate(p, owned);
  }
  build_ghosts(p, domain);
  ++stats_.exchanges;
}

void MpiHalo::keep_own(Particles& p, OwnedState& owned) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (partition_.rank_of(p.x[i]) != rank_) continue;
    if (out != i) p.copy_entry(i, out);
    ++out;
  }
  p.n_owned = out;
  p.resize(out);
  IdMap mine;
  mine.reset(out);
  for (std::size_t i = 0; i < out; ++i) mine.insert(p.id[i], static_cast<std::int64_t>(i));
  std::vector<std::uint8_t> keep(owned.bonds.size());
  for (std::size_t k = 0; k < keep.size(); ++k) keep[k] = mine.find(owned.bonds.a[k]) != IdMap::npos;
  owned.bonds.keep_only(keep);
}

void MpiHalo::migrate(Particles& p, OwnedState& owned) {
  const auto nranks = static_cast<std::size_t>(size_);
  for (auto& b : send_) b.clear();
  // Spheres that leave, with their destination; `leaving` maps their ID to a slot in dest_of.
  // Scratch kept between exchanges so a rebuild does not allocate once it has grown.
  std::vector<int>& dest_of = dest_of_;
  std::vector<std::int64_t>& counts = counts_;
  std::vector<std::uint8_t>& stays = stays_;
  dest_of.clear();
  counts.assign(nranks, 0);
  stays.assign(p.n_owned, 1);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const int r = partition_.rank_of(p.x[i]);
    if (r == rank_) continue;
    stays[i] = 0;
    dest_of.push_back(r);
    ++counts[static_cast<std::size_t>(r)];
  }
  IdMap& leaving = leaving_;
  leaving.reset(dest_of.size());
  for (std::size_t i = 0, slot = 0; i < p.n_owned; ++i)
    if (!stays[i]) leaving.insert(p.id[i], static_cast<std::int64_t>(slot++));
  // Message layout per destination: spheres, pair histories, wall histories, bonds.
  for (std::size_t r = 0; r < nranks; ++r) send_[r].put(counts[r]);
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (stays[i]) continue;
    pack_sphere(p, i, send_[static_cast<std::size_t>(dest_of[static_cast<std::size_t>(leaving.find(p.id[i]))])]);
  }
  pack_history(owned.pair_history, leaving, size_, send_, counts, dest_of);
  pack_history(owned.wall_history, leaving, size_, send_, counts, dest_of);
  BondStore& bonds = owned.bonds;
  std::vector<std::uint8_t>& keep = keep_;
  keep.assign(bonds.size(), 1);
  std::fill(counts.begin(), counts.end(), 0);
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const std::int64_t slot = leaving.find(bonds.a[k]);
    if (slot == IdMap::npos) continue;
    keep[k] = 0;
    ++counts[static_cast<std::size_t>(dest_of[static_cast<std::size_t>(slot)])];
  }
  for (std::size_t r = 0; r < nranks; ++r) send_[r].put(counts[r]);
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (keep[k]) continue;
    ByteBuffer& b = send_[static_cast<std::size_t>(dest_of[static_cast<std::size_t>(leaving.find(bonds.a[k]))])];
    b.put(bonds.a[k]);
    b.put(bonds.b[k]);
    b.put(bonds.section[k]);
    put_state(b, bonds.state[k]);
    b.put(bonds.broken[k]);
    b.put(bonds.body[k]);
  }
  // Nothing moves on one rank (spheres outside the box on a periodic axis were wrapped).
  send_[static_cast<std::size_t>(rank_)].clear();
  stats_.exchange_bytes += all_to_all(tag_migrate);

  // Drop what left, then append what arrived, in rank order.
  std::size_t out = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (!stays[i]) continue;
    if (out != i) p.copy_entry(i, out);
    ++out;
  }
  p.n_owned = out;
  p.resize(out);
  bonds.keep_only(keep);
  for (std::size_t r = 0; r < nranks; ++r) {
    if (static_cast<int>(r) == rank_ || recv_[r].size() == 0) continue;
    ByteBuffer& b = recv_[r];
    const auto n = b.get<std::int64_t>();
    const std::size_t base = p.n_owned;
    p.resize(base + static_cast<std::size_t>(n));
    p.n_owned = base + static_cast<std::size_t>(n);
    for (std::int64_t s = 0; s < n; ++s) unpack_sphere(p, base + static_cast<std::size_t>(s), b);
    stats_.migrated += n;
    unpack_history(owned.pair_history, b);
    unpack_history(owned.wall_history, b);
    const auto nb = b.get<std::int64_t>();
    for (std::int64_t k = 0; k < nb; ++k) {
      const auto a = b.get<ParticleId>();
      const auto q = b.get<ParticleId>();
      const auto section = b.get<BondSection>();
      const BondState state = get_state(b);
      const auto broken = b.get<std::uint8_t>();
      const auto body = b.get<BodyId>();
      bonds.append(a, q, section, state, broken != 0, body);
    }
  }
}

void MpiHalo::find_cell_targets(const std::array<int, 3>& c, const Domain& domain) {
  const auto dims = partition_.dims();
  const Vec3 len = domain.length();
  const int m = settings_.cells_per_cutoff;
  const std::size_t first = cell_targets_.size();
  for (int dz = -m; dz <= m; ++dz)
    for (int dy = -m; dy <= m; ++dy)
      for (int dx = -m; dx <= m; ++dx) {
        int nc[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
        Vec3 shift = Vec3::Zero();
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
          if (nc[k] >= 0 && nc[k] < dims[k]) continue;
          if (!domain.periodic[k]) {
            inside = false;
            break;
          }
          // A cell across the low face sees this sphere one box length higher, and vice versa.
          // A periodic axis is more than two cutoffs long, so one wrap reaches any stencil cell.
          shift[k] = nc[k] < 0 ? len[k] : -len[k];
          nc[k] = nc[k] < 0 ? nc[k] + dims[k] : nc[k] - dims[k];
        }
        if (!inside) continue;
        const int q = partition_.owner(partition_.index(nc[0], nc[1], nc[2]));
        if (q == rank_ && shift.squaredNorm() == 0.0) continue;
        bool seen = false;
        for (std::size_t t = first; t < cell_targets_.size() && !seen; ++t)
          seen = cell_targets_[t].rank == q && cell_targets_[t].shift == shift;
        if (!seen) cell_targets_.push_back(GhostTarget{q, shift});
      }
}

void MpiHalo::build_ghosts(Particles& p, const Domain& domain) {
  const auto nranks = static_cast<std::size_t>(size_);
  std::vector<std::vector<Ghost>>& by_rank = by_rank_;
  by_rank.resize(nranks);
  for (auto& list : by_rank) list.clear();
  const auto dims = partition_.dims();
  // Targets depend on the cell only: find them once per occupied cell, not once per sphere.
  for (std::size_t cell : touched_cells_) cell_slot_[cell] = -1;  // from the last exchange's grid
  touched_cells_.clear();
  cell_slot_.resize(partition_.cell_count(), -1);
  cell_target_range_.clear();
  cell_targets_.clear();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    std::array<int, 3> c = partition_.coords_of(p.x[i]);
    for (int k = 0; k < 3; ++k)
      if (!domain.periodic[k]) c[k] = std::clamp(c[k], 0, dims[k] - 1);
      else c[k] = ((c[k] % dims[k]) + dims[k]) % dims[k];
    const std::size_t cell = partition_.index(c[0], c[1], c[2]);
    if (cell_slot_[cell] < 0) {
      // The cell's targets are [cell_target_range_[slot], cell_target_range_[slot + 1]).
      cell_slot_[cell] = static_cast<std::int32_t>(cell_target_range_.size());
      touched_cells_.push_back(cell);
      cell_target_range_.push_back(static_cast<std::uint32_t>(cell_targets_.size()));
      find_cell_targets(c, domain);
      cell_target_range_.push_back(static_cast<std::uint32_t>(cell_targets_.size()));
    }
    const auto slot = static_cast<std::size_t>(cell_slot_[cell]);
    for (std::size_t t = cell_target_range_[slot]; t < cell_target_range_[slot + 1]; ++t) {
      const GhostTarget& tg = cell_targets_[t];
      by_rank[static_cast<std::size_t>(tg.rank)].push_back(Ghost{static_cast<std::uint32_t>(i), tg.shift});
    }
  }
  // Ghost-build message: count, then per ghost its shift and every field.
  for (auto& b : send_) b.clear();
  // Plans are overwritten in place (assign keeps their capacity) rather than rebuilt.
  std::size_t plans = 0;
  for (std::size_t r = 0; r < nranks; ++r) {
    if (by_rank[r].empty()) continue;
    if (plans == sends_.size()) sends_.emplace_back();
    SendPlan& plan = sends_[plans++];
    plan.rank = static_cast<int>(r);
    plan.ghosts.assign(by_rank[r].begin(), by_rank[r].end());
    if (static_cast<int>(r) == rank_) continue;
    ByteBuffer& b = send_[r];
    b.put(static_cast<std::int64_t>(plan.ghosts.size()));
    for (const Ghost& g : plan.ghosts) {
      b.put(g.shift);
      pack_sphere(p, g.source, b);
    }
  }
  sends_.resize(plans);
  stats_.exchange_bytes += all_to_all(tag_ghost_build);

  // Append ghosts in rank order; this rank's periodic self-images sit at its own position.
  recvs_.clear();
  const std::size_t n_owned = p.n_owned;
  for (std::size_t r = 0; r < nranks; ++r) {
    const std::size_t first = p.id.size();  // entries so far (n_ghost is set at the end)
    if (static_cast<int>(r) == rank_) {
      auto self = std::find_if(sends_.begin(), sends_.end(), [&](const SendPlan& s) { return s.rank == rank_; });
      if (self == sends_.end()) continue;
      p.resize(first + self->ghosts.size());
      for (std::size_t g = 0; g < self->ghosts.size(); ++g) {
        p.copy_entry(self->ghosts[g].source, first + g);
        p.x[first + g] += self->ghosts[g].shift;
      }
      recvs_.push_back(RecvPlan{rank_, first, self->ghosts.size()});
      continue;
    }
    if (recv_[r].size() == 0) continue;
    ByteBuffer& b = recv_[r];
    const auto n = static_cast<std::size_t>(b.get<std::int64_t>());
    p.resize(first + n);
    for (std::size_t g = 0; g < n; ++g) {
      const auto shift = b.get<Vec3>();
      unpack_sphere(p, first + g, b);
      p.x[first + g] += shift;
    }
    recvs_.push_back(RecvPlan{static_cast<int>(r), first, n});
  }
  p.n_owned = n_owned;
  p.n_ghost = p.id.size() - n_owned;
  send_ranks_.clear();
  recv_ranks_.clear();
  for (const auto& s : sends_)
    if (s.rank != rank_) send_ranks_.push_back(s.rank);
  for (const auto& r : recvs_)
    if (r.rank != rank_) recv_ranks_.push_back(r.rank);
}

void MpiHalo::update_ghosts(Particles& p) {
  for (const SendPlan& s : sends_) {
    if (s.rank == rank_) continue;
    ByteBuffer& b = send_[static_cast<std::size_t>(s.rank)];
    b.clear();
    for (const Ghost& g : s.ghosts) {
      b.put(Vec3(p.x[g.source] + g.shift));
      b.put(p.v[g.source]);
      b.put(p.w[g.source]);
    }
  }
  for (const RecvPlan& r : recvs_)
    if (r.rank != rank_) recv_[static_cast<std::size_t>(r.rank)].resize(r.count * 3 * sizeof(Vec3));
  stats_.ghost_bytes += neighbour_exchange(send_ranks_, recv_ranks_, tag_update);
  for (const RecvPlan& r : recvs_) {
    if (r.rank == rank_) {
      const auto& self = *std::find_if(sends_.begin(), sends_.end(), [&](const SendPlan& s) { return s.rank == rank_; });
      for (std::size_t g = 0; g < r.count; ++g) {
        const Ghost& src = self.ghosts[g];
        p.x[r.first + g] = p.x[src.source] + src.shift;
        p.v[r.first + g] = p.v[src.source];
        p.w[r.first + g] = p.w[src.source];
      }
      continue;
    }
    ByteBuffer& b = recv_[static_cast<std::size_t>(r.rank)];
    for (std::size_t g = 0; g < r.count; ++g) {
      p.x[r.first + g] = b.get<Vec3>();
      p.v[r.first + g] = b.get<Vec3>();
      p.w[r.first + g] = b.get<Vec3>();
    }
  }
}

void MpiHalo::reverse_forces(Particles& p) {
  // Ghost contributions go back the way the ghosts came: the receive plan becomes the send side.
  for (const RecvPlan& r : recvs_) {
    if (r.rank == rank_) continue;
    ByteBuffer& b = send_[static_cast<std::size_t>(r.rank)];
    b.clear();
    for (std::size_t g = 0; g < r.count; ++g) {
      b.put(p.f[r.first + g]);
      b.put(p.t[r.first + g]);
    }
  }
  for (const SendPlan& s : sends_)
    if (s.rank != rank_) recv_[static_cast<std::size_t>(s.rank)].resize(s.ghosts.size() * 2 * sizeof(Vec3));
  stats_.ghost_bytes += neighbour_exchange(recv_ranks_, send_ranks_, tag_reverse);
  // Add in rank order (self-images at this rank's place) so the sums are reproducible.
  for (const SendPlan& s : sends_) {
    if (s.rank == rank_) {
      const auto& self = *std::find_if(recvs_.begin(), recvs_.end(), [&](const RecvPlan& r) { return r.rank == rank_; });
      for (std::size_t g = 0; g < s.ghosts.size(); ++g) {
        p.f[s.ghosts[g].source] += p.f[self.first + g];
        p.t[s.ghosts[g].source] += p.t[self.first + g];
      }
      continue;
    }
    ByteBuffer& b = recv_[static_cast<std::size_t>(s.rank)];
    for (const Ghost& g : s.ghosts) {
      p.f[g.source] += b.get<Vec3>();
      p.t[g.source] += b.get<Vec3>();
    }
  }
  for (std::size_t i = p.n_owned; i < p.size(); ++i) {
    p.f[i].setZero();
    p.t[i].setZero();
  }
}

void MpiHalo::reverse_sum(std::span<double> values, std::size_t width) {
  // The same plan and order as reverse_forces(), with `width` doubles per ghost.
  for (const RecvPlan& r : recvs_) {
    if (r.rank == rank_) continue;
    ByteBuffer& b = send_[static_cast<std::size_t>(r.rank)];
    b.clear();
    for (std::size_t g = 0; g < r.count; ++g)
      for (std::size_t c = 0; c < width; ++c) b.put(values[(r.first + g) * width + c]);
  }
  for (const SendPlan& s : sends_)
    if (s.rank != rank_) recv_[static_cast<std::size_t>(s.rank)].resize(s.ghosts.size() * width * sizeof(double));
  stats_.ghost_bytes += neighbour_exchange(recv_ranks_, send_ranks_, tag_reverse_sum);
  for (const SendPlan& s : sends_) {
    if (s.rank == rank_) {
      const auto& self = *std::find_if(recvs_.begin(), recvs_.end(), [&](const RecvPlan& r) { return r.rank == rank_; });
      for (std::size_t g = 0; g < s.ghosts.size(); ++g)
        for (std::size_t c = 0; c < width; ++c)
          values[s.ghosts[g].source * width + c] += values[(self.first + g) * width + c];
      continue;
    }
    ByteBuffer& b = recv_[static_cast<std::size_t>(s.rank)];
    for (const Ghost& g : s.ghosts)
      for (std::size_t c = 0; c < width; ++c) values[g.source * width + c] += b.get<double>();
  }
  const std::size_t owned_end = recvs_.empty() ? values.size() / width : recvs_.front().first;
  for (std::size_t k = owned_end * width; k < values.size(); ++k) values[k] = 0.0;
}

std::int64_t MpiHalo::all_to_all(int tag) {
  const auto nranks = static_cast<std::size_t>(size_);
  std::vector<std::int64_t>& out_sizes = out_sizes_;
  std::vector<std::int64_t>& in_sizes = in_sizes_;
  out_sizes.assign(nranks, 0);
  in_sizes.assign(nranks, 0);
  for (std::size_t r = 0; r < nranks; ++r) out_sizes[r] = static_cast<std::int64_t>(send_[r].size());
  out_sizes[static_cast<std::size_t>(rank_)] = 0;
  MPI_Alltoall(out_sizes.data(), 1, MPI_INT64_T, in_sizes.data(), 1, MPI_INT64_T, comm_);
  std::vector<int>& to = to_;
  std::vector<int>& from = from_;
  to.clear();
  from.clear();
  for (std::size_t r = 0; r < nranks; ++r) {
    if (out_sizes[r] > 0) to.push_back(static_cast<int>(r));
    recv_[r].resize(static_cast<std::size_t>(in_sizes[r]));
    if (in_sizes[r] > 0) from.push_back(static_cast<int>(r));
  }
  return neighbour_exchange(to, from, tag);
}

std::int64_t MpiHalo::neighbour_exchange(const std::vector<int>& to, const std::vector<int>& from, int tag) {
  requests_.clear();
  std::int64_t sent = 0;
  for (int r : from) {
    ByteBuffer& b = recv_[static_cast<std::size_t>(r)];
    requests_.emplace_back();
    MPI_Irecv(b.data(), static_cast<int>(b.size()), MPI_BYTE, r, tag, comm_, &requests_.back());
  }
  for (int r : to) {
    ByteBuffer& b = send_[static_cast<std::size_t>(r)];
    requests_.emplace_back();
    MPI_Isend(b.data(), static_cast<int>(b.size()), MPI_BYTE, r, tag, comm_, &requests_.back());
    sent += static_cast<std::int64_t>(b.size());
  }
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  return sent;
}

}  // namespace ballast::mpi
