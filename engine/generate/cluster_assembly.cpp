#include "engine/generate/cluster_assembly.hpp"

#include "engine/generate/sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ballast {
namespace {

/// Draws diameters from a grading by mass: mass uniform in size within each segment, so the
/// number density there goes as d^-3 (the same rule as sample_grading in packing.cpp).
class GradingSampler {
 public:
  explicit GradingSampler(const std::vector<GradingPoint>& grading) {
    if (grading.size() < 2) throw std::invalid_argument("cluster assembly: grading needs at least two sieve points");
    for (std::size_t k = 1; k < grading.size(); ++k) {
      const double a = grading[k - 1].size, b = grading[k].size;
      const double mass = (grading[k].percent_passing - grading[k - 1].percent_passing) / 100.0;
      if (b <= a || mass <= 0.0) continue;
      segs_.push_back({a, b, mass / (b - a) * 0.5 * (1.0 / (a * a) - 1.0 / (b * b))});
      total_ += segs_.back().weight;
    }
    if (segs_.empty()) throw std::invalid_argument("cluster assembly: grading passes no mass between its sieves");
  }
  double draw(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    double pick = uni(rng) * total_;
    std::size_t s = 0;
    while (s + 1 < segs_.size() && pick > segs_[s].weight) pick -= segs_[s++].weight;
    const double ia2 = 1.0 / (segs_[s].a * segs_[s].a), ib2 = 1.0 / (segs_[s].b * segs_[s].b);
    return 1.0 / std::sqrt(ia2 - uni(rng) * (ia2 - ib2));
  }

 private:
  struct Segment {
    double a, b, weight;
  };
  std::vector<Segment> segs_;
  double total_ = 0.0;
};

Quat random_orientation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Quat q;
  do {
    q = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  } while (q.squaredNorm() < 1e-12);
  return q.normalized();
}

/// Index of the template whose count lags its share most (ties: lowest index), so the counts
/// after n draws are the shares of n rounded by largest remainder.
int next_template(const std::vector<double>& shares, const std::vector<std::int64_t>& counts, std::int64_t n) {
  int best = 0;
  double best_deficit = -1e300;
  for (std::size_t t = 0; t < shares.size(); ++t) {
    const double deficit = shares[t] * static_cast<double>(n + 1) - static_cast<double>(counts[t]);
    if (deficit > best_deficit + 1e-12) {
      best_deficit = deficit;
      best = static_cast<int>(t);
    }
  }
  return best;
}

}  // namespace

double unit_volume(const ClusterTemplate& t) {
  const SphereSeed hull = enclosing_sphere(t.spheres);
  const double d = 2.0 * hull.radius;
  return describe(t).volume / (d * d * d);
}

double fill_fraction(const ClusterTemplate& t) {
  double sum = 0.0;
  for (const auto& s : t.spheres) sum += 4.0 / 3.0 * pi * s.radius * s.radius * s.radius;
  return describe(t).volume / sum;
}

double size_measure_per_enclosing(const ClusterTemplate& t, ClusterSizeMeasure measure) {
  switch (measure) {
    case ClusterSizeMeasure::enclosing: return 1.0;
    case ClusterSizeMeasure::volume: return std::cbrt(6.0 * unit_volume(t) / pi);
    case ClusterSizeMeasure::sieve: {
      const SphereSeed hull = enclosing_sphere(t.spheres);
      return describe(t).intermediate / (2.0 * hull.radius);
    }
  }
  return 1.0;
}

