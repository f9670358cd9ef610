#include "io/report/geocell_strain.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace ballast::io::report {

bool is_geocell_material(const std::string& name) { return name.rfind("geocell", 0) == 0; }

double bond_normal_strain(const BondSection& s, const BondState& st, double r1, double r2) {
  const double stiffness = s.kn * s.area();
  const double un = st.un != 0.0 ? st.un : (stiffness > 0.0 ? st.fn / stiffness : 0.0);
  return un / (r1 + r2);
}

GeocellStrain geocell_strain(const Particles& p, const BondStore& bonds, const std::vector<bool>& geocell) {
  GeocellStrain g;
  const std::size_t n = p.n_owned;
  auto is_geocell = [&](std::size_t i) {
    const auto m = static_cast<std::size_t>(p.material[i]);
    return m < geocell.size() && geocell[m];
  };
  for (std::size_t i = 0; i < n; ++i) g.spheres += is_geocell(i) ? 1 : 0;
  auto index = [&](ParticleId id) -> std::int64_t {
    const auto end = p.id.begin() + static_cast<std::ptrdiff_t>(n);
    const auto it = std::lower_bound(p.id.begin(), end, id);
    return it == end || *it != id ? -1 : it - p.id.begin();
  };
  // Where each bond failed, from the event log (the bond's centre at failure).
  std::map<std::pair<ParticleId, ParticleId>, Vec3> failed_at;
  for (const BreakEvent& e : bonds.breaks) failed_at[{e.a, e.b}] = e.position;
  double sum_t = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const std::int64_t i = index(bonds.a[k]), j = index(bonds.b[k]);
    if (i < 0 || j < 0) continue;
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    if (!is_geocell(ui) || !is_geocell(uj)) continue;
    if (bonds.broken[k] != 0) {
      ++g.bonds_broken;
      const auto it = failed_at.find({bonds.a[k], bonds.b[k]});
      g.ruptures.push_back(it != failed_at.end() ? it->second : Vec3(0.5 * (p.x[ui] + p.x[uj])));
      continue;
    }
    ++g.bonds_intact;
    const double strain = bond_normal_strain(bonds.section[k], bonds.state[k], p.radius[ui], p.radius[uj]);
    sum += strain;
    if (strain > 0.0) {
      ++g.in_tension;
      sum_t += strain;
    }
    g.max_strain = g.bonds_intact == 1 ? strain : std::max(g.max_strain, strain);
  }
  if (g.bonds_intact > 0) g.mean_strain = sum / static_cast<double>(g.bonds_intact);
  if (g.in_tension > 0) g.mean_tensile_strain = sum_t / static_cast<double>(g.in_tension);
  return g;
}

}  // namespace ballast::io::report
