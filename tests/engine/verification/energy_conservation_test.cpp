// Energy balance of a few dozen spheres bouncing in a closed box of six planes under gravity.
//   Undamped, frictionless: E = kinetic + gravitational potential + contact strain is conserved.
//   Frictional and damped: the ledger terms (slip, dashpot, local damping) never decrease, and
//   E + slip + dashpot + local damping stays equal to the initial E.
// Tolerances are relative to the initial E (potential measured from the box floor).

#include "tests/engine/verification/energy_box.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

using namespace energy_box;

constexpr double tol_conserved = 2e-3;  // undamped, frictionless
// With dashpots and local damping the dissipation is booked from half-kicked velocities, which
// is first order in dt: the balance error measured 3.3e-3, 1.6e-3, 8.3e-4 at 100, 200, 400 steps
// per contact (it halves with dt, so it is discretisation, not a missing term).
constexpr double tol_balance = 5e-3;

TEST(EnergyConservation, UndampedFrictionless) {
  LinearContactLaw law;
  law.kn = kn;
  law.ks = 0.0;  // smooth spheres: no shear spring at all
  law.mu = 0.0;
  System sys;
  build_box(sys, law, 0.0);
  const double e0 = total_energy(sys);
  ASSERT_TRUE(std::isfinite(e0));
  double worst = 0.0;
  std::int64_t contacts = 0;
  for (int k = 0; k < 5000; ++k) {
    sys.run(10);
    const SystemStats s = sys.stats();
    contacts += s.contacts + s.wall_contacts;
    const double e = total_energy(sys);
    ASSERT_TRUE(std::isfinite(e)) << "step " << sys.step;  // ks = 0 must not give 0/0
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  EXPECT_GT(contacts, 1000);  // the spheres did collide
  EXPECT_LT(worst, tol_conserved);
  EXPECT_EQ(sys.energy.slip, 0.0);
  EXPECT_EQ(sys.energy.dashpot, 0.0);
  std::printf("[energy undamped] max |E - E0| / E0 = %.2e over %lld steps\n", worst,
              static_cast<long long>(sys.step));
}

TEST(EnergyConservation, FrictionalUndampedWithSlipLedger) {
  LinearContactLaw law;
  law.kn = kn;
  law.ks = 0.5 * kn;
  law.mu = 0.4;
  System sys;
  build_box(sys, law, 0.0);
  const double e0 = total_energy(sys);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    sys.run(10);
    worst = std::max(worst, std::abs(total_energy(sys) + sys.energy.slip - e0) / e0);
  }
  EXPECT_GT(sys.energy.slip, 0.01 * e0);
  EXPECT_LT(worst, tol_balance);
  std::printf("[energy frictional] slip %.3f of E0, max |E + slip - E0| / E0 = %.2e\n",
              sys.energy.slip / e0, worst);
}

TEST(EnergyConservation, DampedFrictionalBalance) {
  LinearContactLaw law;
  law.kn = kn;
  law.ks = 0.5 * kn;
  law.mu = 0.4;
  law.beta_n = 0.2;
  law.beta_s = 0.2;
  System sys;
  build_box(sys, law, 0.05);
  const double e0 = total_energy(sys);
  double worst = 0.0;
  EnergyLedger last = sys.energy;
  bool monotone = true;
  for (int k = 0; k < 50000; ++k) {
    sys.advance();
    const EnergyLedger& e = sys.energy;
    monotone = monotone && e.slip >= last.slip && e.dashpot >= last.dashpot &&
               e.local_damping >= last.local_damping;
    last = e;
    if (k % 10 == 0) {
      const double dissipated = e.slip + e.dashpot + e.local_damping;
      worst = std::max(worst, std::abs(total_energy(sys) + dissipated - e0) / e0);
    }
  }
  EXPECT_TRUE(monotone);
  EXPECT_GT(last.slip, 0.0);
  EXPECT_GT(last.dashpot, 0.0);
  EXPECT_GT(last.local_damping, 0.0);
  EXPECT_GT(last.slip + last.dashpot + last.local_damping, 0.3 * e0);  // a real test of the ledger
  EXPECT_LT(worst, tol_balance);
  std::printf("[energy damped] slip %.3f dashpot %.3f local %.3f of E0; max balance error %.2e\n",
              last.slip / e0, last.dashpot / e0, last.local_damping / e0, worst);
}

// Local damping acts only on free degrees of freedom: a sphere whose velocity is prescribed
// (all DOFs fixed) feels no damping force, so the ledger must not book any dissipation for it.
TEST(EnergyConservation, LocalDampingIgnoresFixedDegreesOfFreedom) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  LinearContactLaw law;
  law.kn = kn;
  sys.laws.set_contact(mat, mat, law);
  sys.settings.gravity = Vec3(0.0, 0.0, -g);
  sys.settings.local_damping = 0.7;
  sys.settings.dt = 1e-5;
  sys.settings.skin = 0.2 * r_mean;
  const std::size_t i = sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r_mean, ball_mass(rho, r_mean), mat);
  sys.particles.fixity[i] = fix_all;
  sys.particles.v[i] = Vec3(0.0, 0.0, 0.1);  // driven upwards against gravity
  sys.particles.w[i] = Vec3(1.0, 0.0, 0.0);
  sys.initialize();
  sys.run(1000);
  EXPECT_EQ(sys.particles.v[0], Vec3(0.0, 0.0, 0.1));
  EXPECT_EQ(sys.energy.local_damping, 0.0);
}

}  // namespace
}  // namespace ballast::verification
