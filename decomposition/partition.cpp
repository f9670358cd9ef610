#include "decomposition/partition.hpp"

#include <metis.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ballast::mpi {

void CellPartition::set_grid(const Domain& domain, double min_cell, int ranks) {
  domain_ = domain;
  ranks_ = ranks;
  const Vec3 len = domain.length();
  for (int k = 0; k < 3; ++k) {
    dims_[k] = std::max(1, static_cast<int>(std::floor(len[k] / min_cell)));
    // Enough cells that every rank can get some, without exceeding a few million in total.
    size_[k] = len[k] / dims_[k];
  }
  owner_.assign(static_cast<std::size_t>(dims_[0]) * static_cast<std::size_t>(dims_[1]) *
                    static_cast<std::size_t>(dims_[2]),
                0);
}

std::array<int, 3> CellPartition::coords_of(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::floor((x[k] - domain_.lo[k]) / size_[k]));
    // The division may round a position just below hi up to cell dims: inside is inside.
    if (c[k] == dims_[k] && x[k] < domain_.hi[k]) c[k] = dims_[k] - 1;
  }
  return c;
}

std::size_t CellPartition::cell_of(const Vec3& x) const {
  std::array<int, 3> c = coords_of(x);
  for (int k = 0; k < 3; ++k) {
    if (domain_.periodic[k]) c[k] = ((c[k] % dims_[k]) + dims_[k]) % dims_[k];
    else c[k] = std::clamp(c[k], 0, dims_[k] - 1);
  }
  return index(c[0], c[1], c[2]);
}

std::vector<double> CellPartition::rank_work(std::span<const double> cell_work) const {
  std::vector<double> w(static_cast<std::size_t>(ranks_), 0.0);
  for (std::size_t c = 0; c < owner_.size(); ++c) w[static_cast<std::size_t>(owner_[c])] += cell_work[c];
  return w;
}

double CellPartition::imbalance(std::span<const double> cell_work) const {
  const std::vector<double> w = rank_work(cell_work);
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  if (total <= 0.0) return 1.0;
  return *std::max_element(w.begin(), w.end()) / (total / static_cast<double>(ranks_));
}

void CellPartition::assign(std::span<const double> cell_work, PartitionMethod method, std::array<bool, 3> cut_axes) {
  if (cell_work.size() != owner_.size()) throw std::invalid_argument("partition: work per cell has the wrong size");
  if (ranks_ == 1) {
    std::fill(owner_.begin(), owner_.end(), 0);
    return;
  }
  if (method == PartitionMethod::metis) {
    metis(cell_work);
  } else {
    if (!cut_axes[0] && !cut_axes[1] && !cut_axes[2]) throw std::invalid_argument("partition: no axis may be cut");
    bisect(cell_work, {0, 0, 0}, dims_, 0, ranks_, cut_axes);
  }
}

namespace {

/// Where to cut one axis of a cell box, and how far from its target share the work on the
/// near side is then.
struct AxisCut {
  int cut = 1;  ///< slabs on the near side
  double error = std::numeric_limits<double>::infinity();
};

/// The cut of a row of slab works that puts the share n_near / n of their sum on the near side
/// as closely as whole slabs allow (at least one slab on each side).
AxisCut best_cut(const std::vector<double>& slab, int n_near, int n) {
  const double total = std::accumulate(slab.begin(), slab.end(), 0.0);
  const double target = total * n_near / n;
  AxisCut best;
  double running = 0.0;
  for (std::size_t s = 1; s < slab.size(); ++s) {
    running += slab[s - 1];
    const double err = std::abs(running - target);
    if (err < best.error) best = {static_cast<int>(s), err};
  }
  if (total <= 0.0) best = {static_cast<int>(slab.size()) * n_near / n, 0.0};
  best.cut = std::clamp(best.cut, 1, static_cast<int>(slab.size()) - 1);
  return best;
}

}  // namespace