ClusterAssembly generate_cluster_assembly(const ClusterAssemblyRequest& req, std::mt19937_64& rng) {
  const std::size_t nt = req.templates.size();
  if (nt == 0) throw std::invalid_argument("cluster assembly: no templates");
  if (req.porosity.has_value() == req.count.has_value())
    throw std::invalid_argument("cluster assembly: give exactly one of porosity and count");
  std::vector<double> shares = req.shares.empty() ? std::vector<double>(nt, 1.0) : req.shares;
  if (shares.size() != nt) throw std::invalid_argument("cluster assembly: one share per template");
  const double share_sum = std::accumulate(shares.begin(), shares.end(), 0.0);
  if (!(share_sum > 0.0) || *std::min_element(shares.begin(), shares.end()) < 0.0)
    throw std::invalid_argument("cluster assembly: shares must be >= 0 with a positive sum");
  for (double& s : shares) s /= share_sum;

  std::vector<double> per_enclosing(nt), vol(nt), fill(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    fill[t] = fill_fraction(req.templates[t]);
    per_enclosing[t] = size_measure_per_enclosing(req.templates[t], req.measure);
    vol[t] = unit_volume(req.templates[t]);
  }

  // Draw templates and sizes until the count or the solid volume is reached.
  const Vec3 span = req.hi - req.lo;
  const double solid_target = req.porosity ? (1.0 - *req.porosity) * span.prod() : 0.0;
  const GradingSampler sampler(req.grading);
  std::vector<std::int64_t> counts(nt, 0);
  ClusterAssembly out;
  double solid = 0.0;
  for (std::int64_t n = 0; req.count ? n < *req.count : solid < solid_target; ++n) {
    PlacedCluster c;
    c.template_index = next_template(shares, counts, n);
    ++counts[static_cast<std::size_t>(c.template_index)];
    c.graded_size = sampler.draw(rng);
    const auto t = static_cast<std::size_t>(c.template_index);
    c.size = c.graded_size / per_enclosing[t];
    c.volume = vol[t] * c.size * c.size * c.size;
    c.fill = fill[t];
    solid += c.volume;
    out.clusters.push_back(c);
  }
  // Largest first (ties by draw order) is what lets random sequential addition pack densely.
  std::stable_sort(out.clusters.begin(), out.clusters.end(),
                   [](const PlacedCluster& a, const PlacedCluster& b) { return a.size > b.size; });

  // Templates at unit enclosing diameter about the enclosing centre (as place_cluster scales
  // them), and the order in which a trial checks its spheres: largest first, so a refused
  // position is usually refused at the first check.
  std::vector<double> r_unit(nt, 0.0);  // largest sphere radius per unit enclosing diameter
  std::vector<std::vector<SphereSeed>> unit(nt);
  std::vector<std::vector<std::size_t>> check_order(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const SphereSeed hull = enclosing_sphere(req.templates[t].spheres);
    for (const auto& s : req.templates[t].spheres) {
      unit[t].push_back({(s.x - hull.x) / (2.0 * hull.radius), s.radius / (2.0 * hull.radius)});
      r_unit[t] = std::max(r_unit[t], unit[t].back().radius);
    }
    check_order[t].resize(unit[t].size());
    std::iota(check_order[t].begin(), check_order[t].end(), std::size_t{0});
    std::stable_sort(check_order[t].begin(), check_order[t].end(),
                     [&](std::size_t a, std::size_t b) { return unit[t][a].radius > unit[t][b].radius; });
  }
  double r_max = 0.0;
  for (const auto& c : out.clusters) r_max = std::max(r_max, r_unit[static_cast<std::size_t>(c.template_index)] * c.size);
  // Spheres already in place (a stage adding clusters to a running model) that reach into the box.
  const std::vector<SphereSeed> near = obstacles_in_box(req.obstacles, req.lo, req.hi);
  for (const auto& o : near) r_max = std::max(r_max, o.radius);
  SphereGrid grid(req.lo, std::max(2.0 * r_max, 1e-12));
  SphereGrid obstacle_grid(req.lo, std::max(2.0 * r_max, 1e-12));
  for (std::size_t k = 0; k < near.size(); ++k) obstacle_grid.insert(k, near[k].x);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<SphereSeed> trial;
  for (std::size_t k = 0; k < out.clusters.size(); ++k) {
    PlacedCluster& c = out.clusters[k];
    const auto ti = static_cast<std::size_t>(c.template_index);
    bool placed = false;
    trial.resize(unit[ti].size());
    for (std::int64_t attempt = 0; attempt < req.max_attempts && !placed; ++attempt) {
      const Quat q = random_orientation(rng);
      const Mat3 rot = q.toRotationMatrix();
      for (std::size_t i = 0; i < trial.size(); ++i)
        trial[i] = {c.size * (rot * unit[ti][i].x), c.size * unit[ti][i].radius};
      Vec3 ext_lo = Vec3::Constant(1e300), ext_hi = Vec3::Constant(-1e300);
      for (const auto& s : trial) {
        ext_lo = ext_lo.cwiseMin(s.x - Vec3::Constant(s.radius));
        ext_hi = ext_hi.cwiseMax(s.x + Vec3::Constant(s.radius));
      }
      Vec3 centre;
      bool fits = true;
      for (int a = 0; a < 3; ++a) {
        const double lo = req.lo[a] - ext_lo[a], hi = req.hi[a] - ext_hi[a];
        if (hi < lo) fits = false;
        centre[a] = lo + uni(rng) * std::max(hi - lo, 0.0);
      }
      if (!fits) continue;
      for (auto& s : trial) s.x += centre;
      const bool free = std::none_of(check_order[ti].begin(), check_order[ti].end(),
                                     [&](std::size_t i) {
                                       return grid.overlaps(out.spheres, trial[i]) || obstacle_grid.overlaps(near, trial[i]);
                                     });
      if (!free) continue;
      c.centre = centre;
      c.rotation = rot;
      c.first_sphere = out.spheres.size();
      c.sphere_count = trial.size();
      for (const auto& s : trial) {
        grid.insert(out.spheres.size(), s.x);
        out.spheres.push_back(s);
      }
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("cluster assembly jammed after placing " + std::to_string(k) + " of " +
                               std::to_string(out.clusters.size()) +
                               " clusters; use a taller box, a higher porosity or fewer clusters");
  }
  return out;
}

std::vector<double> percent_passing(const ClusterAssembly& assembly, const std::vector<double>& sieves) {
  double total = 0.0;
  for (const auto& c : assembly.clusters) total += c.volume;
  std::vector<double> out;
  for (double d : sieves) {
    double below = 0.0;
    for (const auto& c : assembly.clusters)
      if (c.graded_size < d) below += c.volume;
    out.push_back(total > 0.0 ? 100.0 * below / total : 0.0);
  }
  return out;
}

}  // namespace ballast
