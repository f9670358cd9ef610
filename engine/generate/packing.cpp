#include "engine/generate/packing.hpp"

#include "engine/generate/sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace ballast {

std::vector<SphereSeed> cubic_lattice(const Vec3& lo, const Vec3& hi, double r, double spacing) {
  std::vector<SphereSeed> out;
  const double s = spacing > 0.0 ? spacing : 2.0 * r;
  for (double z = lo.z() + r; z <= hi.z() - r + 1e-12 * s; z += s)
    for (double y = lo.y() + r; y <= hi.y() - r + 1e-12 * s; y += s)
      for (double x = lo.x() + r; x <= hi.x() - r + 1e-12 * s; x += s) out.push_back({Vec3(x, y, z), r});
  return out;
}

std::vector<SphereSeed> hexagonal_lattice(const Vec3& lo, const Vec3& hi, double r, double spacing) {
  std::vector<SphereSeed> out;
  const double s = spacing > 0.0 ? spacing : 2.0 * r;
  const double row = s * std::sqrt(3.0) / 2.0;     // distance between rows in a layer
  const double layer = s * std::sqrt(2.0 / 3.0);   // distance between layers
  int iz = 0;
  for (double z = lo.z() + r; z <= hi.z() - r + 1e-12 * s; z += layer, ++iz) {
    // B layers sit over the centroids of A-layer triangles.
    const double ox = (iz % 2) ? 0.5 * s : 0.0;
    const double oy = (iz % 2) ? row / 3.0 : 0.0;
    int iy = 0;
    for (double y = lo.y() + r + oy; y <= hi.y() - r + 1e-12 * s; y += row, ++iy) {
      const double shift = (iy % 2) ? 0.5 * s : 0.0;
      for (double x = lo.x() + r + std::fmod(ox + shift, s); x <= hi.x() - r + 1e-12 * s; x += s)
        out.push_back({Vec3(x, y, z), r});
    }
  }
  return out;
}

std::vector<double> sample_grading(const std::vector<GradingPoint>& grading, double solid_volume,
                                   std::mt19937_64& rng) {
  if (grading.size() < 2) throw std::invalid_argument("grading needs at least two sieve points");
  // Mass is uniform in size within a segment; the number density there goes as d^-3.
  struct Segment {
    double a, b, weight;
  };
  std::vector<Segment> segs;
  double total = 0.0;
  for (std::size_t k = 1; k < grading.size(); ++k) {
    const double a = grading[k - 1].size;
    const double b = grading[k].size;
    const double mass = (grading[k].percent_passing - grading[k - 1].percent_passing) / 100.0;
    if (b <= a || mass <= 0.0) continue;
    const double number = mass / (b - a) * 0.5 * (1.0 / (a * a) - 1.0 / (b * b));
    segs.push_back({a, b, number});
    total += number;
  }
  if (segs.empty()) throw std::invalid_argument("grading passes no mass between its sieves");
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<double> out;
  double volume = 0.0;
  while (volume < solid_volume) {
    double pick = uni(rng) * total;
    std::size_t s = 0;
    while (s + 1 < segs.size() && pick > segs[s].weight) pick -= segs[s++].weight;
    const double ia2 = 1.0 / (segs[s].a * segs[s].a);
    const double ib2 = 1.0 / (segs[s].b * segs[s].b);
    const double d = 1.0 / std::sqrt(ia2 - uni(rng) * (ia2 - ib2));
    out.push_back(d);
    volume += pi / 6.0 * d * d * d;
  }
  std::sort(out.begin(), out.end(), std::greater<>());
  return out;
}

std::vector<SphereSeed> obstacles_in_box(std::span<const SphereSeed> obstacles, const Vec3& lo, const Vec3& hi) {
  std::vector<SphereSeed> out;
  for (const auto& o : obstacles) {
    const Vec3 nearest = o.x.cwiseMax(lo).cwiseMin(hi);
    if ((nearest - o.x).squaredNorm() < o.radius * o.radius) out.push_back(o);
  }
  return out;
}

std::vector<SphereSeed> random_packing(const Vec3& lo, const Vec3& hi, const std::vector<double>& radii,
                                       bool allow_overlap, std::int64_t max_attempts,
                                       std::mt19937_64& rng, std::span<const SphereSeed> obstacles) {
  std::vector<SphereSeed> out;
  out.reserve(radii.size());
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto draw = [&](double r) {
    Vec3 x;
    for (int k = 0; k < 3; ++k) {
      const double span = hi[k] - lo[k] - 2.0 * r;
      if (span < 0.0) throw std::runtime_error("random packing: a sphere of radius " + std::to_string(r) +
                                               " m does not fit in the box");
      x[k] = lo[k] + r + uni(rng) * span;
    }
    return x;
  };
  if (allow_overlap) {
    for (double r : radii) out.push_back({draw(r), r});
    return out;
  }
  // Random sequential addition on hash grids of cell size 2 rmax (rmax over new spheres and the
  // obstacles that reach into the box).
  const std::vector<SphereSeed> near = obstacles_in_box(obstacles, lo, hi);
  double rmax = radii.empty() ? 0.0 : *std::max_element(radii.begin(), radii.end());
  for (const auto& o : near) rmax = std::max(rmax, o.radius);
  const double cell = std::max(2.0 * rmax, 1e-12);
  SphereGrid grid(lo, cell);
  SphereGrid obstacle_grid(lo, cell);
  for (std::size_t k = 0; k < near.size(); ++k) obstacle_grid.insert(k, near[k].x);
  for (double r : radii) {
    bool placed = false;
    for (std::int64_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const SphereSeed trial{draw(r), r};
      if (grid.overlaps(out, trial) || obstacle_grid.overlaps(near, trial)) continue;
      grid.insert(out.size(), trial.x);
      out.push_back(trial);
      placed = true;
    }
    if (!placed) {
      throw std::runtime_error("random packing jammed after placing " + std::to_string(out.size()) + " of " +
                               std::to_string(radii.size()) +
                               " spheres; lower the target density or set allow_overlap");
    }
  }
  return out;
}

}  // namespace ballast
