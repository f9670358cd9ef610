#pragma once
// Parallel bonds as persistent topology, separate from the contact list: both sphere IDs (in ID
// order), section, accumulated state, broken flag; and the log of every break.

#include "engine/bond/parallel_bond.hpp"
#include "engine/core/id_map.hpp"

#include <cstdint>
#include <vector>

namespace ballast {

/// One bond failure, as the break-event log records it.
struct BreakEvent {
  double time = 0.0;
  std::int64_t step = 0;
  Vec3 position = Vec3::Zero();  ///< bond centre at failure, m
  BondFailure mode = BondFailure::none;
  double sigma = 0.0;   ///< normal stress at failure, Pa (tension positive)
  double tau = 0.0;     ///< shear stress at failure, Pa
  double radius = 0.0;  ///< bond radius rbar, m
  ParticleId a = 0, b = 0;
  BodyId body = -1;
  /// Largest normal force any sphere of another body or any wall pressed on this bond's body with
  /// at the step of the break, N: the "P" of a point-load index P / D^2 read inside a packing
  /// (System::record_break_loads). 0 for a body nothing touched, or in logs written before it.
  double body_load = 0.0;
};

/// Structure-of-arrays bond storage. Bond k joins spheres a[k] < b[k].
class BondStore {
 public:
  std::vector<ParticleId> a, b;
  std::vector<std::int64_t> ia, ib;  ///< local indices, refreshed by map_indices()
  std::vector<BondSection> section;
  std::vector<BondState> state;
  std::vector<std::uint8_t> broken;
  std::vector<BodyId> body;
  std::vector<BreakEvent> breaks;  ///< every failure, in the order they happened

  [[nodiscard]] std::size_t size() const { return a.size(); }
  [[nodiscard]] std::size_t intact() const { return size() - broken_count_; }
  [[nodiscard]] std::size_t broken_total() const { return broken_count_; }

  /// Adds an intact bond between spheres with IDs p < q (swapped if needed).
  void add(ParticleId p, ParticleId q, const BondSection& s, BodyId b_id);
  /// Marks bond k broken (it is skipped from then on) and logs the event.
  void mark_broken(std::size_t k, const BreakEvent& event);
  /// Appends a bond with its full state (a bond arriving with its sphere from another rank).
  void append(ParticleId p, ParticleId q, const BondSection& s, const BondState& st, bool is_broken, BodyId b_id);
  /// Keeps bond k where keep[k] != 0, in order (bonds that left with their sphere are dropped).
  void keep_only(const std::vector<std::uint8_t>& keep);
  /// Resolves local indices from IDs; returns the number of bonds whose spheres are missing.
  std::size_t map_indices(const IdMap& ids);
  void clear();

 private:
  std::size_t broken_count_ = 0;
};

}  // namespace ballast
