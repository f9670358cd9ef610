// Rolling and twisting resistance (PFC rrlinear form) and fouled contacts, against closed forms
// for a sphere of mass m, radius R, I = 2/5 m R^2 on a plane (Rbar = R, F_n = m g cos(theta)):
//   rolling on a level plane decelerates at a = (5/7) mu_r g (energy: M_r v / R = (7/5) m v a);
//   on an incline it holds while tan(theta) <= mu_r (moment balance R m g sin = M_r <= mu_r R F_n)
//   and beyond that rolls at a = (5/7) g (sin(theta) - mu_r cos(theta));
//   a sphere spinning about the normal slows at dw/dt = -(5/2) mu_tw g / R;
//   adhesion F_a raises the sliding threshold: tan(theta) <= mu (1 + F_a / (m g cos(theta))) in
//   a block-like sliding test (rotation fixed), fouling lowers it to mu (1 - loss FI).

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double g = 9.81;
constexpr double radius = 0.01;
constexpr double rho = 2600.0;

/// A sphere resting on the plane z = 0 (at its static overlap), gravity tilted by theta about y.
struct Bench {
  System sys;
  double m = 0.0;
  Bench(const ContactEffects& fx, double theta, double mu, std::uint8_t fixity = 0) {
    m = ball_mass(rho, radius);
    const MaterialIndex mat = sys.laws.add_material("rock", rho);
    LinearContactLaw law;
    law.kn = 1e6;
    law.ks = 1e6;
    law.mu = mu;
    law.beta_n = 0.5;
    law.beta_s = 0.5;
    law.effects = fx;
    sys.laws.set_contact(mat, mat, law);
    sys.settings.dt = 0.05 * std::sqrt(m / law.kn);
    sys.settings.skin = 0.1 * radius;
    sys.settings.gravity = Vec3(g * std::sin(theta), 0.0, -g * std::cos(theta));
    add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ());
    const double overlap = (m * g * std::cos(theta) + fx.fouling.adhesion) / law.kn;
    sys.particles.add(1, Vec3(0.5, 0.5, radius - overlap), radius, m, mat);
    sys.particles.fixity[0] = fixity;
    sys.initialize();
  }
  /// Mean acceleration along x over `seconds` (after a settling time), m/s^2.
  double acceleration(double settle, double seconds) {
    run_for(settle);
    const double v0 = sys.particles.v[0].x();
    run_for(seconds);
    return (sys.particles.v[0].x() - v0) / seconds;
  }
  void run_for(double seconds) { sys.run(static_cast<std::int64_t>(seconds / sys.settings.dt)); }
};

ContactEffects rolling(double mu_r, double mu_tw = 0.0) {
  ContactEffects fx;
  fx.rolling.mu_roll = mu_r;
  fx.rolling.mu_twist = mu_tw;
  return fx;
}

TEST(RollingResistance, LevelPlaneDecelerationIsFiveSeventhsMuRG) {
  for (const double mu_r : {0.05, 0.2}) {
    Bench b(rolling(mu_r), 0.0, 0.8);
    const double v0 = 1.0;
    b.sys.particles.v[0] = Vec3(v0, 0.0, 0.0);
    b.sys.particles.w[0] = Vec3(0.0, v0 / radius, 0.0);  // rolling without slip
    const double a = b.acceleration(0.01, 0.2);
    const double expected = -5.0 / 7.0 * mu_r * g;
    std::printf("[rolling mu_r %.2f] a %.5f m/s^2 (closed form %.5f)\n", mu_r, a, expected);
    EXPECT_NEAR(a / expected, 1.0, 0.01);
  }
}

TEST(RollingResistance, InclineHoldsBelowTanThetaMuR) {
  const double mu_r = 0.1;
  for (const double ratio : {0.8, 1.25}) {
    const double theta = std::atan(ratio * mu_r);
    Bench b(rolling(mu_r), theta, 0.8);
    const double a = b.acceleration(0.05, 0.2);
    const double expected = ratio < 1.0 ? 0.0 : 5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta));
    std::printf("[incline tan/mu_r %.2f] a %.5f m/s^2 (closed form %.5f)\n", ratio, a, expected);
    if (ratio < 1.0) {
      EXPECT_LT(std::abs(b.sys.particles.v[0].x()), 1e-4);
      EXPECT_LT(std::abs(a), 1e-3);
    } else {
      EXPECT_NEAR(a / expected, 1.0, 0.01);
    }
  }
  // Without rolling resistance the same sphere rolls at (5/7) g sin(theta).
  const double theta = std::atan(0.8 * mu_r);
  Bench free(ContactEffects{}, theta, 0.8);
  const double a = free.acceleration(0.05, 0.2);
  EXPECT_NEAR(a / (5.0 / 7.0 * g * std::sin(theta)), 1.0, 0.01);
}

