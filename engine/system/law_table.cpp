#include "engine/system/system.hpp"

namespace ballast {

MaterialIndex LawTable::add_material(const std::string& name, double density) {
  const std::size_t old_n = material_count();
  const std::size_t n = old_n + 1;
  // Grow both pair matrices, keeping existing entries.
  auto grow = [&](std::vector<int>& m) {
    std::vector<int> next(n * n, -1);
    for (std::size_t a = 0; a < old_n; ++a)
      for (std::size_t b = 0; b < old_n; ++b) next[a * n + b] = m[a * old_n + b];
    m = std::move(next);
  };
  grow(contact_of_pair);
  grow(bond_of_pair);
  material_names.push_back(name);
  material_density.push_back(density);
  return static_cast<MaterialIndex>(old_n);
}

std::optional<MaterialIndex> LawTable::find_material(const std::string& name) const {
  for (std::size_t k = 0; k < material_names.size(); ++k)
    if (material_names[k] == name) return static_cast<MaterialIndex>(k);
  return std::nullopt;
}

void LawTable::set_contact(MaterialIndex a, MaterialIndex b, const LinearContactLaw& law) {
  const std::size_t n = material_count();
  contact_laws.push_back(law);
  const int k = static_cast<int>(contact_laws.size() - 1);
  contact_of_pair[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)] = k;
  contact_of_pair[static_cast<std::size_t>(b) * n + static_cast<std::size_t>(a)] = k;
}

void LawTable::set_bond(MaterialIndex a, MaterialIndex b, const ParallelBondLaw& law) {
  const std::size_t n = material_count();
  bond_laws.push_back(law);
  const int k = static_cast<int>(bond_laws.size() - 1);
  bond_of_pair[static_cast<std::size_t>(a) * n + static_cast<std::size_t>(b)] = k;
  bond_of_pair[static_cast<std::size_t>(b) * n + static_cast<std::size_t>(a)] = k;
}

}  // namespace ballast
