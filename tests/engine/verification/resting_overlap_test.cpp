// A sphere at rest on a plane under gravity settles where the normal spring carries its weight:
// kn delta = m g, so delta = m g / kn (linear law, stated kn).

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double tol_overlap = 5e-3;  // relative

void expect_settles(double beta_n, double local_damping) {
  const double r = 0.02;
  const double rho = 2650.0;
  const double m = ball_mass(rho, r);
  const double g = 9.81;
  const double kn = 2e6;

  System sys;
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  LinearContactLaw law;
  law.kn = kn;
  law.ks = kn;
  law.mu = 0.5;
  law.beta_n = beta_n;
  sys.laws.set_contact(mat, mat, law);
  sys.settings.gravity = Vec3(0.0, 0.0, -g);
  sys.settings.local_damping = local_damping;
  sys.settings.dt = 0.05 * std::sqrt(m / kn);
  sys.settings.skin = 0.1 * r;
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ());
  sys.particles.add(1, Vec3(0.5, 0.5, r + 0.001 * r), r, m, mat);  // dropped from just above
  sys.initialize();
  sys.run(20000);  // about 160 natural periods

  const double overlap = r - sys.particles.x[0].z();
  const double expected = m * g / kn;
  EXPECT_NEAR(overlap / expected, 1.0, tol_overlap);
  EXPECT_LT(std::abs(sys.particles.v[0].z()), 1e-6);
  std::printf("[resting beta %.2f alpha %.2f] overlap err %.2e\n", beta_n, local_damping,
              overlap / expected - 1.0);
}

TEST(RestingOverlap, DashpotDamping) { expect_settles(0.3, 0.0); }
TEST(RestingOverlap, LocalDamping) { expect_settles(0.0, 0.7); }

}  // namespace
}  // namespace ballast::verification
