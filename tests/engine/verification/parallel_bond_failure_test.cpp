// Linear parallel bond between two spheres driven at constant small velocity (both spheres have
// all DOFs fixed, so the prescribed velocities are kept exactly). Closed forms, A = pi rbar^2:
//   elastic:  F_n = kbar_n A * extension,  F_s = kbar_s A * s (s = tangential offset);
//   tension:  breaks when sigma = F_n / A reaches sigma_c;
//   shear:    breaks when tau = F_s / A reaches c - sigma tan(phi) (sigma tension positive).
// Extension and offset are measured from the sphere positions, not from the bond state.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double kbar = 1e11;  // Pa/m, normal and shear
constexpr double dt = 1e-6;
constexpr double speed = 1e-3;  // m/s: one step moves 1e-9 m, i.e. 100 Pa of bond stress
constexpr ParticleId id_a = 7;  // held in place
constexpr ParticleId id_b = 3;  // driven; the lower ID, so the bond is stored as (3, 7)
constexpr BodyId body = 5;
constexpr double tol_stiffness = 1e-6;  // relative, F against kbar A * displacement

std::size_t index_of(const System& sys, ParticleId id) {
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == id) return i;
  ADD_FAILURE() << "no sphere " << id;
  return 0;
}

void build_pair(System& sys, const ParallelBondLaw& law) {
  const MaterialIndex mat = sys.laws.add_material("rock", 2650.0);
  sys.laws.set_bond(mat, mat, law);  // no contact law: only the bond acts
  sys.settings.dt = dt;
  sys.settings.skin = 0.1 * r;
  const double m = ball_mass(2650.0, r);
  sys.particles.add(id_a, Vec3(0.5, 0.5, 0.5), r, m, mat, body);
  sys.particles.add(id_b, Vec3(0.5 + 2.0 * r, 0.5, 0.5), r, m, mat, body);
  sys.particles.fixity[0] = fix_all;
  sys.particles.fixity[1] = fix_all;
  sys.initialize();
  ASSERT_EQ(sys.install_bonds(), 1);
}

ParallelBondLaw bond_law(double sigma_c, double cohesion, double phi_deg) {
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.radius_multiplier = 1.0;
  law.kn = kbar;
  law.ks = kbar;
  law.tensile_strength = sigma_c;
  law.cohesion = cohesion;
  law.friction_angle = phi_deg * pi / 180.0;
  return law;
}

void drive_b(System& sys, const Vec3& v) { sys.particles.v[index_of(sys, id_b)] = v; }
Vec3 rel(const System& sys) {
  return sys.particles.x[index_of(sys, id_b)] - sys.particles.x[index_of(sys, id_a)];
}
Vec3 force_on_a(const System& sys) { return sys.particles.f[index_of(sys, id_a)]; }

const double area = pi * r * r;

TEST(ParallelBondFailure, TensionAtTensileStrength) {
  const double sigma_c = 1.00037e6;  // not a whole number of steps: no ties
  System sys;
  build_pair(sys, bond_law(sigma_c, 1e7, 0.0));
  const double d0 = rel(sys).norm();
  drive_b(sys, Vec3(speed, 0.0, 0.0));
  double worst_stiffness = 0.0;
  double ext_before = 0.0;
  while (sys.bonds.breaks.empty() && sys.step < 100000) {
    const double ext = rel(sys).norm() - d0;
    sys.advance();
    if (!sys.bonds.breaks.empty()) {
      ext_before = ext;
      break;
    }
    const double extension = rel(sys).norm() - d0;
    const double expected = kbar * area * extension;  // pulls A towards B (+x)
    worst_stiffness = std::max(worst_stiffness, std::abs(force_on_a(sys).x() - expected) / expected);
  }
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
  const BreakEvent& e = sys.bonds.breaks[0];
  const double ext_break = rel(sys).norm() - d0;
  // First step at which kbar_n * extension >= sigma_c (allow a 1 % of one step for round-off).
  const double slack = 0.01 * speed * dt;
  EXPECT_LT(kbar * ext_before, sigma_c + kbar * slack);
  EXPECT_GE(kbar * ext_break, sigma_c - kbar * slack);
  EXPECT_EQ(e.mode, BondFailure::tension);
  EXPECT_EQ(e.a, id_b);
  EXPECT_EQ(e.b, id_a);
  EXPECT_EQ(e.body, body);
  EXPECT_NEAR(e.sigma / sigma_c, 1.0, kbar * speed * dt / sigma_c * 1.01);
  EXPECT_LT(worst_stiffness, tol_stiffness);
  EXPECT_EQ(sys.bonds.intact(), 0u);
  sys.advance();
  EXPECT_EQ(force_on_a(sys).norm(), 0.0);  // broken: nothing transmitted, no contact law
  std::printf("[bond tension] break at sigma/sigma_c - 1 = %.2e (one step = %.1e), stiffness err %.2e\n",
              kbar * ext_break / sigma_c - 1.0, kbar * speed * dt / sigma_c, worst_stiffness);
}

