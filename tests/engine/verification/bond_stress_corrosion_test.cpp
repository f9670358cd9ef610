// Parallel-bond stress corrosion (Potyondy 2007) on one bond held at constant tension F: both
// spheres fixed, the bond preloaded to F, so its force stays F while its radius shrinks at
// dR/dt = -beta1 exp(beta2 sigma / sigma_c) with sigma = F / (pi R^2). It fails when sigma reaches
// sigma_c, i.e. at R_f = sqrt(F / (pi sigma_c)); the time to failure is the quadrature
//   t_f = integral from R_f to R_0 of exp(-beta2 F / (pi R^2 sigma_c)) / beta1 dR,
// evaluated here by Simpson's rule. Below the threshold stress nothing happens.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double sigma_c = 1e6;  // Pa
constexpr double beta1 = 1e-3;   // m/s
constexpr double beta2 = 4.0;
constexpr double dt = 1e-5;

/// Time to failure of the closed-form rate, s (Simpson, 2000 intervals).
double time_to_failure(double force) {
  const double r_f = std::sqrt(force / (pi * sigma_c));
  const int n = 2000;
  const double h = (r - r_f) / n;
  auto f = [&](double radius) { return std::exp(-beta2 * force / (pi * radius * radius * sigma_c)) / beta1; };
  double sum = f(r_f) + f(r);
  for (int k = 1; k < n; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * f(r_f + k * h);
  return sum * h / 3.0;
}

/// Runs a bond preloaded to `force` until it breaks or `t_max`; returns the break time or -1.
double hold(double force, double threshold, double t_max) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2650.0);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = 1e11;
  law.ks = 1e11;
  law.tensile_strength = sigma_c;
  law.cohesion = 1e9;  // shear never governs here
  law.psc_rate = beta1;
  law.psc_exponent = beta2;
  law.psc_threshold = threshold;
  sys.laws.set_bond(mat, mat, law);
  EXPECT_EQ(add_held_bonded_pair(sys, mat, 2650.0, r, dt), 1);
  sys.bonds.state[0].fn = force;  // tension, held: the spheres do not move
  const auto steps = static_cast<std::int64_t>(t_max / dt);
  for (std::int64_t k = 0; k < steps; ++k) {
    sys.advance();
    if (sys.bonds.broken[0] != 0) {
      EXPECT_EQ(sys.bonds.breaks.at(0).mode, BondFailure::tension);
      return sys.bonds.breaks.at(0).time;
    }
  }
  return -1.0;
}

TEST(BondStressCorrosion, ConstantTensionBreaksAtTheClosedFormTime) {
  for (const double ratio : {0.3, 0.6}) {  // sigma_0 / sigma_c
    const double force = ratio * sigma_c * pi * r * r;
    const double expected = time_to_failure(force);
    const double got = hold(force, 0.1, 3.0 * expected);
    std::printf("[psc sigma0/sigma_c %.1f] time to failure %.5f s (closed form %.5f s)\n", ratio, got, expected);
    EXPECT_NEAR(got / expected, 1.0, 2e-3);
  }
}

TEST(BondStressCorrosion, BelowTheThresholdTheBondLasts) {
  const double force = 0.3 * sigma_c * pi * r * r;
  const double t = time_to_failure(force);
  EXPECT_LT(hold(force, 0.35, 2.0 * t), 0.0);
}

}  // namespace
}  // namespace ballast::verification
