#pragma once
// Cell lists + Verlet lists with a skin. The list is a half list in ID order: pair (i, j) is kept
// for owned i when id[i] < id[j], with j owned or ghost, so each physical pair appears exactly
// once across ranks and periodic images, on the rank that owns the lower ID.

#include "engine/core/particles.hpp"

#include <cstdint>
#include <vector>

namespace ballast {

/// Uniform binning of all local spheres (owned and ghost) in their bounding box.
class CellGrid {
 public:
  /// Bins spheres [0, p.size()) in cells of at least `cell_size`.
  void bin(const Particles& p, double cell_size);

  [[nodiscard]] int cell_of(const Vec3& x) const;
  [[nodiscard]] const std::vector<int>& cell_index() const { return cell_; }
  /// Spheres of cell c are sorted_[start_[c] .. start_[c+1]).
  [[nodiscard]] const std::vector<std::uint32_t>& start() const { return start_; }
  [[nodiscard]] const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  [[nodiscard]] const std::array<int, 3>& dims() const { return dims_; }
  [[nodiscard]] std::size_t cell_count() const { return start_.empty() ? 0 : start_.size() - 1; }

 private:
  Vec3 lo_ = Vec3::Zero();
  double inv_size_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> cell_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> sorted_;
  std::vector<std::uint32_t> fill_;
};

/// Half Verlet list in CSR form: partners of owned sphere i are partner[first[i] .. first[i+1]).
class NeighborList {
 public:
  /// Rebuilds the list for cutoff ri + rj + skin.
  void build(const Particles& p, double skin);

  [[nodiscard]] std::size_t pair_count() const { return partner.size(); }
  [[nodiscard]] const CellGrid& grid() const { return grid_; }

  /// Order of owned spheres by cell (for locality), written into `order`.
  void cell_order(const Particles& p, double skin, std::vector<std::size_t>& order);

  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> partner;

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> order_scratch_;
};

}  // namespace ballast
