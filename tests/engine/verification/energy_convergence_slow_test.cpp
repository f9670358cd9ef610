// Convergence of the energy balance with the time step (slow: runs up to 400k steps). With
// dashpots, slip and local damping the ledger books dissipation from half-kicked velocities, so
// |E + dissipated - E0| must fall in proportion to dt (first order); the undamped frictionless
// run must stay conserved at every resolution. A missing or double-counted term would not shrink.

#include "tests/engine/verification/energy_box.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

using namespace energy_box;

double balance_error(double steps_per_contact, bool damped) {
  LinearContactLaw law;
  law.kn = kn;
  law.ks = damped ? 0.5 * kn : 0.0;
  law.mu = damped ? 0.4 : 0.0;
  law.beta_n = damped ? 0.2 : 0.0;
  law.beta_s = damped ? 0.2 : 0.0;
  System sys;
  build_box(sys, law, damped ? 0.05 : 0.0, steps_per_contact);
  const SystemStats s0 = sys.stats();
  const double e0 = s0.kinetic + s0.potential + s0.contact_strain;
  const auto steps = static_cast<std::int64_t>(1.0 / sys.settings.dt);  // 1 s of motion
  double worst = 0.0;
  for (std::int64_t k = 0; k < steps; k += 10) {
    sys.run(10);
    const SystemStats s = sys.stats();
    const double dissipated = sys.energy.slip + sys.energy.dashpot + sys.energy.local_damping;
    worst = std::max(worst, std::abs(s.kinetic + s.potential + s.contact_strain + dissipated - e0) / e0);
  }
  return worst;
}

TEST(EnergyConvergence, DampedBalanceErrorIsFirstOrderInDt) {
  double previous = 0.0;
  for (const double n : {100.0, 200.0, 400.0, 800.0}) {
    const double err = balance_error(n, true);
    std::printf("[energy convergence] %4.0f steps per contact: balance error %.3e\n", n, err);
    if (previous > 0.0) {
      EXPECT_GT(previous / err, 1.6) << n;  // halving dt must roughly halve the error
      EXPECT_LT(previous / err, 2.6) << n;
    }
    previous = err;
  }
  EXPECT_LT(previous, 6e-4);
}

TEST(EnergyConvergence, UndampedConservedAtEveryResolution) {
  for (const double n : {50.0, 100.0, 400.0}) {
    const double err = balance_error(n, false);
    std::printf("[energy convergence undamped] %3.0f steps per contact: %.3e\n", n, err);
    EXPECT_LT(err, 2e-3);
  }
}

}  // namespace
}  // namespace ballast::verification
