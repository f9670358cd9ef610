// The parallel bond's strength check against the criteria written out here from the state
// (Potyondy & Cundall 2004; PFC's linear parallel bond):
//   tension if sigma = fn/A + beta |Mb| rbar / I >= sigma_c,
//   else shear if tau = |Fs|/A + beta |Mt| rbar / J >= c - (fn/A) tan(phi).
// States are drawn so that each term (pull, push, bending, shear, twist) can decide.

#include "engine/bond/parallel_bond.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast {
namespace {

TEST(ParallelBondStrength, SquaredCheckMatchesTheCriteria) {
  const double rbar = 2e-3;
  const double sigma_c = 5e6, cohesion = 8e6, tan_phi = std::tan(0.5), beta = 0.8;
  const BondSection s = BondSection::make(rbar, 1e11, 4e10, sigma_c, cohesion, tan_phi, beta);
  const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
  const Vec3 t1 = n.unitOrthogonal();
  const Vec3 t2 = n.cross(t1);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tension = 0, shear = 0, intact = 0, bending_decided = 0;
  for (int k = 0; k < 20000; ++k) {
    BondState st;
    // Each stress term up to ~1.5 strengths, any sign, in the contact plane (no rotation).
    st.fn = 1.5 * sigma_c * s.area() * u(rng);
    st.fs = 1.5 * cohesion * s.area() * (u(rng) * t1 + u(rng) * t2) / std::sqrt(2.0);
    st.mt = 1.5 * cohesion / (beta * s.r_over_polar()) * u(rng);
    st.mb = 1.5 * sigma_c / (beta * s.r_over_inertia()) * (u(rng) * t1 + u(rng) * t2) / std::sqrt(2.0);
    const BondResult r = evaluate_parallel_bond(s, n, Vec3::Zero(), Vec3::Zero(), 1e-6, st);
    const double sigma = st.fn / (pi * rbar * rbar) + beta * st.mb.norm() * rbar / (0.25 * pi * std::pow(rbar, 4));
    const double tau = st.fs.norm() / (pi * rbar * rbar) + beta * std::abs(st.mt) * rbar / (0.5 * pi * std::pow(rbar, 4));
    const double shear_strength = cohesion - st.fn / (pi * rbar * rbar) * tan_phi;
    // Ties within roundoff may go either way.
    if (std::abs(sigma - sigma_c) < 1e-9 * sigma_c || std::abs(tau - shear_strength) < 1e-9 * cohesion) continue;
    if (sigma >= sigma_c) {
      ASSERT_EQ(r.failure, BondFailure::tension) << "k " << k;
      ++tension;
      if (st.fn * s.inv_area() < sigma_c) ++bending_decided;
    } else if (tau >= shear_strength) {
      ASSERT_EQ(r.failure, BondFailure::shear) << "k " << k;
      ++shear;
    } else {
      ASSERT_EQ(r.failure, BondFailure::none) << "k " << k;
      ++intact;
    }
    // The stresses are reported as the criteria define them (a break event carries them).
    EXPECT_NEAR(r.sigma, sigma, 1e-12 * sigma_c);
    EXPECT_NEAR(r.tau, tau, 1e-12 * cohesion);
  }
  EXPECT_GT(tension, 1000);
  EXPECT_GT(shear, 1000);
  EXPECT_GT(intact, 1000);
  EXPECT_GT(bending_decided, 500);  // bending, not the pull alone, took these past sigma_c
}

}  // namespace
}  // namespace ballast
