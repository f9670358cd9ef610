#pragma once
// Cell lists + Verlet lists with a skin. The list is a half list in ID order: pair (i, j) is kept
// for owned i when id[i] < id[j], with j owned or ghost, so each physical pair appears exactly
// once across ranks and periodic images, on the rank that owns the lower ID.
//
// Spheres are binned by size class (radii within a factor of two share a class), each class in
// cells as wide as its own largest contact range, as LAMMPS' `neigh_modify collection/interval`
// does. A sphere searches its own class and the classes of larger spheres, one cell around; a
// pair of unequal classes is found from the smaller sphere's side. So a 1 mm geocell sphere
// among 25 mm ballast spheres looks at 27 cells of 3 mm, not 27 of 53 mm.

#include "engine/core/particles.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace ballast {

/// Uniform binning of a set of local spheres (owned and ghost) in their bounding box.
class CellGrid {
 public:
  /// Bins all spheres [0, p.size()) in cells of at least `cell_size`.
  void bin(const Particles& p, double cell_size);
  /// Bins the spheres `members` (local indices, ascending) in cells of at least `cell_size`.
  void bin(const Particles& p, std::span<const std::uint32_t> members, double cell_size);

  /// Cell coordinates of a point, clamped to the grid (a point outside still finds every member
  /// within one cell width of it in the cells one around).
  [[nodiscard]] std::array<int, 3> coords_of(const Vec3& x) const;
  [[nodiscard]] int cell_of(const Vec3& x) const;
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
  std::vector<std::uint32_t> all_;  // 0 .. n-1, for the all-spheres overload
};

/// Pairs no contact law evaluates, left out of the list: a material pair without a law, or two
/// spheres of one body whose law lets a body pass through itself (clusters: their template
/// overlaps are their shape). In the ballast chamber nine in ten listed ballast pairs were such
/// cluster mates, each tested and skipped every step. The owner of the laws fills the rules;
/// an empty rule set keeps every pair.
class PairExclusion {
 public:
  enum Rule : std::uint8_t { keep = 0, skip_same_body = 1, skip = 2 };

  PairExclusion() = default;
  /// Rules per material pair, row-major materials x materials.
  PairExclusion(std::size_t materials, std::vector<std::uint8_t> rules);

  [[nodiscard]] std::size_t materials() const { return materials_; }
  [[nodiscard]] Rule rule(std::size_t a, std::size_t b) const { return static_cast<Rule>(rules_[a * materials_ + b]); }
  /// Whether any pair can be left out.
  [[nodiscard]] bool any() const { return any_; }
  [[nodiscard]] bool excludes(const Particles& p, std::uint32_t i, std::uint32_t j) const {
    const Rule r = rule(static_cast<std::size_t>(p.material[i]), static_cast<std::size_t>(p.material[j]));
    return r == skip || (r == skip_same_body && p.body[i] >= 0 && p.body[i] == p.body[j]);
  }

 private:
  std::size_t materials_ = 0;
  std::vector<std::uint8_t> rules_;
  bool any_ = false;
};

/// Half Verlet list in CSR form: partners of owned sphere i are partner[first[i] .. first[i+1]).
class NeighborList {
 public:
  /// Rebuilds the list for cutoff ri + rj + skin, without the pairs `exclusion()` leaves out.
  void build(const Particles& p, double skin);
  /// The pairs left out from the next build on (none by default).
  void set_exclusion(PairExclusion exclusion) { exclusion_ = std::move(exclusion); }
  [[nodiscard]] const PairExclusion& exclusion() const { return exclusion_; }

  [[nodiscard]] std::size_t pair_count() const { return partner.size(); }
  /// Number of size classes of the last build (1 for a monodisperse or narrow packing).
  [[nodiscard]] std::size_t class_count() const { return class_rmax_.size(); }

  /// Order of owned spheres by cell (for locality), written into `order`.
  void cell_order(const Particles& p, double skin, std::vector<std::size_t>& order);

  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> partner;

 private:
  void classify(const Particles& p);
  /// Appends the pairs of sphere i with the members of class c that it is responsible for
  /// finding: same class, partners of higher ID (i owned); larger class, every partner whose
  /// pair has an owned owner here.
  void search(const Particles& p, std::uint32_t i, std::size_t c, bool same_class, double skin);

  /// Appends pair (owner, partner) unless the exclusion leaves it out.
  void add_pair(const Particles& p, std::uint32_t owner, std::uint32_t mate);

  PairExclusion exclusion_;
  CellGrid grid_;                               // all spheres, for cell_order
  std::vector<CellGrid> class_grids_;
  std::vector<int> class_exponent_;             // binary exponent of each class's radii
  std::vector<std::uint8_t> class_of_;          // per local sphere
  std::vector<double> class_rmax_;              // per class, ascending
  std::vector<std::vector<std::uint32_t>> class_members_;
  std::vector<std::uint32_t> pair_owner_;       // found pairs, before sorting by owner
  std::vector<std::uint32_t> pair_partner_;
  std::vector<std::uint32_t> cursor_;
};

}  // namespace ballast
