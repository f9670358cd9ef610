// Contact history: the shear spring is an incremental quantity, so it must equal ks times the
// tangential displacement accumulated since the contact formed (also for a contact that exists
// at t = 0), and it must survive neighbour rebuilds bit for bit (history keyed by sphere IDs).

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double rho = 2500.0;
constexpr double kn = 1e6;
constexpr double g = 9.81;

std::size_t index_of(const System& sys, ParticleId id) {
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == id) return i;
  ADD_FAILURE() << "no sphere " << id;
  return 0;
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

LinearContactLaw sticky_law() {
  LinearContactLaw law;
  law.kn = kn;
  law.ks = kn;
  law.mu = 0.8;
  law.beta_n = 0.3;
  law.beta_s = 0.3;
  return law;
}

// Two spheres in contact from t = 0, both with all DOFs fixed; B slides tangentially at constant
// speed. Closed form: |F_s| = ks * s, s = tangential displacement of B since t = 0.
TEST(ContactHistory, ShearSpringEqualsStiffnessTimesDisplacementFromStart) {
  const double overlap = 1e-4;
  const double v = 1e-3;
  const double dt = 1e-6;
  System sys;
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  LinearContactLaw law;
  law.kn = kn;
  law.ks = 0.5 * kn;
  law.mu = 10.0;  // no slip
  sys.laws.set_contact(mat, mat, law);
  sys.settings.dt = dt;
  sys.settings.skin = 0.1 * r;
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, ball_mass(rho, r), mat);
  sys.particles.add(2, Vec3(0.5, 0.5, 0.5 + 2.0 * r - overlap), r, ball_mass(rho, r), mat);
  sys.particles.fixity[0] = fix_all;
  sys.particles.fixity[1] = fix_all;
  sys.particles.v[1] = Vec3(v, 0.0, 0.0);
  const Vec3 start = sys.particles.x[1];
  sys.initialize();
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    sys.advance();
    const std::size_t a = index_of(sys, 1);
    const std::size_t b = index_of(sys, 2);
    const Vec3 n = (sys.particles.x[b] - sys.particles.x[a]).normalized();
    const Vec3 f = sys.particles.f[b];
    const double fs = (f - f.dot(n) * n).norm();
    const double s = sys.particles.x[b].x() - start.x();
    const double expected = law.ks * s;  // n turns by s / (2r) < 1e-5 rad: negligible
    worst = std::max(worst, std::abs(fs - expected) / expected);
  }
  EXPECT_LT(worst, 1e-6);
  std::printf("[shear spring from t=0] worst |F_s - ks s| / (ks s) = %.2e\n", worst);
}

// Sphere 2 rests on sphere 1 (fixed) with its rotation fixed; a tilted gravity loads the contact
// tangentially and the shear spring holds it. Two identical systems, one forced to rebuild.
void build_stack(System& sys) {
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  sys.laws.set_contact(mat, mat, sticky_law());
  sys.settings.gravity = Vec3(2.0, 0.0, -g);
  sys.settings.sort_every = 1;  // reorder spheres at every rebuild as well
  const double m = ball_mass(rho, r);
  sys.settings.dt = 0.05 * std::sqrt(m / kn);
  sys.settings.skin = 0.1 * r;
  // Added top first, so the reordering by cell actually permutes the arrays.
  sys.particles.add(2, Vec3(0.5, 0.5, 0.5 + 2.0 * r - m * g / kn), r, m, mat);
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, m, mat);
  sys.particles.fixity[0] = fix_rotation;
  sys.particles.fixity[1] = fix_all;
  sys.initialize();
}

TEST(ContactHistory, SphereSphereShearSurvivesForcedRebuild) {
  System a;
  System b;
  build_stack(a);
  build_stack(b);
  a.run(5000);
  b.run(5000);
  ASSERT_EQ(a.neighbors().pair_count(), 1u);
  const Vec3 before = b.pair_shear(0);
  ASSERT_GT(before.norm(), 0.5 * ball_mass(rho, r) * 2.0);  // carries the tangential load
  const std::int64_t rebuilds = b.rebuild_count();
  b.request_rebuild();
  b.advance();
  a.advance();
  EXPECT_EQ(b.rebuild_count(), rebuilds + 1);
  EXPECT_EQ(a.rebuild_count(), rebuilds);
  EXPECT_TRUE(same_bits(a.pair_shear(0), b.pair_shear(0)));
  a.run(100);
  b.run(100);
  EXPECT_TRUE(same_bits(a.pair_shear(0), b.pair_shear(0)));
  EXPECT_TRUE(same_bits(a.particles.x[index_of(a, 2)], b.particles.x[index_of(b, 2)]));
  EXPECT_TRUE(same_bits(a.particles.v[index_of(a, 2)], b.particles.v[index_of(b, 2)]));
}

void build_on_plane(System& sys) {
  const MaterialIndex mat = sys.laws.add_material("ball", rho);
  sys.laws.set_contact(mat, mat, sticky_law());
  sys.settings.gravity = Vec3(3.0, 1.0, -g);
  const double m = ball_mass(rho, r);
  sys.settings.dt = 0.05 * std::sqrt(m / kn);
  sys.settings.skin = 0.1 * r;
  add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ());
  sys.particles.add(1, Vec3(0.5, 0.5, r - m * g / kn), r, m, mat);
  sys.particles.fixity[0] = fix_rotation;
  sys.initialize();
}

TEST(ContactHistory, WallShearSurvivesForcedRebuild) {
  System a;
  System b;
  build_on_plane(a);
  build_on_plane(b);
  a.run(5000);
  b.run(5000);
  // Held by the shear spring: strain energy ~ |F_s|^2 / (2 ks) with |F_s| = m |g_t|.
  const double m = ball_mass(rho, r);
  const double fs = m * std::sqrt(10.0);
  ASSERT_NEAR(a.stats().contact_strain, 0.5 * fs * fs / kn + 0.5 * m * m * g * g / kn, 1e-3 * fs * fs / kn);
  b.request_rebuild();
  const std::int64_t rebuilds = b.rebuild_count();
  a.run(100);
  b.run(100);
  EXPECT_EQ(b.rebuild_count(), rebuilds + 1);
  EXPECT_TRUE(same_bits(a.particles.x[0], b.particles.x[0]));
  EXPECT_TRUE(same_bits(a.particles.v[0], b.particles.v[0]));
  EXPECT_EQ(a.stats().contact_strain, b.stats().contact_strain);
}

}  // namespace
}  // namespace ballast::verification
