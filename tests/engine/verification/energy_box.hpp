#pragma once
// The box of bouncing spheres shared by the energy tests.

#include "tests/engine/verification/verification_support.hpp"

#include <random>

namespace ballast::verification::energy_box {

inline constexpr double box = 0.3;
inline constexpr double height = 0.4;
inline constexpr double g = 9.81;
inline constexpr double kn = 1e5;
inline constexpr double r_mean = 0.02;
inline constexpr double rho = 2500.0;

/// Fills `sys` with 36 spheres (radius r_mean +- 10 %, random velocities and spins from a fixed
/// seed) in a closed box of six planes under gravity; dt gives `steps_per_contact` steps per
/// sphere-sphere contact.
inline void build_box(System& sys, const LinearContactLaw& law, double local_damping,
                      double steps_per_contact = 100.0) {
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  sys.laws.set_contact(mat, mat, law);
  sys.settings.gravity = Vec3(0.0, 0.0, -g);
  sys.settings.local_damping = local_damping;
  const double m = ball_mass(rho, r_mean);
  sys.settings.dt = pi * std::sqrt(0.5 * m / kn) / steps_per_contact;
  sys.settings.skin = 0.2 * r_mean;
  sys.domain.lo = Vec3::Zero();
  sys.domain.hi = Vec3(box, box, height);
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitX(), "x0");
  add_plane(sys, mat, Vec3(box, 0, 0), -Vec3::UnitX(), "x1");
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitY(), "y0");
  add_plane(sys, mat, Vec3(0, box, 0), -Vec3::UnitY(), "y1");
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ(), "floor");
  add_plane(sys, mat, Vec3(0, 0, height), -Vec3::UnitZ(), "lid");
  std::mt19937 rng(20111);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  std::uniform_real_distribution<double> size(0.9, 1.1);
  ParticleId id = 0;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const double r = r_mean * size(rng);
        const std::size_t n = sys.particles.add(
            id++, Vec3(0.07 + 0.08 * i, 0.07 + 0.08 * j, 0.05 + 0.09 * k), r, ball_mass(rho, r), mat);
        sys.particles.v[n] = Vec3(speed(rng), speed(rng), speed(rng));
        sys.particles.w[n] = Vec3(speed(rng), speed(rng), speed(rng)) / r;
      }
  sys.initialize();
}

inline double total_energy(const System& sys) {
  const SystemStats s = sys.stats();
  return s.kinetic + s.potential + s.contact_strain;
}

}  // namespace ballast::verification::energy_box
