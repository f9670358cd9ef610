// Cantilever of N + 1 equal spheres in a straight line (spacing L_s = 2R), joined by N parallel
// bonds, sphere 0 clamped (all DOFs fixed), a transverse force F on the tip sphere.
//
// Load: the System has no external-force hook, but gravitational mass (`mass`, used for m g) and
// inertial mass (`inv_mass`) are separate fields. Gravity is switched on, every sphere but the tip
// gets zero gravitational mass and the tip gets F / g; all keep their physical inertia. So F acts
// on the tip only, exactly, and local damping brings the chain to rest.
//
// Bond stiffness, per bond: bending M = kbar_n I dtheta, shear F_s = kbar_s A du (I = pi rbar^4/4,
// A = pi rbar^2). Equilibrium of the part beyond joint m (at x_m = (m - 1/2) L_s, m = 1..N; tip
// at L = N L_s): every bond carries shear F and moment M_m = F (L - x_m). Kinematics of the chain
// (sphere centres y_k, rotations theta_k, contact point R from each centre):
//   y_k = y_{k-1} + R theta_{k-1} + du_k + R theta_k,  theta_k = theta_{k-1} + dtheta_k,
// so each joint rotation dtheta_m moves the tip by dtheta_m (L - x_m), and
//   w_tip = sum_m F (L - x_m)^2 / (kbar_n I) + N F / (kbar_s A)
//         = F L_s^2 (N^3/3 - N/12) / (kbar_n I) + N F / (kbar_s A).
// The first term is Euler-Bernoulli w = F L^3 / (3 E I) with
//   E I = kbar_n I L_s   (moment per joint rotation, times joint spacing = moment per curvature),
// times (1 - 1/(4 N^2)) for discreteness; the second is the shear (Timoshenko) part, relative size
// 3 kbar_n rbar^2 / (16 kbar_s R^2 N^2) = 0.19 % here (slender enough to be small; included).
// Tip rotation: theta_tip = sum_m F (L - x_m) / (kbar_n I) = F L^2 / (2 E I), with no discreteness
// term.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr double tol_euler_bernoulli = 1e-2;  // continuum formula (+ shear), discreteness 0.25 %
constexpr double tol_discrete = 1e-4;         // exact sum for the discrete chain
constexpr double tol_rotation = 1e-4;         // tip slope vs F L^2 / (2 E I)

TEST(BondedBeam, CantileverTipLoadMatchesEulerBernoulli) {
  const int n_seg = 10;
  const double r = 0.01;
  const double rho = 2500.0;
  const double kbar_n = 1e9;
  const double kbar_s = 1e9;
  const double g = 10.0;
  const double force = 0.012;  // N: tip deflection ~ 1e-3 L, well inside small rotations

  System sys;
  const MaterialIndex mat = sys.laws.add_material("beam", rho);
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = kbar_n;
  law.ks = kbar_s;
  law.tensile_strength = 1e20;
  law.cohesion = 1e20;
  sys.laws.set_bond(mat, mat, law);  // no contact law: the bonds alone carry the load
  sys.settings.gravity = Vec3(0.0, 0.0, -g);
  sys.settings.local_damping = 0.7;
  sys.settings.dt = 2e-5;  // critical ~1e-4 s (rotation of a sphere between two bonds)
  sys.settings.skin = 0.1 * r;
  const double m = ball_mass(rho, r);
  for (int k = 0; k <= n_seg; ++k) {
    const std::size_t i = sys.particles.add(k, Vec3(0.1 + 2.0 * r * k, 0.5, 0.5), r, m, mat, 1);
    sys.particles.mass[i] = (k == n_seg) ? force / g : 0.0;  // gravitational mass only
  }
  sys.particles.fixity[0] = fix_all;
  sys.initialize();
  ASSERT_EQ(sys.install_bonds(), n_seg);

  auto tip = [&]() -> std::size_t {
    for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
      if (sys.particles.id[i] == n_seg) return i;
    return 0;
  };
  const double z0 = sys.particles.x[tip()].z();
  double w = 0.0;
  double last = -1.0;
  bool settled = false;
  for (int block = 0; block < 100 && !settled; ++block) {
    sys.run(5000);
    w = z0 - sys.particles.x[tip()].z();
    settled = std::abs(w - last) < 1e-7 * std::abs(w);
    last = w;
  }
  ASSERT_TRUE(settled);
  const double rbar = r;
  const double area = pi * rbar * rbar;
  const double inertia = pi * rbar * rbar * rbar * rbar / 4.0;
  const double seg = 2.0 * r;
  const double length = n_seg * seg;
  const double ei = kbar_n * inertia * seg;
  const double w_shear = n_seg * force / (kbar_s * area);
  const double w_eb = force * length * length * length / (3.0 * ei) + w_shear;
  const double nn = static_cast<double>(n_seg);
  const double w_discrete = force * seg * seg * (nn * nn * nn / 3.0 - nn / 12.0) / (kbar_n * inertia) + w_shear;
  EXPECT_NEAR(w / w_eb, 1.0, tol_euler_bernoulli);
  EXPECT_NEAR(w / w_discrete, 1.0, tol_discrete);

  // Tip rotation from the last segment (the engine keeps angular velocity, not orientation):
  // z_N - z_{N-1} = -(R theta_{N-1} + du + R theta_N), theta_{N-1} = theta_N - dtheta_N,
  // dtheta_N = F (L_s / 2) / (kbar_n I), du = F / (kbar_s A).
  const std::size_t i_last = tip();
  std::size_t i_prev = 0;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    if (sys.particles.id[i] == n_seg - 1) i_prev = i;
  const Vec3 d = sys.particles.x[i_last] - sys.particles.x[i_prev];
  const double dtheta_last = force * 0.5 * seg / (kbar_n * inertia);
  const double theta_tip = (-d.z() - force / (kbar_s * area) + r * dtheta_last) / seg;
  const double theta_expected = force * length * length / (2.0 * ei);
  EXPECT_NEAR(theta_tip / theta_expected, 1.0, tol_rotation);
  std::printf("[beam] w %.6e m: vs Euler-Bernoulli+shear %.2e, vs discrete sum %.2e; tip slope %.2e "
              "(shear part %.2f %%)\n",
              w, w / w_eb - 1.0, w / w_discrete - 1.0, theta_tip / theta_expected - 1.0,
              100.0 * w_shear / w_eb);
}

}  // namespace
}  // namespace ballast::verification
