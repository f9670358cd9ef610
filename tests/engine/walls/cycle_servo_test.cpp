// The cycle servo against plants whose answer is known: a linear spring F = k (u - p), with its
// rest point p fixed or settling away at a constant rate, a spring that stiffens as it is
// pressed, one with a dashpot (its force leads the travel), one that stiffens ten-fold within
// five cycles, and a sphere under a plane wall in a System. After a few cycles the force must
// cycle between the target's peaks, and never pass them on the way; a restart from the packed
// state must continue bit for bit.

#include "engine/system/system.hpp"
#include "engine/walls/cycle_servo.hpp"
#include "engine/walls/wall.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ballast {
namespace {

constexpr double frequency = 100.0;  // Hz
constexpr double dt = 1e-5;          // s: 1,000 steps per cycle
constexpr int steps_per_cycle = 1000;

WallDrive drive(double mean, double amplitude, double travel) {
  WallDrive d;
  d.kind = WallDrive::Kind::cycle_servo;
  d.target_force = mean;
  d.cyclic_amplitude = amplitude;
  d.cyclic_frequency = frequency;
  d.travel_amplitude = travel;
  return d;
}

/// A spring that pushes back only in compression: F = k max(u - p(t), 0).
struct Spring {
  double k = 1e6;          // N/m
  double settling = 0.0;   // m per second the rest point moves away
  [[nodiscard]] double force(double u, double t) const { return k * std::max(u - settling * t, 0.0); }
  [[nodiscard]] double operator()(double u, double, double t) const { return force(u, t); }
};

struct Extremes {
  double max = -std::numeric_limits<double>::infinity();
  double min = std::numeric_limits<double>::infinity();
};

/// Runs `cycles` cycles on a plant F(u, du/dt, t), advancing the travel `u` and the time `t`;
/// returns the force extremes of every cycle.
template <class Plant>
std::vector<Extremes> run(const WallDrive& d, const Plant& plant, int cycles, CycleServoState& st, double& u,
                          double& t) {
  std::vector<Extremes> per_cycle(static_cast<std::size_t>(cycles));
  const double t0 = t;
  double speed = 0.0;
  for (int n = 0; n < cycles * steps_per_cycle; ++n) {
    const double f = plant(u, speed, t);
    Extremes& e = per_cycle[static_cast<std::size_t>(n / steps_per_cycle)];
    e.max = std::max(e.max, f);
    e.min = std::min(e.min, f);
    speed = cycle_servo_speed(d, st, t, dt, u, f);
    u += dt * speed;
    t = t0 + static_cast<double>(n + 1) * dt;
  }
  return per_cycle;
}

TEST(CycleServo, ReachesThePeaksOfTheTargetOnASpring) {
  // The first travel amplitude is a quarter of the 40 um the spring needs.
  const WallDrive d = drive(50.0, 40.0, 1e-5);
  CycleServoState st;
  double u = 0.0, t = 0.0;
  // At most x1.5 per cycle: 4 cycles to grow, then the fitted peaks are exact.
  const Extremes e = run(d, Spring{}, 8, st, u, t).back();
  EXPECT_NEAR(e.max, 90.0, 0.5);
  EXPECT_NEAR(e.min, 10.0, 0.5);
  EXPECT_NEAR(st.stiffness, 1e6, 1e3);
  EXPECT_NEAR(st.amplitude, 4e-5, 4e-8);
  EXPECT_EQ(st.cycle, 7);
}

TEST(CycleServo, FollowsAPackingThatSettlesUnderTheLoad) {
  // The rest point moves 10 um a cycle (a quarter of the travel amplitude).
  const Spring settling{1e6, 1e-5 * frequency};
  CycleServoState st;
  double u = 0.0, t = 0.0;
  const Extremes e = run(drive(50.0, 40.0, 4e-5), settling, 12, st, u, t).back();
  EXPECT_NEAR(e.max, 90.0, 0.5);
  EXPECT_NEAR(e.min, 10.0, 0.5);
  // Without the settling prediction the mean would trail by k x 10 um = 10 N.
  EXPECT_NEAR(0.5 * (e.max + e.min), 50.0, 0.5);
}

TEST(CycleServo, MeetsThePeaksOfAStiffeningResponseNotJustItsFirstHarmonic) {
  // F = k x + k x^2 / x0 puts harmonics into the force; the peaks must still be 90 and 10 N.
  const auto plant = [](double u, double, double) { return u > 0.0 ? 1e6 * u + 1e6 * u * u / 2e-5 : 0.0; };
  CycleServoState st;
  double u = 0.0, t = 0.0;
  const Extremes last = run(drive(50.0, 40.0, 2e-5), plant, 20, st, u, t).back();
  EXPECT_NEAR(last.max, 90.0, 0.5);
  EXPECT_NEAR(last.min, 10.0, 0.5);
}

TEST(CycleServo, MeetsThePeaksOfAForceThatLeadsTheTravel) {
  // A dashpot beside the spring: c omega = k tan(30 deg), so the force leads the travel by 30 deg,
  // as the chamber's pile does; its amplitude is k A / cos(30 deg).
  const double k = 1e6, c = k * std::tan(pi / 6.0) / (2.0 * pi * frequency);
  const auto plant = [&](double u, double v, double) { return u > 0.0 ? std::max(k * u + c * v, 0.0) : 0.0; };
  CycleServoState st;
  double u = 0.0, t = 0.0;
  const std::vector<Extremes> e = run(drive(50.0, 40.0, 1e-5), plant, 16, st, u, t);
  EXPECT_NEAR(e.back().max, 90.0, 0.5);
  EXPECT_NEAR(e.back().min, 10.0, 0.5);
}

TEST(CycleServo, HoldsThePeaksWhileThePackingStiffensFasterThanOnceACycleCanFollow) {
  // The stiffness grows ten-fold as the wall pushes in over what would be the first five
  // cycles' travel, as a loose pile's does while it compacts. A path learnt once a cycle
  // overshoots the upper peak in the first cycles (by over 2x); the hold keeps the force within
  // one step's travel of it, at most 1e7 N/m x 2 pi f A dt = 2.5 N.
  const double full = 5.0 * 2.0 * 4e-5;  // m of inward travel to full stiffness
  double pushed = 0.0, last = 0.0;
  const auto plant = [&](double u, double, double) {
    pushed += std::max(u - last, 0.0);
    last = u;
    const double k = 1e6 * (1.0 + 9.0 * std::min(pushed / full, 1.0));
    return k * std::max(u, 0.0);
  };
  CycleServoState st;
  double u = 0.0, t = 0.0;
  const std::vector<Extremes> e = run(drive(50.0, 40.0, 4e-5), plant, 20, st, u, t);
  for (std::size_t n = 0; n < e.size(); ++n) {
    EXPECT_LT(e[n].max, 92.5) << "cycle " << n;
    if (n > 0) {
      EXPECT_GT(e[n].min, 7.5) << "cycle " << n;  // the first starts from no contact
    }
  }
  EXPECT_NEAR(e.back().max, 90.0, 0.5);
  EXPECT_NEAR(e.back().min, 10.0, 0.5);
}

TEST(CycleServo, ARestartFromThePackedStateContinuesBitForBit) {
  const WallDrive d = drive(50.0, 40.0, 1e-5);
  const Spring plant{1e6, 2e-4};
  CycleServoState st;
  double u = 0.0, t = 0.0;
  run(d, plant, 2, st, u, t);
  for (int n = 0; n < 437; ++n) {  // into the third cycle
    u += dt * cycle_servo_speed(d, st, t, dt, u, plant.force(u, t));
    t += dt;
  }
  const std::vector<double> saved = st.packed();
  ASSERT_EQ(saved.size(), CycleServoState::packed_size);
  CycleServoState restored = CycleServoState::unpacked(saved.data());
  double u2 = u;
  for (int n = 0; n < 3000; ++n) {
    const double a = cycle_servo_speed(d, st, t, dt, u, plant.force(u, t));
    const double b = cycle_servo_speed(d, restored, t, dt, u2, plant.force(u2, t));
    ASSERT_EQ(a, b) << "step " << n;
    u += dt * a;
    u2 += dt * b;
    t += dt;
  }
}

TEST(CycleServo, DrivesAWallOntoASphereInASystem) {
  // A sphere held in place under a plane wall: the wall's contact is the spring, kn = 1e6 N/m.
  System sys;
  const MaterialIndex stone = sys.laws.add_material("stone", 2500.0);
  LinearContactLaw law;
  law.kn = 1e6;
  law.ks = 5e5;
  sys.laws.set_contact(stone, stone, law);
  const double r = 5e-3;
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, sphere_mass(2500.0, r), stone);
  sys.particles.fixity[0] = fix_all;
  sys.walls.emplace_back("plate", stone, WallGeometry::plane(Vec3(0.5, 0.5, 0.5 + r), -Vec3::UnitZ()), 0.0);
  WallDrive d = drive(50.0, 40.0, 1e-5);
  d.direction = -Vec3::UnitZ();
  sys.walls.front().set_drive(d);
  sys.domain.lo = Vec3(0, 0, 0);
  sys.domain.hi = Vec3(1, 1, 1);
  sys.settings.dt = dt;
  sys.settings.skin = 1e-3;
  sys.initialize();
  sys.run(7 * steps_per_cycle);
  Extremes e;
  for (int n = 0; n < steps_per_cycle; ++n) {
    sys.run(1);
    const double f = sys.walls.front().resisting_force();
    e.max = std::max(e.max, f);
    e.min = std::min(e.min, f);
  }
  EXPECT_NEAR(e.max, 90.0, 0.5);
  EXPECT_NEAR(e.min, 10.0, 0.5);
  EXPECT_EQ(sys.walls.front().cycle_servo().cycle, 7);
}

}  // namespace
}  // namespace ballast
