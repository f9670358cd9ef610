// Viscous parallel bond: a bonded pair, one sphere fixed, the other set moving along the bond
// axis, vibrates freely as a damped oscillator of stiffness k = kbar A and mass m. Its log
// decrement between successive peaks is the closed form delta = 2 pi beta / sqrt(1 - beta^2)
// for the damping ratio beta of the bond's normal dashpot.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double rho = 2650.0;
constexpr double kbar = 1e10;  // Pa/m

/// Successive maxima of the axial extension of the bonded pair.
std::vector<double> peaks(double beta) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", rho);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = kbar;
  law.ks = kbar;
  law.tensile_strength = 1e12;
  law.cohesion = 1e12;
  law.damping_normal = beta;
  sys.laws.set_bond(mat, mat, law);
  const double m = ball_mass(rho, r);
  const double k = kbar * pi * r * r;
  sys.settings.dt = 0.01 * std::sqrt(m / k);
  sys.settings.skin = 0.1 * r;
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, m, mat, 1);
  sys.particles.add(2, Vec3(0.5 + 2.0 * r, 0.5, 0.5), r, m, mat, 1);
  sys.particles.fixity[0] = fix_all;
  sys.initialize();
  EXPECT_EQ(sys.install_bonds(), 1);
  sys.particles.v[1] = Vec3(1e-3, 0.0, 0.0);
  std::vector<double> out;
  double prev2 = 0.0, prev = 0.0;
  for (int step = 0; step < 4000 && out.size() < 4; ++step) {
    sys.advance();
    const double x = sys.particles.x[1].x() - (0.5 + 2.0 * r);
    if (step > 1 && prev > prev2 && prev >= x && prev > 0.0) {
      // Parabola through the three samples around the maximum.
      const double a = 0.5 * (prev2 - 2.0 * prev + x);
      const double b = 0.5 * (x - prev2);
      out.push_back(prev - b * b / (4.0 * a));
    }
    prev2 = prev;
    prev = x;
  }
  return out;
}

TEST(ViscousBond, FreeVibrationLogDecrement) {
  for (const double beta : {0.02, 0.1}) {
    const std::vector<double> p = peaks(beta);
    ASSERT_GE(p.size(), 3u);
    const double delta = std::log(p[0] / p[1]);
    const double expected = 2.0 * pi * beta / std::sqrt(1.0 - beta * beta);
    std::printf("[viscous bond beta %.2f] log decrement %.5f (closed form %.5f), next %.5f\n", beta, delta,
                expected, std::log(p[1] / p[2]));
    EXPECT_NEAR(delta / expected, 1.0, 5e-3);
    EXPECT_NEAR(std::log(p[1] / p[2]) / expected, 1.0, 5e-3);
  }
}

}  // namespace
}  // namespace ballast::verification
