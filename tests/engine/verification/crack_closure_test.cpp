// Crack-closure bond (engine/bond/nonlinear_bond.hpp) on one bonded pair whose spheres are both
// held, the upper one pushed along the bond axis at a prescribed speed. The stiffness law
// kbar_eff = kbar (1 - d0 exp(-eps / eps_c)) at compressive strain eps = -u / L (L = R1 + R2)
// integrates to the compressive force
//   F_c(eps) = kbar A L (eps - d0 eps_c (1 - exp(-eps / eps_c))),
// checked along the push, on the way back (non-linear elastic: the same path) and against
// Simpson's quadrature of the stiffness law, with the stored energy its integral; in tension the
// bond is the linear one.

#include "engine/bond/nonlinear_bond.hpp"
#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double kbar = 1e11;  // Pa/m
constexpr double d0 = 0.6;
constexpr double eps_c = 2e-4;
constexpr double dt = 1e-6;

const double area = pi * r * r;
const double length = 2.0 * r;

/// The closed-form compressive force at compressive strain eps, N.
double closed_form(double eps) { return kbar * area * length * (eps - d0 * eps_c * -std::expm1(-eps / eps_c)); }

/// Simpson's rule of kbar_eff A L over [0, eps], N.
double quadrature(double eps) {
  const int n = 2000;
  const double hs = eps / n;
  auto k = [](double e) { return kbar * area * length * (1.0 - d0 * std::exp(-e / eps_c)); };
  double sum = k(0.0) + k(eps);
  for (int j = 1; j < n; ++j) sum += (j % 2 == 1 ? 4.0 : 2.0) * k(j * hs);
  return sum * hs / 3.0;
}

TEST(CrackClosure, CompressionFollowsTheIntegratedClosureLaw) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2650.0);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = kbar;
  law.ks = kbar;
  law.tensile_strength = 1e12;
  law.cohesion = 1e12;
  law.crack_density = d0;
  law.closure_strain = eps_c;
  sys.laws.set_bond(mat, mat, law);  // no contact law: the bond's own force is measured
  ASSERT_EQ(add_held_bonded_pair(sys, mat, 2650.0, r, dt), 1);

  const int steps = 2000;
  const double eps_max = 5.0 * eps_c;
  const double du = eps_max * length / steps;
  const double f_max = closed_form(eps_max);
  double worst = 0.0, worst_back = 0.0;
  sys.particles.v[1] = Vec3(-du / dt, 0.0, 0.0);
  for (int s = 1; s <= steps; ++s) {
    sys.advance();
    const double eps = s * du / length;
    worst = std::max(worst, std::abs(-sys.bonds.state[0].fn - closed_form(eps)) / f_max);
  }
  const double f_end = -sys.bonds.state[0].fn;
  // Stored energy: the integral of F_c, kbar A L^2 (eps^2 / 2 - d0 eps_c (eps - eps_c (1 - exp(-eps / eps_c)))).
  const double energy = kbar * area * length * length *
                        (0.5 * eps_max * eps_max - d0 * eps_c * (eps_max + eps_c * std::expm1(-eps_max / eps_c)));
  const double stored = sys.stats().bond_strain;
  const double quad = quadrature(eps_max);
  sys.particles.v[1] = Vec3(du / dt, 0.0, 0.0);
  for (int s = steps - 1; s >= 0; --s) {
    sys.advance();
    const double eps = s * du / length;
    worst_back = std::max(worst_back, std::abs(-sys.bonds.state[0].fn - closed_form(eps)) / f_max);
  }
  // Into tension: the linear bond.
  const int pull = 200;
  for (int s = 1; s <= pull; ++s) sys.advance();
  const double f_tension = sys.bonds.state[0].fn;
  const double linear = kbar * area * pull * du;
  const double secant_linear = kbar * area * eps_max * length;
  std::printf("[crack closure d0 %.2f eps_c %.1e] at 5 eps_c: F %.6g N (closed form %.6g, quadrature %.6g, "
              "linear bond %.6g); max |F - F_closed| / F_max loading %.3g, unloading %.3g; tension %.6g N "
              "(linear %.6g); stored energy %.9g J (closed form %.9g)\n",
              d0, eps_c, f_end, f_max, quad, secant_linear, worst, worst_back, f_tension, linear, stored, energy);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_back, 1e-9);
  EXPECT_NEAR(f_end / quad, 1.0, 1e-9);
  EXPECT_NEAR(stored / energy, 1.0, 1e-9);
  EXPECT_NEAR(f_tension / linear, 1.0, 1e-9);
  // The cracks make a difference worth testing: the closed-form force is d0 eps_c / eps_max
  // (12 %) below the linear bond's at eps_max.
  EXPECT_LT(f_max, 0.9 * secant_linear);
}

}  // namespace
}  // namespace ballast::verification
