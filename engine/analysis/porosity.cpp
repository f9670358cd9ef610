#include "engine/analysis/porosity.hpp"

#include "engine/system/system.hpp"

#include <algorithm>
#include <cmath>

namespace ballast {

double sphere_intersection_volume(double R, double r, double d) {
  if (d >= R + r) return 0.0;
  const double small = std::min(R, r), large = std::max(R, r);
  if (d <= large - small) return 4.0 / 3.0 * pi * small * small * small;
  // Two spherical caps meeting on the radical plane (e.g. Weisstein, "Sphere-Sphere Intersection").
  const double s = R + r - d;
  return pi * s * s * (d * d + 2.0 * d * (R + r) - 3.0 * (R - r) * (R - r)) / (12.0 * d);
}

double local_solid_volume(const System& system, const MeasureSphere& m) {
  const Particles& p = system.particles;
  double v = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double d = (p.x[i] - m.centre).norm();
    if (!(d < m.radius + p.radius[i])) continue;
    const double rho = system.laws.material_density[static_cast<std::size_t>(p.material[i])];
    const double fraction = rho > 0.0 ? p.mass[i] / sphere_mass(rho, p.radius[i]) : 1.0;
    v += fraction * sphere_intersection_volume(m.radius, p.radius[i], d);
  }
  return v;
}

std::vector<double> measure_porosity(const System& system, const std::vector<MeasureSphere>& spheres) {
  std::vector<double> solid;
  solid.reserve(spheres.size());
  for (const auto& m : spheres) solid.push_back(local_solid_volume(system, m));
  system.reducer().sum(std::span<double>(solid.data(), solid.size()));
  for (std::size_t k = 0; k < spheres.size(); ++k)
    solid[k] = 1.0 - solid[k] / (4.0 / 3.0 * pi * std::pow(spheres[k].radius, 3));
  return solid;
}

}  // namespace ballast