// Recursive coordinate bisection of the cell box [lo, hi): cut where the work divides in
// proportion to the ranks on each side. The axis is the longest of the box the work occupies,
// not of the domain (Zoltan's RCB rule): a settled pile in a tall domain is cut across its width,
// with the smaller face (fewer ghosts) and finer slabs, not between two of its few layers. If
// whole slabs of that axis miss the target by more than `cut_tolerance` of the work, the axis
// whose cut comes closest is taken instead. Work within a single slab on every axis leaves the
// domain's longest axis. Only the axes in `cut_axes` are cut.
void CellPartition::bisect(std::span<const double> work, std::array<int, 3> lo, std::array<int, 3> hi, int rank0,
                           int nranks, std::array<bool, 3> cut_axes) {
  constexpr double cut_tolerance = 0.01;
  if (nranks == 1) {
    for (int z = lo[2]; z < hi[2]; ++z)
      for (int y = lo[1]; y < hi[1]; ++y)
        for (int x = lo[0]; x < hi[0]; ++x) owner_[index(x, y, z)] = rank0;
    return;
  }
  const int n_left = nranks / 2;
  std::array<std::vector<double>, 3> slabs;
  for (std::size_t k = 0; k < 3; ++k) slabs[k].assign(static_cast<std::size_t>(hi[k] - lo[k]), 0.0);
  double total = 0.0;
  for (int z = lo[2]; z < hi[2]; ++z)
    for (int y = lo[1]; y < hi[1]; ++y)
      for (int x = lo[0]; x < hi[0]; ++x) {
        const double w = work[index(x, y, z)];
        slabs[0][static_cast<std::size_t>(x - lo[0])] += w;
        slabs[1][static_cast<std::size_t>(y - lo[1])] += w;
        slabs[2][static_cast<std::size_t>(z - lo[2])] += w;
        total += w;
      }
  // The longest axis, over the slabs that hold work (`occupied`) or over all of them.
  auto longest_axis = [&](bool occupied) {
    int axis = -1;
    double longest = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& row = slabs[k];
      std::size_t first = 0, last = row.size();
      if (occupied) {
        while (first < row.size() && !(row[first] > 0.0)) ++first;
        while (last > first && !(row[last - 1] > 0.0)) --last;
      }
      const double extent = static_cast<double>(last - first) * size_[k];
      if (cut_axes[k] && last - first > 1 && extent > longest) {
        longest = extent;
        axis = static_cast<int>(k);
      }
    }
    return axis;
  };
  int axis = longest_axis(true);
  std::array<AxisCut, 3> cuts;
  if (axis >= 0) {
    for (std::size_t k = 0; k < 3; ++k)
      if (cut_axes[k] && slabs[k].size() > 1) cuts[k] = best_cut(slabs[k], n_left, nranks);
    if (cuts[static_cast<std::size_t>(axis)].error > cut_tolerance * total)
      for (std::size_t k = 0; k < 3; ++k)
        if (cuts[k].error < cuts[static_cast<std::size_t>(axis)].error) axis = static_cast<int>(k);
  } else {
    axis = longest_axis(false);
    if (axis < 0) {  // a single cell left: it goes to the first rank, the others stay idle
      bisect(work, lo, hi, rank0, 1, cut_axes);
      return;
    }
    cuts[static_cast<std::size_t>(axis)] = best_cut(slabs[static_cast<std::size_t>(axis)], n_left, nranks);
  }
  const int cut = cuts[static_cast<std::size_t>(axis)].cut;
  std::array<int, 3> mid_hi = hi, mid_lo = lo;
  mid_hi[axis] = lo[axis] + cut;
  mid_lo[axis] = lo[axis] + cut;
  bisect(work, lo, mid_hi, rank0, n_left, cut_axes);
  bisect(work, mid_lo, hi, rank0 + n_left, nranks - n_left, cut_axes);
}

// METIS k-way partition of the cell graph (face neighbours, periodic wrap included), vertex
// weights = work. A fixed seed keeps the result reproducible.
void CellPartition::metis(std::span<const double> work) {
  const auto n = static_cast<idx_t>(owner_.size());
  std::vector<idx_t> xadj(owner_.size() + 1, 0);
  std::vector<idx_t> adjncy;
  std::vector<idx_t> vwgt(owner_.size());
  double max_w = 0.0;
  for (double w : work) max_w = std::max(max_w, w);
  // Integer weights with enough resolution; every cell weighs at least 1 so empty space is
  // still spread (METIS needs positive weights to balance).
  const double scale = max_w > 0.0 ? 1000.0 / max_w : 1.0;
  for (int z = 0; z < dims_[2]; ++z)
    for (int y = 0; y < dims_[1]; ++y)
      for (int x = 0; x < dims_[0]; ++x) {
        const std::size_t c = index(x, y, z);
        vwgt[c] = 1 + static_cast<idx_t>(std::lround(work[c] * scale));
        const int at[3] = {x, y, z};
        for (int k = 0; k < 3; ++k)
          for (int d : {-1, 1}) {
            int nb[3] = {at[0], at[1], at[2]};
            nb[k] += d;
            if (nb[k] < 0 || nb[k] >= dims_[k]) {
              if (!domain_.periodic[k] || dims_[k] < 3) continue;
              nb[k] = (nb[k] + dims_[k]) % dims_[k];
            }
            adjncy.push_back(static_cast<idx_t>(index(nb[0], nb[1], nb[2])));
          }
        xadj[c + 1] = static_cast<idx_t>(adjncy.size());
      }
  idx_t ncon = 1;
  auto nparts = static_cast<idx_t>(ranks_);
  idx_t objval = 0;
  std::vector<idx_t> part(owner_.size(), 0);
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 7;
  options[METIS_OPTION_CONTIG] = 1;
  idx_t nvtx = n;
  const int status = METIS_PartGraphKway(&nvtx, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                                         &nparts, nullptr, nullptr, options, &objval, part.data());
  if (status != METIS_OK) {
    // Too few cells or a disconnected graph for a contiguous partition: fall back to bisection.
    bisect(work, {0, 0, 0}, dims_, 0, ranks_, {true, true, true});
    return;
  }
  for (std::size_t c = 0; c < owner_.size(); ++c) owner_[c] = static_cast<int>(part[c]);
}

}  // namespace ballast::mpi
