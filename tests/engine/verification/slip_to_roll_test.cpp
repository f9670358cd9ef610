// A sphere launched sliding without spin on a frictional plane under gravity. Friction
// F = mu m g decelerates it and spins it up until the contact point sticks; angular momentum about
// the contact point, m v0 R = m v R + (2/5) m R^2 w with v = w R, gives
//   v_final = 5/7 v0,  w_final = v_final / R,
// and the energy lost in slip is 1/2 m v0^2 - (1/2 m v^2 + 1/5 m v^2) = m v0^2 / 7.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double tol_speed = 1e-3;  // relative; overlap / R ~ 3e-5 changes the lever arm
constexpr double tol_slip_energy = 1e-2;  // relative; the dashpots take < 1e-4 (settling, sticking)

TEST(SlipToRoll, EndsRollingAtFiveSevenths) {
  const double r = 0.05;
  const double rho = 2500.0;
  const double m = ball_mass(rho, r);
  const double g = 9.81;
  const double kn = 1e7;
  const double mu = 0.3;
  const double v0 = 1.0;

  System sys;
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  LinearContactLaw law;
  law.kn = kn;
  law.ks = kn;
  law.mu = mu;
  law.beta_n = 0.3;  // damps the normal and the post-sticking tangential vibration;
  law.beta_s = 0.3;  // the shear dashpot is off while sliding
  sys.laws.set_contact(mat, mat, law);
  sys.settings.gravity = Vec3(0.0, 0.0, -g);
  sys.settings.dt = 0.02 * std::sqrt(m / kn);
  sys.settings.skin = 0.1 * r;
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ());
  // Launched just touching the plane (zero overlap): the contact forms in the first steps while
  // the sphere slides, as for a sphere set down on a moving belt. (A contact that already exists
  // at t = 0 with zero shear spring and a large slip velocity would not count as sliding at
  // t = 0, and its shear dashpot would give one huge first half kick.)
  sys.particles.add(1, Vec3(0.5, 0.5, r), r, m, mat);
  sys.particles.v[0] = Vec3(v0, 0.0, 0.0);
  sys.initialize();

  const double t_stick = 2.0 * v0 / (7.0 * mu * g);  // v0 - mu g t = 5/2 mu g t ... = 5/7 v0
  const auto steps = static_cast<std::int64_t>(3.0 * t_stick / sys.settings.dt);
  sys.run(steps);

  const Vec3& v = sys.particles.v[0];
  const Vec3& w = sys.particles.w[0];
  EXPECT_NEAR(v.x() / (5.0 / 7.0 * v0), 1.0, tol_speed);
  EXPECT_NEAR(w.y() * r / v.x(), 1.0, tol_speed);  // rolling in the +y sense for motion along +x
  EXPECT_NEAR(sys.energy.slip / (m * v0 * v0 / 7.0), 1.0, tol_slip_energy);
  std::printf("[slip-to-roll] v/v0 err %.2e  wR/v err %.2e  slip energy err %.2e\n",
              v.x() / (5.0 / 7.0 * v0) - 1.0, w.y() * r / v.x() - 1.0,
              sys.energy.slip / (m * v0 * v0 / 7.0) - 1.0);
}

}  // namespace
}  // namespace ballast::verification
