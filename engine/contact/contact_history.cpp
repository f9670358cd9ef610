#include "engine/contact/contact_history.hpp"

#include <algorithm>
#include <cassert>

namespace ballast {
namespace {

std::size_t hash_key(const ContactKey& k) {
  auto mix = [](std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  std::uint64_t h = mix(static_cast<std::uint64_t>(k.a) + 0x9e3779b97f4a7c15ULL);
  h = mix(h ^ static_cast<std::uint64_t>(k.b));
  h = mix(h ^ k.feature);
  return static_cast<std::size_t>(h);
}

}  // namespace

void ContactHistory::clear() {
  std::fill(used_.begin(), used_.end(), std::uint8_t{0});
  count_ = 0;
}

void ContactHistory::reserve(std::size_t n) {
  std::size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  if (cap <= used_.size()) return;
  // Rehash the existing entries into the larger table.
  std::vector<ContactKey> old_keys = std::move(keys_);
  std::vector<std::uint8_t> old_used = std::move(used_);
  std::vector<double> old_values = std::move(values_);
  const auto w = static_cast<std::size_t>(width_);
  keys_.assign(cap, ContactKey{});
  used_.assign(cap, 0);
  values_.assign(cap * w, 0.0);
  mask_ = cap - 1;
  count_ = 0;
  for (std::size_t s = 0; s < old_used.size(); ++s) {
    if (old_used[s]) store(old_keys[s], std::span<const double>(old_values.data() + s * w, w));
  }
}

void ContactHistory::grow() { reserve(std::max<std::size_t>(64, used_.size())); }

std::size_t ContactHistory::slot_of(const ContactKey& key) const {
  std::size_t s = hash_key(key) & mask_;
  while (used_[s] && !(keys_[s] == key)) s = (s + 1) & mask_;
  return s;
}

void ContactHistory::store(const ContactKey& key, std::span<const double> values) {
  assert(values.size() == static_cast<std::size_t>(width_));
  if (2 * (count_ + 1) > used_.size()) grow();
  const std::size_t s = slot_of(key);
  if (!used_[s]) {
    used_[s] = 1;
    keys_[s] = key;
    ++count_;
  }
  std::copy(values.begin(), values.end(), values_.begin() + static_cast<std::ptrdiff_t>(s * values.size()));
}

bool ContactHistory::load(const ContactKey& key, std::span<double> out) const {
  if (used_.empty()) return false;
  const std::size_t s = slot_of(key);
  if (!used_[s]) return false;
  const auto w = static_cast<std::size_t>(width_);
  std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(s * w), w, out.begin());
  return true;
}

}  // namespace ballast
