#include "io/report/fragments.hpp"

#include "engine/generate/cluster_template.hpp"

#include <algorithm>
#include <map>
#include <numeric>

namespace ballast::io::report {
namespace {

/// Disjoint sets with path halving and union by index (the smaller root wins: deterministic).
class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
  std::size_t find(std::size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void join(std::size_t x, std::size_t y) {
    x = find(x);
    y = find(y);
    if (x != y) parent_[std::max(x, y)] = std::min(x, y);
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

std::vector<Fragment> find_fragments(const Particles& p, const BondStore& bonds, const std::vector<bool>& include) {
  const std::size_t n = p.n_owned;
  auto counted = [&](std::size_t i) {
    const auto m = static_cast<std::size_t>(p.material[i]);
    return p.body[i] >= 0 && m < include.size() && include[m];
  };
  auto index = [&](ParticleId id) -> std::int64_t {
    const auto end = p.id.begin() + static_cast<std::ptrdiff_t>(n);
    const auto it = std::lower_bound(p.id.begin(), end, id);
    return it == end || *it != id ? -1 : it - p.id.begin();
  };
  UnionFind sets(n);
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (bonds.broken[k] != 0) continue;
    const std::int64_t i = index(bonds.a[k]), j = index(bonds.b[k]);
    if (i < 0 || j < 0) continue;
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    if (counted(ui) && counted(uj) && p.body[ui] == p.body[uj]) sets.join(ui, uj);
  }
  // Roots are the smallest index (= smallest ID) of each set.
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < n; ++i)
    if (counted(i)) members[sets.find(i)].push_back(i);
  std::vector<Fragment> out;
  out.reserve(members.size());
  for (const auto& [root, list] : members) {
    Fragment f;
    f.body = p.body[root];
    f.spheres = static_cast<std::int64_t>(list.size());
    ClusterTemplate shape;
    for (const std::size_t i : list) {
      f.mass += p.mass[i];
      shape.spheres.push_back({p.x[i], p.radius[i]});
    }
    f.size = list.size() == 1 ? 2.0 * p.radius[list.front()] : describe(shape).intermediate;
    out.push_back(f);
  }
  std::stable_sort(out.begin(), out.end(), [](const Fragment& x, const Fragment& y) { return x.body < y.body; });
  return out;
}

std::vector<double> percent_passing(const std::vector<double>& size, const std::vector<double>& mass,
                                    const std::vector<double>& sieves) {
  double total = 0.0;
  for (const double m : mass) total += m;
  std::vector<double> out;
  for (const double d : sieves) {
    double passing = 0.0;
    for (std::size_t k = 0; k < size.size() && k < mass.size(); ++k)
      if (size[k] < d) passing += mass[k];
    out.push_back(total > 0.0 ? 100.0 * passing / total : 0.0);
  }
  return out;
}

}  // namespace ballast::io::report