TEST(RollingResistance, TwistingSpinDecays) {
  const double mu_tw = 0.1;
  Bench b(rolling(0.0, mu_tw), 0.0, 0.8);
  const double w0 = 50.0;
  b.sys.particles.w[0] = Vec3(0.0, 0.0, w0);
  b.run_for(0.01);
  const double w1 = b.sys.particles.w[0].z();
  b.run_for(0.1);
  const double rate = (b.sys.particles.w[0].z() - w1) / 0.1;
  const double expected = -2.5 * mu_tw * g / radius;
  std::printf("[twisting] dw/dt %.3f rad/s^2 (closed form %.3f)\n", rate, expected);
  EXPECT_NEAR(rate / expected, 1.0, 0.01);
}

TEST(Fouling, AdhesionAndFoulingShiftTheSlidingThreshold) {
  const double mu = 0.3;
  Bench probe(ContactEffects{}, 0.0, mu);
  const double weight = probe.m * g;
  // Block sliding: rotation fixed so that only friction resists (threshold tan = mu_eff (1 + Fa/N)).
  const std::uint8_t no_rotation = 8u | 16u | 32u;
  ContactEffects adhesive;
  adhesive.fouling.adhesion = 0.5 * weight;
  ContactEffects fouled;
  fouled.fouling.fouling_index = 0.5;
  fouled.fouling.friction_loss = 0.6;
  struct Case {
    const char* name;
    ContactEffects fx;
    double threshold;  // closed-form tan(theta) at which sliding starts (N ~ m g cos)
  };
  // With adhesion the threshold depends on cos(theta); solve tan = mu (1 + Fa / (W cos)) by iteration.
  double t_adh = mu;
  for (int k = 0; k < 50; ++k) t_adh = mu * (1.0 + 0.5 / std::cos(std::atan(t_adh)));
  const Case cases[] = {{"clean", ContactEffects{}, mu},
                        {"adhesion", adhesive, t_adh},
                        {"fouled", fouled, mu * (1.0 - 0.6 * 0.5)}};
  for (const Case& c : cases) {
    for (const double ratio : {0.9, 1.1}) {
      const double theta = std::atan(ratio * c.threshold);
      Bench b(c.fx, theta, mu, no_rotation);
      const double a = b.acceleration(0.05, 0.1);
      // Sliding block: a = g sin - mu_eff (g cos + Fa/m).
      const double mu_eff = c.fx.friction(mu);
      const double slide = g * std::sin(theta) - mu_eff * (g * std::cos(theta) + c.fx.fouling.adhesion / b.m);
      std::printf("[%s tan/threshold %.2f] a %.4f (closed form %.4f)\n", c.name, ratio, a, ratio < 1.0 ? 0.0 : slide);
      if (ratio < 1.0) {
        EXPECT_LT(std::abs(a), 1e-3) << c.name;
      } else {
        EXPECT_NEAR(a / slide, 1.0, 0.02) << c.name;
      }
    }
  }
}

TEST(Fouling, PullOffForceIsTheAdhesion) {
  // A sphere pulled off the plane by a force F (gravity pointing away): stays for F < F_a + 0.
  ContactEffects fx;
  fx.fouling.adhesion = 0.05;
  for (const double ratio : {0.9, 1.1}) {
    Bench b(fx, 0.0, 0.3);
    const double pull = ratio * fx.fouling.adhesion;
    b.sys.settings.gravity = Vec3(0.0, 0.0, pull / b.m);
    b.sys.particles.x[0].z() = radius - (fx.fouling.adhesion - pull) / 1e6;
    b.run_for(0.05);
    const double z = b.sys.particles.x[0].z();
    std::printf("[pull-off F/F_a %.2f] z - R = %.3e m\n", ratio, z - radius);
    if (ratio < 1.0) {
      EXPECT_LT(z, radius);
    } else {
      EXPECT_GT(z, radius + 1e-3);
    }
  }
}

}  // namespace
}  // namespace ballast::verification
