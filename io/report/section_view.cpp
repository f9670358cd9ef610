#include "io/report/section_view.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ballast::io::report {

SectionDisplacement section_displacement(const SnapshotFrame& first, const SnapshotFrame& last, double yc, double half) {
  SectionDisplacement d;
  for (std::size_t i = 0; i < first.spheres.n_owned; ++i) {
    const Vec3& x0 = first.spheres.x[i];
    if (std::abs(x0.y() - yc) > half) continue;
    const std::int64_t j = last.index_of(first.spheres.id[i]);
    if (j < 0) continue;
    d.id.push_back(first.spheres.id[i]);
    d.from.push_back(x0);
    d.displacement.push_back(last.spheres.x[static_cast<std::size_t>(j)] - x0);
  }
  return d;
}

ForceChains force_chains(const SnapshotFrame& f, double yc, double half, const PairStiffness& kn) {
  ForceChains c;
  std::map<std::pair<ParticleId, ParticleId>, double> overlap0;
  for (std::size_t k = 0; k < f.bonds.size(); ++k)
    if (f.bonds.section[k].overlap0 > 0.0) overlap0[{f.bonds.a[k], f.bonds.b[k]}] = f.bonds.section[k].overlap0;
  std::map<std::size_t, int> point_of;
  auto point = [&](std::size_t i) {
    const auto [it, added] = point_of.try_emplace(i, static_cast<int>(c.points.size()));
    if (added) c.points.push_back(f.spheres.x[i]);
    return it->second;
  };
  const Particles& p = f.spheres;
  for (const auto& [a, b] : f.contacts) {
    const std::int64_t si = f.index_of(a), sj = f.index_of(b);
    if (si < 0 || sj < 0) continue;
    const auto i = static_cast<std::size_t>(si), j = static_cast<std::size_t>(sj);
    if (std::abs(p.x[i].y() - yc) > half || std::abs(p.x[j].y() - yc) > half) continue;
    const auto it = overlap0.find({a, b});
    const double overlap = p.radius[i] + p.radius[j] - (p.x[j] - p.x[i]).norm();
    const double elastic = overlap - (it != overlap0.end() ? std::min(overlap, it->second) : 0.0);
    if (!(elastic > 0.0)) continue;
    const double k = kn(i, j);
    if (!(k > 0.0)) continue;
    c.lines.push_back({point(i), point(j)});
    c.normal_force.push_back(k * elastic);
  }
  return c;
}

}  // namespace ballast::io::report
