#pragma once
// Contact history keyed by global IDs, so a contact keeps its shear spring across neighbour
// rebuilds, particle reordering and (later) migration to another rank.
//
// Live history sits in arrays parallel to the neighbour list (fast, contiguous). At a rebuild
// the touching contacts are saved here by key, the list is rebuilt, and each new pair looks its
// key up. No allocation once the table has grown to the run's contact count.

#include "engine/core/types.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace ballast {

/// Key of a contact: two global IDs and a feature index (wall facet; 0 for sphere pairs).
/// Sphere pairs are stored with a < b.
struct ContactKey {
  std::int64_t a = 0;
  std::int64_t b = 0;
  std::uint32_t feature = 0;
  friend bool operator==(const ContactKey&, const ContactKey&) = default;
};

/// Saved contact histories: an open-addressing hash of key -> `width` doubles.
class ContactHistory {
 public:
  explicit ContactHistory(int width = 0) : width_(width) {}

  [[nodiscard]] int width() const { return width_; }
  void set_width(int width) {
    width_ = width;
    clear();
  }

  /// Removes every entry, keeping capacity.
  void clear();
  /// Makes room for `n` entries without rehashing during inserts.
  void reserve(std::size_t n);
  /// Stores (or overwrites) the history of `key`.
  void store(const ContactKey& key, std::span<const double> values);
  /// Copies the history of `key` into `out` and returns true, or returns false if absent.
  bool load(const ContactKey& key, std::span<double> out) const;
  [[nodiscard]] std::size_t size() const { return count_; }

  /// Calls `visit(key, values)` for every entry (order unspecified but deterministic).
  template <class Visitor>
  void for_each(Visitor&& visit) const {
    for (std::size_t s = 0; s < used_.size(); ++s) {
      if (!used_[s]) continue;
      visit(keys_[s], std::span<const double>(values_.data() + s * static_cast<std::size_t>(width_),
                                              static_cast<std::size_t>(width_)));
    }
  }

 private:
  [[nodiscard]] std::size_t slot_of(const ContactKey& key) const;
  void grow();

  int width_ = 0;
  std::vector<ContactKey> keys_;
  std::vector<std::uint8_t> used_;
  std::vector<double> values_;
  std::size_t count_ = 0;
  std::size_t mask_ = 0;
};

}  // namespace ballast