// Drives B by `v` until the bond breaks; the shear strength is c - sigma tan(phi) with sigma and
// tau from positions: sigma = kbar (d - d0), tau = kbar |tangential offset| (n rotates by < 1e-3
// rad, which changes the tangential path length by < 1e-7 relative).
struct ShearOutcome {
  double margin_before = 0.0;  // tau - strength at the last intact step
  double margin_at = 0.0;      // tau - strength at the breaking step
  double worst_stiffness = 0.0;
};

ShearOutcome shear_until_break(System& sys, double d0, double cohesion, double tan_phi) {
  ShearOutcome out;
  const Vec3 x_start = rel(sys);
  drive_b(sys, Vec3(0.0, speed, 0.0));
  auto margin = [&]() {
    const Vec3 d = rel(sys);
    const double sigma = kbar * (d.norm() - d0);
    const double tau = kbar * std::abs(d.y() - x_start.y());
    return tau - (cohesion - sigma * tan_phi);
  };
  while (sys.bonds.breaks.empty() && sys.step < 200000) {
    const double before = margin();
    sys.advance();
    if (!sys.bonds.breaks.empty()) {
      out.margin_before = before;
      out.margin_at = margin();
      break;
    }
    // Shear force = the part of the force in the current contact plane (under a preload the
    // rotated normal force also has a y component, fn * s / d).
    const Vec3 n = rel(sys).normalized();
    const Vec3 f = force_on_a(sys);
    const double fs = (f - f.dot(n) * n).norm();
    const double s = rel(sys).y() - x_start.y();
    const double expected = kbar * area * s;
    if (s > 100.0 * speed * dt) {
      EXPECT_GT(f.y(), 0.0);  // resists B's motion: pulls A along +y
      out.worst_stiffness = std::max(out.worst_stiffness, std::abs(fs - expected) / expected);
    }
  }
  return out;
}

TEST(ParallelBondFailure, ShearAtCohesionWithoutFriction) {
  const double cohesion = 1.00037e6;
  System sys;
  build_pair(sys, bond_law(1e8, cohesion, 0.0));
  const double d0 = rel(sys).norm();
  const ShearOutcome got = shear_until_break(sys, d0, cohesion, 0.0);
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
  const double slack = 0.01 * kbar * speed * dt;
  EXPECT_LT(got.margin_before, slack);
  EXPECT_GE(got.margin_at, -slack);
  EXPECT_EQ(sys.bonds.breaks[0].mode, BondFailure::shear);
  EXPECT_EQ(sys.bonds.breaks[0].a, id_b);
  EXPECT_EQ(sys.bonds.breaks[0].b, id_a);
  EXPECT_NEAR(sys.bonds.breaks[0].tau / cohesion, 1.0, 1.01 * kbar * speed * dt / cohesion);
  EXPECT_LT(got.worst_stiffness, tol_stiffness);
  std::printf("[bond shear phi=0] margins %.1f / %.1f Pa (step %.0f Pa), stiffness err %.2e\n",
              got.margin_before, got.margin_at, kbar * speed * dt, got.worst_stiffness);
}

TEST(ParallelBondFailure, ShearUnderCompressiveNormalPreload) {
  const double cohesion = 1e6;
  const double phi_deg = 30.0;
  const double tan_phi = std::tan(phi_deg * pi / 180.0);
  System sys;
  build_pair(sys, bond_law(1e8, cohesion, phi_deg));
  const double d0 = rel(sys).norm();
  // Preload: push B towards A by 2e-5 m, i.e. sigma = -2 MPa (compression).
  drive_b(sys, Vec3(-speed, 0.0, 0.0));
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    sys.advance();
    const double closure = d0 - rel(sys).norm();
    if (k > 100) worst = std::max(worst, std::abs(-force_on_a(sys).x() - kbar * area * closure) /
                                             (kbar * area * closure));
  }
  EXPECT_LT(worst, tol_stiffness);  // compression pushes A away from B (-x)
  const double sigma_pre = kbar * (rel(sys).norm() - d0);
  ASSERT_LT(sigma_pre, -1.9e6);
  const ShearOutcome got = shear_until_break(sys, d0, cohesion, tan_phi);
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
  const double slack = 0.01 * kbar * speed * dt;
  EXPECT_LT(got.margin_before, slack);
  EXPECT_GE(got.margin_at, -slack);
  EXPECT_EQ(sys.bonds.breaks[0].mode, BondFailure::shear);
  // Strength raised by the preload: tau at failure = c - sigma tan(phi) ~ 2.15 MPa, not c.
  EXPECT_NEAR(sys.bonds.breaks[0].tau / (cohesion - sigma_pre * tan_phi), 1.0, 1e-3);
  EXPECT_LT(got.worst_stiffness, tol_stiffness);
  std::printf("[bond shear preload] sigma %.3e Pa, tau at break %.4e (c - sigma tan phi = %.4e), "
              "margins %.1f / %.1f Pa\n",
              sigma_pre, sys.bonds.breaks[0].tau, cohesion - sigma_pre * tan_phi, got.margin_before,
              got.margin_at);
}

}  // namespace
}  // namespace ballast::verification

