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
