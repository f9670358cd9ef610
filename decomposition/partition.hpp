#pragma once
// Spatial partition of the domain among ranks: a uniform grid of coarse cells, each owned by
// one rank. Subdomains are unions of cells, so grid, recursive bisection and METIS graph
// partitions all share one representation, one ownership rule and one ghost rule.

#include "engine/core/domain.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ballast::mpi {

/// How cells are assigned to ranks.
enum class PartitionMethod { bisection, metis };

/// Coarse cells over the domain and the rank owning each.
class CellPartition {
 public:
  /// Grid of cells no smaller than `min_cell` over `domain` (non-periodic axes extend to
  /// infinity at their outer cells, so a sphere that leaves the box still has an owner).
  void set_grid(const Domain& domain, double min_cell, int ranks);

  /// Assigns cells to ranks from per-cell work (length cell_count()), balancing the sum.
  /// Bisection cuts only the axes marked in `cut_axes` (LAMMPS' `processors * 1 1` pins the
  /// ranks to slabs along x the same way); METIS ignores it.
  void assign(std::span<const double> cell_work, PartitionMethod method,
              std::array<bool, 3> cut_axes = {true, true, true});

  [[nodiscard]] std::size_t cell_count() const { return owner_.size(); }
  [[nodiscard]] const std::array<int, 3>& dims() const { return dims_; }
  [[nodiscard]] int ranks() const { return ranks_; }
  /// Cell holding position x (clamped on non-periodic axes, wrapped on periodic ones).
  [[nodiscard]] std::size_t cell_of(const Vec3& x) const;
  /// Integer coordinates of the cell holding x (not wrapped).
  [[nodiscard]] std::array<int, 3> coords_of(const Vec3& x) const;
  [[nodiscard]] std::size_t index(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * static_cast<std::size_t>(dims_[1]) + static_cast<std::size_t>(cy)) *
               static_cast<std::size_t>(dims_[0]) +
           static_cast<std::size_t>(cx);
  }
  [[nodiscard]] int owner(std::size_t cell) const { return owner_[cell]; }
  [[nodiscard]] int rank_of(const Vec3& x) const { return owner_[cell_of(x)]; }
  /// Sum of `cell_work` per rank under the current assignment.
  [[nodiscard]] std::vector<double> rank_work(std::span<const double> cell_work) const;
  /// max / mean of the per-rank work (1 = perfect balance).
  [[nodiscard]] double imbalance(std::span<const double> cell_work) const;
  [[nodiscard]] const Domain& domain() const { return domain_; }
  [[nodiscard]] const Vec3& cell_size() const { return size_; }

 private:
  void bisect(std::span<const double> work, std::array<int, 3> lo, std::array<int, 3> hi, int rank0, int nranks,
              std::array<bool, 3> cut_axes);
  void metis(std::span<const double> work);

  Domain domain_;
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 size_ = Vec3::Ones();
  int ranks_ = 1;
  std::vector<int> owner_;
};

}  // namespace ballast::mpi
