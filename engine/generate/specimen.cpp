#include "engine/generate/specimen.hpp"

#include "engine/system/system.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ballast {

std::vector<double> specimen_radii(const SpecimenRegion& region, const SpecimenSizes& sizes, double porosity,
                                   std::mt19937_64& rng) {
  if (!(porosity >= 0.0 && porosity < 1.0)) throw std::invalid_argument("specimen: porosity must lie in [0, 1)");
  const double solid = (1.0 - porosity) * region.volume();
  std::vector<double> radii;
  if (!sizes.grading.empty()) {
    for (double d : sample_grading(sizes.grading, solid, rng)) radii.push_back(0.5 * d);
    return radii;
  }
  if (!(sizes.radius_min > 0.0) || sizes.radius_max < sizes.radius_min)
    throw std::invalid_argument("specimen: needs 0 < radius_min <= radius_max or a grading");
  std::uniform_real_distribution<double> uni(sizes.radius_min, sizes.radius_max);
  double v = 0.0;
  while (v < solid) {
    const double r = sizes.radius_max > sizes.radius_min ? uni(rng) : sizes.radius_min;
    radii.push_back(r);
    v += 4.0 / 3.0 * pi * r * r * r;
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());
  return radii;
}

std::vector<SphereSeed> distribute_in_region(const SpecimenRegion& region, const SpecimenSizes& sizes,
                                             double porosity, std::mt19937_64& rng) {
  const std::vector<double> radii = specimen_radii(region, sizes, porosity, rng);
  std::vector<SphereSeed> out;
  out.reserve(radii.size());
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Vec3 lo = region.lo(), hi = region.hi();
  for (double r : radii) {
    // Rejection from the bounding box; a region that holds no centre would never end.
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = lo[k] + r + uni(rng) * std::max(0.0, hi[k] - lo[k] - 2.0 * r);
      if (!region.contains(x)) continue;
      out.push_back({x, r});
      placed = true;
    }
    if (!placed)
      throw std::runtime_error("specimen: no centre for a sphere of radius " + std::to_string(r) +
                               " m found inside the region after 100000 tries");
  }
  return out;
}

double specimen_porosity(const System& system, const SpecimenRegion& region) {
  const Particles& p = system.particles;
  double solid = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) solid += 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
  return 1.0 - system.reducer().sum(solid) / region.volume();
}

RelaxResult relax_to_equilibrium(System& system, double ratio, std::int64_t max_steps, std::int64_t check_every) {
  if (!system.initialized()) system.initialize();
  RelaxResult res;
  const std::int64_t every = std::max<std::int64_t>(1, check_every);
  while (res.steps < max_steps) {
    system.advance();
    ++res.steps;
    if (res.steps % every != 0) continue;
    res.solve_ratio = system.solve_ratio();
    if (res.solve_ratio <= ratio) {
      res.converged = true;
      break;
    }
  }
  return res;
}

std::int64_t trim_to_region(System& system, const SpecimenRegion& region) {
  return system.remove_spheres([&region](const Vec3& x) { return !region.contains(x); });
}

}  // namespace ballast
