#include "engine/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ballast {
namespace {

// Upper bound on cells so a sphere flying far from the packing cannot exhaust memory.
constexpr double max_cells = 1 << 24;

// More classes than this would mean radii spanning 2^255; a uint8 per sphere is enough.
constexpr std::size_t max_classes = 255;

double max_radius(const Particles& p) {
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) r = std::max(r, p.radius[i]);
  return r;
}

// Size class of a radius: its binary exponent, so radii within a factor of two share one.
int radius_exponent(double r) {
  int e = 0;
  std::frexp(r, &e);
  return e;
}

}  // namespace

PairExclusion::PairExclusion(std::size_t materials, std::vector<std::uint8_t> rules)
    : materials_(materials), rules_(std::move(rules)) {
  if (rules_.size() != materials_ * materials_)
    throw std::invalid_argument("PairExclusion: rules must be materials x materials");
  any_ = std::any_of(rules_.begin(), rules_.end(), [](std::uint8_t r) { return r != keep; });
}

void CellGrid::bin(const Particles& p, double cell_size) {
  all_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) all_[i] = static_cast<std::uint32_t>(i);
  bin(p, all_, cell_size);
}

void CellGrid::bin(const Particles& p, std::span<const std::uint32_t> members, double cell_size) {
  const std::size_t n = members.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (const std::uint32_t i : members) {
    lo = lo.cwiseMin(p.x[i]);
    hi = hi.cwiseMax(p.x[i]);
  }
  if (n == 0) lo = hi = Vec3::Zero();
  double size = std::max(cell_size, 1e-300);
  Vec3 span = hi - lo;
  auto count_cells = [&](double s) {
    double c = 1.0;
    for (int k = 0; k < 3; ++k) c *= std::floor(span[k] / s) + 1.0;
    return c;
  };
  while (count_cells(size) > max_cells) size *= 2.0;
  lo_ = lo;
  inv_size_ = 1.0 / size;
  for (int k = 0; k < 3; ++k) dims_[k] = static_cast<int>(std::floor(span[k] * inv_size_)) + 1;
  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];

  cell_.resize(n);
  start_.assign(ncell + 1, 0);
  for (std::size_t m = 0; m < n; ++m) {
    cell_[m] = cell_of(p.x[members[m]]);
    ++start_[static_cast<std::size_t>(cell_[m]) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  fill_.assign(start_.begin(), start_.end() - 1);
  sorted_.resize(n);
  for (std::size_t m = 0; m < n; ++m) sorted_[fill_[static_cast<std::size_t>(cell_[m])]++] = members[m];
}

std::array<int, 3> CellGrid::coords_of(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) {
    // Clamped in double first: a point far outside must not overflow the int conversion.
    const double u = std::clamp((x[k] - lo_[k]) * inv_size_, 0.0, static_cast<double>(dims_[k] - 1));
    c[static_cast<std::size_t>(k)] = static_cast<int>(u);
  }
  return c;
}

int CellGrid::cell_of(const Vec3& x) const {
  const auto c = coords_of(x);
  return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
}

void NeighborList::classify(const Particles& p) {
  const std::size_t n = p.size();
  // The classes present, ascending (a handful: a linear scan beats any map here).
  std::vector<int>& exponents = class_exponent_;
  exponents.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const int e = radius_exponent(p.radius[i]);
    if (std::find(exponents.begin(), exponents.end(), e) == exponents.end()) exponents.push_back(e);
  }
  std::sort(exponents.begin(), exponents.end());
  if (exponents.size() > max_classes) throw std::runtime_error("neighbour list: radii span more than 255 size classes");
  const std::size_t nc = exponents.size();
  class_rmax_.assign(nc, 0.0);
  if (class_members_.size() < nc) class_members_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) class_members_[c].clear();
  class_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int e = radius_exponent(p.radius[i]);
    const auto c = static_cast<std::size_t>(std::lower_bound(exponents.begin(), exponents.end(), e) - exponents.begin());
    class_of_[i] = static_cast<std::uint8_t>(c);
    class_rmax_[c] = std::max(class_rmax_[c], p.radius[i]);
    class_members_[c].push_back(static_cast<std::uint32_t>(i));
  }
}