namespace ballast::verification {
namespace {

// A bond that exists before initialize() (read from a snapshot, say) carries the force of its
// state; initialize() must not advance it by v dt: at t = 0 nothing has moved yet.
TEST(ParallelBondFailure, InitializeDoesNotAdvanceExistingBond) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2650.0);
  sys.laws.set_bond(mat, mat, bond_law(1e7, 1e7, 0.0));
  sys.settings.dt = dt;
  sys.settings.skin = 0.1 * r;
  const double m = ball_mass(2650.0, r);
  sys.particles.add(id_a, Vec3(0.5, 0.5, 0.5), r, m, mat, body);
  sys.particles.add(id_b, Vec3(0.5 + 2.0 * r, 0.5, 0.5), r, m, mat, body);
  sys.particles.fixity[0] = fix_all;
  sys.particles.fixity[1] = fix_all;
  sys.particles.v[1] = Vec3(speed, speed, 0.0);
  sys.bonds.add(id_a, id_b, BondSection::make(r, kbar, kbar, 1e7, 1e7, 0.0, 1.0), body);
  sys.initialize();
  EXPECT_EQ(force_on_a(sys).norm(), 0.0);
  sys.run(10);
  const Vec3 d = rel(sys) - Vec3(2.0 * r, 0.0, 0.0);  // displacement of B since t = 0
  EXPECT_NEAR(force_on_a(sys).norm() / (kbar * area * d.norm()), 1.0, 1e-6);
}

}  // namespace
}  // namespace ballast::verification

namespace ballast::verification {
namespace {

// Moment terms of the bond stresses (beta = 1). B spins about its own centre, A held:
//   twist about n by theta:       M_t = kbar_s J theta,  tau = M_t rbar / J = kbar_s rbar theta
//     (the contact point lies on the axis: no shear force) -> shear failure at tau = c;
//   bend about z (normal to n):   M_b = kbar_n I theta,  sigma = M_b rbar / I = kbar_n rbar theta
//     (plus a shear force kbar_s A R theta from the contact point's motion) -> tension failure.
double spin_until_break(System& sys, const Vec3& w) {
  sys.particles.w[index_of(sys, id_b)] = w;
  while (sys.bonds.breaks.empty() && sys.step < 100000) sys.advance();
  return w.norm() * static_cast<double>(sys.step) * dt;  // rotation angle at the breaking step
}

TEST(ParallelBondFailure, TwistBreaksInShearAtCohesion) {
  const double cohesion = 1.00037e6;
  System sys;
  build_pair(sys, bond_law(1e8, cohesion, 0.0));
  const double w = 0.1;  // rad/s: 1e-7 rad per step, i.e. 100 Pa of tau
  const double theta = spin_until_break(sys, Vec3(w, 0.0, 0.0));
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
  EXPECT_EQ(sys.bonds.breaks[0].mode, BondFailure::shear);
  const double theta_c = cohesion / (kbar * r);
  EXPECT_GE(theta, theta_c * (1.0 - 1e-9));
  EXPECT_LT(theta, theta_c + w * dt * 1.01);
}

TEST(ParallelBondFailure, BendingBreaksInTensionAtTensileStrength) {
  const double sigma_c = 1.00037e6;
  System sys;
  build_pair(sys, bond_law(sigma_c, 1e8, 0.0));
  const double w = 0.1;
  const double theta = spin_until_break(sys, Vec3(0.0, 0.0, w));
  ASSERT_EQ(sys.bonds.breaks.size(), 1u);
  EXPECT_EQ(sys.bonds.breaks[0].mode, BondFailure::tension);
  const double theta_c = sigma_c / (kbar * r);
  EXPECT_GE(theta, theta_c * (1.0 - 1e-9));
  EXPECT_LT(theta, theta_c + w * dt * 1.01);
}

}  // namespace
}  // namespace ballast::verification
