#pragma once
// Open-addressing hash map from global sphere ID to local index, rebuilt at every neighbour
// rebuild without allocating once it has grown.

#include "engine/core/types.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <vector>

namespace ballast {

/// Maps ParticleId -> local index. When several local entries carry the same ID (periodic
/// images, ghosts), the first one inserted wins: insert owned spheres first.
class IdMap {
 public:
  static constexpr std::int64_t npos = -1;

  /// Clears the map and sizes it for `n` entries.
  void reset(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n) cap <<= 1;
    if (keys_.size() != cap) {
      keys_.assign(cap, empty_key);
      values_.assign(cap, 0);
    } else {
      std::fill(keys_.begin(), keys_.end(), empty_key);
    }
    mask_ = cap - 1;
  }

  /// Inserts `pid -> index` unless `pid` is already present.
  void insert(ParticleId pid, std::int64_t index) {
    std::size_t slot = hash(pid) & mask_;
    while (keys_[slot] != empty_key) {
      if (keys_[slot] == pid) return;
      slot = (slot + 1) & mask_;
    }
    keys_[slot] = pid;
    values_[slot] = index;
  }

  /// Local index of `pid`, or npos.
  [[nodiscard]] std::int64_t find(ParticleId pid) const {
    if (keys_.empty()) return npos;
    std::size_t slot = hash(pid) & mask_;
    while (keys_[slot] != empty_key) {
      if (keys_[slot] == pid) return values_[slot];
      slot = (slot + 1) & mask_;
    }
    return npos;
  }

 private:
  static constexpr ParticleId empty_key = INT64_MIN;
  static std::size_t hash(ParticleId pid) {
    // SplitMix64 finaliser: cheap and spreads sequential IDs.
    auto z = static_cast<std::uint64_t>(pid) + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(z ^ (z >> 31));
  }

  std::vector<ParticleId> keys_;
  std::vector<std::int64_t> values_;
  std::size_t mask_ = 0;
};

}  // namespace ballast