void NeighborList::search(const Particles& p, std::uint32_t i, std::size_t c, bool same_class, double skin) {
  const CellGrid& g = class_grids_[c];
  const auto cc = g.coords_of(p.x[i]);
  const auto& dims = g.dims();
  const auto& start = g.start();
  const auto& sorted = g.sorted();
  const Vec3 xi = p.x[i];
  const double ri = p.radius[i];
  const double reach_i = ri + skin;
  const ParticleId idi = p.id[i];
  const bool i_owned = i < p.n_owned;
  const int x0 = std::max(cc[0] - 1, 0);
  const int x1 = std::min(cc[0] + 1, dims[0] - 1);
  for (int z = std::max(cc[2] - 1, 0); z <= std::min(cc[2] + 1, dims[2] - 1); ++z) {
    for (int y = std::max(cc[1] - 1, 0); y <= std::min(cc[1] + 1, dims[1] - 1); ++y) {
      const int row = (z * dims[1] + y) * dims[0];
      // Cells x0..x1 of one row are contiguous in the sorted array.
      const std::uint32_t k0 = start[static_cast<std::size_t>(row + x0)];
      const std::uint32_t k1 = start[static_cast<std::size_t>(row + x1) + 1];
      if (same_class) {
        for (std::uint32_t k = k0; k < k1; ++k) {
          const std::uint32_t j = sorted[k];
          if (p.id[j] <= idi) continue;
          const double cut = reach_i + p.radius[j];
          if ((p.x[j] - xi).squaredNorm() < cut * cut) add_pair(p, i, j);
        }
        continue;
      }
      for (std::uint32_t k = k0; k < k1; ++k) {
        const std::uint32_t j = sorted[k];
        // The pair lives with the lower ID; it is ours only if that sphere is owned here.
        const bool i_first = idi < p.id[j];
        if (i_first ? !i_owned : j >= p.n_owned) continue;
        // The cutoff is added up as the owner's list would: (own radius + skin) + partner's.
        const double cut = i_first ? reach_i + p.radius[j] : (p.radius[j] + skin) + ri;
        if ((p.x[j] - xi).squaredNorm() < cut * cut) add_pair(p, i_first ? i : j, i_first ? j : i);
      }
    }
  }
}

void NeighborList::add_pair(const Particles& p, std::uint32_t owner, std::uint32_t mate) {
  if (exclusion_.any() && exclusion_.excludes(p, owner, mate)) return;
  pair_owner_.push_back(owner);
  pair_partner_.push_back(mate);
}

void NeighborList::build(const Particles& p, double skin) {
  classify(p);
  const std::size_t nc = class_rmax_.size();
  if (class_grids_.size() < nc) class_grids_.resize(nc);
  // Class c's cells hold any pair of its own or a smaller class within one cell width.
  for (std::size_t c = 0; c < nc; ++c) class_grids_[c].bin(p, class_members_[c], 2.0 * class_rmax_[c] + skin);

  pair_owner_.clear();
  pair_partner_.clear();
  for (std::uint32_t i = 0; i < p.n_owned; ++i) {
    const std::size_t ci = class_of_[i];
    search(p, i, ci, true, skin);
    for (std::size_t c = ci + 1; c < nc; ++c) search(p, i, c, false, skin);
  }
  // A ghost finds the pairs it makes with owned spheres of larger classes and lower ID.
  for (std::uint32_t i = static_cast<std::uint32_t>(p.n_owned); i < p.size(); ++i) {
    for (std::size_t c = static_cast<std::size_t>(class_of_[i]) + 1; c < nc; ++c) search(p, i, c, false, skin);
  }

  // CSR by owner; a stable counting sort keeps each owner's partners in the order found.
  first.assign(p.n_owned + 1, 0);
  for (const std::uint32_t o : pair_owner_) ++first[o + 1];
  for (std::size_t i = 0; i < p.n_owned; ++i) first[i + 1] += first[i];
  cursor_.assign(first.begin(), first.end() - 1);
  partner.resize(pair_partner_.size());
  for (std::size_t k = 0; k < pair_owner_.size(); ++k) partner[cursor_[pair_owner_[k]]++] = pair_partner_[k];
}

void NeighborList::cell_order(const Particles& p, double skin, std::vector<std::size_t>& order) {
  const double rmax = max_radius(p);
  grid_.bin(p, 2.0 * rmax + skin);
  order.clear();
  for (std::uint32_t i : grid_.sorted()) {
    if (i < p.n_owned) order.push_back(i);
  }
}

}  // namespace ballast
