#include "engine/bond/bond_store.hpp"

#include <utility>

namespace ballast {

void BondStore::add(ParticleId p, ParticleId q, const BondSection& s, BodyId b_id) {
  if (q < p) std::swap(p, q);
  a.push_back(p);
  b.push_back(q);
  ia.push_back(IdMap::npos);
  ib.push_back(IdMap::npos);
  section.push_back(s);
  state.emplace_back();
  broken.push_back(0);
  body.push_back(b_id);
}

void BondStore::append(ParticleId p, ParticleId q, const BondSection& s, const BondState& st, bool is_broken,
                       BodyId b_id) {
  add(p, q, s, b_id);
  state.back() = st;
  broken.back() = is_broken ? 1 : 0;
  if (is_broken) ++broken_count_;
}

void BondStore::keep_only(const std::vector<std::uint8_t>& keep) {
  std::size_t out = 0;
  broken_count_ = 0;
  for (std::size_t k = 0; k < size(); ++k) {
    if (!keep[k]) continue;
    a[out] = a[k];
    b[out] = b[k];
    ia[out] = ia[k];
    ib[out] = ib[k];
    section[out] = section[k];
    state[out] = state[k];
    broken[out] = broken[k];
    body[out] = body[k];
    broken_count_ += broken[out];
    ++out;
  }
  a.resize(out);
  b.resize(out);
  ia.resize(out);
  ib.resize(out);
  section.resize(out);
  state.resize(out);
  broken.resize(out);
  body.resize(out);
}

void BondStore::mark_broken(std::size_t k, const BreakEvent& event) {
  if (broken[k]) return;
  broken[k] = 1;
  ++broken_count_;
  breaks.push_back(event);
}

std::size_t BondStore::map_indices(const IdMap& ids) {
  std::size_t missing = 0;
  for (std::size_t k = 0; k < size(); ++k) {
    ia[k] = ids.find(a[k]);
    ib[k] = ids.find(b[k]);
    if (!broken[k] && (ia[k] == IdMap::npos || ib[k] == IdMap::npos)) ++missing;
  }
  return missing;
}

void BondStore::clear() {
  *this = BondStore{};
}

}  // namespace ballast
