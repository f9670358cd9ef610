#include "engine/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ballast {
namespace {

// Upper bound on cells so a sphere flying far from the packing cannot exhaust memory.
constexpr double max_cells = 1 << 24;

double max_radius(const Particles& p) {
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) r = std::max(r, p.radius[i]);
  return r;
}

}  // namespace

void CellGrid::bin(const Particles& p, double cell_size) {
  const std::size_t n = p.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  Vec3 hi = Vec3::Constant(std::numeric_limits<double>::lowest());
  for (std::size_t i = 0; i < n; ++i) {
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
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(p.x[i]);
    ++start_[static_cast<std::size_t>(cell_[i]) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
  fill_.assign(start_.begin(), start_.end() - 1);
  sorted_.resize(n);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill_[static_cast<std::size_t>(cell_[i])]++] = static_cast<std::uint32_t>(i);
}

int CellGrid::cell_of(const Vec3& x) const {
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = std::clamp(static_cast<int>((x[k] - lo_[k]) * inv_size_), 0, dims_[k] - 1);
  }
  return (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
}

void NeighborList::build(const Particles& p, double skin) {
  const double rmax = max_radius(p);
  grid_.bin(p, 2.0 * rmax + skin);
  const auto& cells = grid_.cell_index();
  const auto& start = grid_.start();
  const auto& sorted = grid_.sorted();
  const auto dims = grid_.dims();

  first.resize(p.n_owned + 1);
  partner.clear();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    first[i] = static_cast<std::uint32_t>(partner.size());
    const int c = cells[i];
    const int cx = c % dims[0];
    const int cy = (c / dims[0]) % dims[1];
    const int cz = c / (dims[0] * dims[1]);
    const Vec3 xi = p.x[i];
    const double ri = p.radius[i] + skin;
    const ParticleId idi = p.id[i];
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, dims[2] - 1); ++z) {
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, dims[1] - 1); ++y) {
        const int row = (z * dims[1] + y) * dims[0];
        const int x0 = std::max(cx - 1, 0);
        const int x1 = std::min(cx + 1, dims[0] - 1);
        // Cells x0..x1 of one row are contiguous in the sorted array.
        for (std::uint32_t k = start[static_cast<std::size_t>(row + x0)];
             k < start[static_cast<std::size_t>(row + x1) + 1]; ++k) {
          const std::uint32_t j = sorted[k];
          if (p.id[j] <= idi) continue;
          const double cut = ri + p.radius[j];
          if ((p.x[j] - xi).squaredNorm() < cut * cut) partner.push_back(j);
        }
      }
    }
  }
  first[p.n_owned] = static_cast<std::uint32_t>(partner.size());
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
