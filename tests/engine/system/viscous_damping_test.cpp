// Viscous (absolute-velocity) damping, the settling aid of preparation stages: a free sphere's
// velocity and spin decay as exp(-rate t) whatever its inertial mass, the energy it loses is
// booked as damping work, and a sphere at rest under a constant force ends at the terminal
// velocity F / (rate m).

#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

constexpr double r = 5e-3;       // m
constexpr double rho = 2500.0;   // kg/m^3
constexpr double rate = 50.0;    // 1/s
constexpr double dt = 1e-5;      // s, rate dt = 5e-4

// One sphere in an empty box, no walls and no laws: only gravity and damping act on it.
std::size_t add_free_sphere(System& sys, double inertia_factor) {
  const MaterialIndex mat = sys.laws.add_material("stone", rho);
  sys.settings.skin = 0.2 * r;
  sys.settings.dt = dt;
  sys.settings.viscous_damping = rate;
  sys.domain.lo = Vec3(-1, -1, -1);
  sys.domain.hi = Vec3(1, 1, 1);
  const std::size_t i = sys.particles.add(0, Vec3::Zero(), r, sphere_mass(rho, r), mat);
  sys.prepare();
  // Density scaling changes the inertial mass only; the decay rate must not change with it.
  sys.scale_inertia(inertia_factor);
  return i;
}

class ViscousDamping : public ::testing::TestWithParam<double> {};

TEST_P(ViscousDamping, DecaysExponentiallyAtTheSameRateForAnyInertialMass) {
  System sys;
  const std::size_t i = add_free_sphere(sys, GetParam());
  const Vec3 v0(0.3, -0.1, 0.2);
  const Vec3 w0(-4.0, 2.0, 1.0);
  sys.particles.v[i] = v0;
  sys.particles.w[i] = w0;
  sys.initialize();
  const double m = 1.0 / sys.particles.inv_mass[i];
  const double inertia = 1.0 / sys.particles.inv_inertia[i];
  const double e0 = 0.5 * m * v0.squaredNorm() + 0.5 * inertia * w0.squaredNorm();
  const int steps = 2000;  // rate t = 1
  sys.run(steps);
  const double decay = std::exp(-rate * steps * dt);
  // The explicit kick errs by O((rate dt)^2) a step: ~1e-4 of the decay after 2,000 steps.
  EXPECT_NEAR((sys.particles.v[i] - decay * v0).norm() / v0.norm(), 0.0, 1e-3 * decay);
  EXPECT_NEAR((sys.particles.w[i] - decay * w0).norm() / w0.norm(), 0.0, 1e-3 * decay);
  // Energy is booked with the inertial masses the damping acts on.
  const double e1 = 0.5 * m * sys.particles.v[i].squaredNorm() + 0.5 * inertia * sys.particles.w[i].squaredNorm();
  EXPECT_NEAR(sys.energy.local_damping, e0 - e1, 2e-3 * (e0 - e1));
}

INSTANTIATE_TEST_SUITE_P(InertialMass, ViscousDamping, ::testing::Values(1.0, 37.0));

TEST(ViscousDampingTerminal, FallsAtTheTerminalVelocity) {
  System sys;
  const std::size_t i = add_free_sphere(sys, 4.0);
  sys.settings.gravity = Vec3(0, 0, -9.81);
  sys.initialize();
  sys.run(20000);  // rate t = 10: the transient is gone (e^-10)
  // m_inertial dv/dt = m g - rate m_inertial v: terminal v = g m / (rate m_inertial).
  const double terminal = -9.81 * sys.particles.mass[i] * sys.particles.inv_mass[i] / rate;
  EXPECT_NEAR(sys.particles.v[i].z(), terminal, 1e-3 * std::abs(terminal));
  EXPECT_NEAR(sys.particles.v[i].x(), 0.0, 1e-15);
}

}  // namespace
}  // namespace ballast
