// Periodic boundaries (serial halo): a sphere leaving through a periodic face re-enters through
// the opposite one with its velocity, and spheres touching across the face interact with the
// linear law as if the box were repeated: F = kn * overlap with the overlap taken across the face,
// and an elastic head-on collision of equal spheres across the face exchanges their velocities.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

namespace ballast::verification {
namespace {

constexpr double len = 0.2;
constexpr double r = 0.01;
constexpr double rho = 2500.0;
constexpr double kn = 1e6;

void periodic_box(System& sys, double dt) {
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  LinearContactLaw law;
  law.kn = kn;
  law.ks = kn;
  law.mu = 0.0;
  sys.laws.set_contact(mat, mat, law);
  sys.domain.lo = Vec3::Zero();
  sys.domain.hi = Vec3(len, len, len);
  sys.domain.periodic = {true, false, false};
  sys.settings.dt = dt;
  sys.settings.skin = 0.2 * r;
}

std::size_t index_of(const System& sys, ParticleId id) {
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == id) return i;
  ADD_FAILURE() << "no sphere " << id;
  return 0;
}

TEST(PeriodicBoundary, SphereCrossingTheFaceKeepsMoving) {
  System sys;
  periodic_box(sys, 1e-4);
  sys.particles.add(1, Vec3(0.15, 0.1, 0.1), r, ball_mass(rho, r), 0);
  const Vec3 v(1.0, 0.05, 0.0);
  sys.particles.v[0] = v;
  sys.initialize();
  sys.run(2500);  // 0.25 m along x: through the face at x = 0.2 once
  ASSERT_EQ(sys.particles.n_owned, 1u);
  EXPECT_EQ(sys.particles.v[0], v);
  const Vec3 expected = Vec3(0.15, 0.1, 0.1) + v * sys.time;
  const Vec3 off = sys.domain.minimum_image(sys.particles.x[0] - expected);
  EXPECT_LT(off.norm(), 1e-12);
  // Wrapped back into the box (up to the skin: wrapping happens at neighbour rebuilds).
  EXPECT_GT(sys.particles.x[0].x(), 0.0);
  EXPECT_LT(sys.particles.x[0].x(), len + sys.settings.skin);
}

TEST(PeriodicBoundary, ContactForceAcrossTheFace) {
  const double overlap = 1e-4;
  System sys;
  periodic_box(sys, 1e-5);
  // A near x = 0, B near x = len; their distance through the face is 2r - overlap.
  sys.particles.add(1, Vec3(0.5 * r, 0.1, 0.1), r, ball_mass(rho, r), 0);
  sys.particles.add(2, Vec3(len - 1.5 * r + overlap, 0.1, 0.1), r, ball_mass(rho, r), 0);
  sys.initialize();
  const Vec3 fa = sys.particles.f[index_of(sys, 1)];
  const Vec3 fb = sys.particles.f[index_of(sys, 2)];
  // A is pushed towards +x (B is on its left through the face), B towards -x.
  EXPECT_NEAR(fa.x() / (kn * overlap), 1.0, 1e-9);
  EXPECT_NEAR(fb.x() / (-kn * overlap), 1.0, 1e-9);
  EXPECT_LT(std::abs(fa.y()) + std::abs(fa.z()), 1e-12);
  EXPECT_EQ(sys.stats().contacts, 1);
}

TEST(PeriodicBoundary, HeadOnCollisionAcrossTheFace) {
  const double m = ball_mass(rho, r);
  const double t_c = pi * std::sqrt(0.5 * m / kn);
  System sys;
  periodic_box(sys, t_c / 100.0);
  const double v = 1.0;
  sys.particles.add(1, Vec3(0.03, 0.1, 0.1), r, m, 0);
  sys.particles.add(2, Vec3(len - 0.03, 0.1, 0.1), r, m, 0);
  sys.particles.v[0] = Vec3(-v, 0.0, 0.0);
  sys.particles.v[1] = Vec3(v, 0.0, 0.0);
  sys.initialize();
  // They meet through the face after (0.06 - 2r) / (2v) = 0.02 s; run to 0.03 s.
  sys.run(static_cast<std::int64_t>(0.03 / sys.settings.dt));
  EXPECT_NEAR(sys.particles.v[index_of(sys, 1)].x() / v, 1.0, 1e-4);   // bounced back to +x
  EXPECT_NEAR(sys.particles.v[index_of(sys, 2)].x() / -v, 1.0, 1e-4);  // and -x
}

}  // namespace
}  // namespace ballast::verification
