// Elasto-plastic parallel bond (engine/bond/nonlinear_bond.hpp) on one bonded pair whose spheres
// are both held, the upper one moved along the bond axis at a prescribed speed, so the bond's
// normal displacement u is known at every step. With k = kbar A, F_y = sigma_y A, u_y = F_y / k
// and post-yield tangent h k, linear kinematic hardening gives the closed-form path used here:
//   pull 0 -> 3 u_y:   F = k u up to u_y, then F = F_y + h k (u - u_y); F_1 = F_y (1 + 2 h);
//   push 3 u_y -> u_y/2: elastic F = F_1 - k (3 u_y - u), zero at the permanent set
//                      u_p = 3 u_y - F_1 / k = 2 (1 - h) u_y, reverse yield at F_1 - 2 F_y
//                      (u = u_y), then F = F_1 - 2 F_y - h k (u_y - u);
//   pull again:        elastic up to the virgin hardening line (at u = 5 u_y / 2), along it to
//                      sigma = sigma_c at u_f = u_y + (sigma_c - sigma_y) A / (h k), where it breaks.
// Off values (yield_stress 0, hardening_ratio 1) are the linear bond bit for bit.

#include "engine/bond/nonlinear_bond.hpp"
#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace ballast::verification {
namespace {

constexpr double r = 0.01;
constexpr double kbar = 1e11;      // Pa/m
constexpr double sigma_y = 1e6;    // Pa
constexpr double sigma_c = 2.0123e6;  // Pa (u_f off the grid of imposed steps)
constexpr double h = 0.2;          // hardening ratio
constexpr double dt = 1e-6;
constexpr int steps_per_uy = 200;  // resolution of the imposed path

const double area = pi * r * r;
const double k = kbar * area;
const double f_y = sigma_y * area;
const double u_y = sigma_y / kbar;

/// A held bonded pair along x: sphere 2 moves at whatever velocity the test sets.
struct HeldPair {
  System sys;
  explicit HeldPair(const ParallelBondLaw& law) {
    const MaterialIndex mat = sys.laws.add_material("hdpe", 950.0);
    sys.laws.set_bond(mat, mat, law);
    EXPECT_EQ(add_held_bonded_pair(sys, mat, 950.0, r, dt), 1);
  }
  /// Moves sphere 2 by `n` steps of du (signed) each.
  void move(int n, double du) {
    sys.particles.v[1] = Vec3(du / dt, 0.0, 0.0);
    for (int s = 0; s < n && sys.bonds.broken[0] == 0; ++s) sys.advance();
  }
  [[nodiscard]] double force() const { return sys.bonds.state[0].fn; }
};

ParallelBondLaw plastic_law(double yield, double hardening) {
  ParallelBondLaw law;
  law.gap = 1e-9;
  law.kn = kbar;
  law.ks = kbar;
  law.tensile_strength = sigma_c;
  law.cohesion = 1e12;  // shear never governs here
  law.yield_stress = yield;
  law.hardening_ratio = hardening;
  return law;
}

/// The closed-form force at the displacement u of each leg of the path.
double pull_force(double u) { return u <= u_y ? k * u : f_y + h * k * (u - u_y); }
double push_force(double u) {
  const double f1 = f_y * (1.0 + 2.0 * h);
  return u >= u_y ? f1 - k * (3.0 * u_y - u) : f1 - 2.0 * f_y - h * k * (u_y - u);
}
double reload_force(double u) {
  const double f2 = push_force(0.5 * u_y);
  return std::min(f2 + k * (u - 0.5 * u_y), f_y + h * k * (u - u_y));
}

TEST(NonlinearBond, TensionCycleFollowsTheBilinearKinematicHardeningPath) {
  HeldPair pair(plastic_law(sigma_y, h));
  const double du = u_y / steps_per_uy;
  double worst = 0.0;
  auto check = [&](double expected) { worst = std::max(worst, std::abs(pair.force() - expected) / f_y); };
  for (int s = 1; s <= 3 * steps_per_uy; ++s) {
    pair.move(1, du);
    check(pull_force(s * du));
  }
  const double u1 = 3.0 * u_y;
  // The plastic displacement after the pull is the permanent set the unloading will show.
  const double set_expected = 2.0 * (1.0 - h) * u_y;
  EXPECT_NEAR(pair.sys.bonds.state[0].up / set_expected, 1.0, 1e-9);
  // Energy: the work of the pull, closed form F_y u_y (5/2 + 2 h), is the elastic strain energy
  // plus the plastic work booked with the dissipation.
  const double work = f_y * u_y * (2.5 + 2.0 * h);
  const double booked = pair.sys.stats().bond_strain + pair.sys.energy.dashpot;
  EXPECT_NEAR(booked / work, 1.0, 1e-9);
  double zero_crossing = -1.0;
  double previous = pair.force();
  const int back = 5 * steps_per_uy / 2;
  for (int s = 1; s <= back; ++s) {
    pair.move(1, -du);
    const double u = u1 - s * du;
    check(push_force(u));
    if (previous > 0.0 && pair.force() <= 0.0)  // linear interpolation of the zero crossing
      zero_crossing = u + du * (-pair.force()) / (previous - pair.force());
    previous = pair.force();
  }
  const double u2 = u1 - back * du;
  int s = 0;
  while (pair.sys.bonds.broken[0] == 0 && s < 100 * steps_per_uy) {
    pair.move(1, du);
    ++s;
    if (pair.sys.bonds.broken[0] == 0) check(reload_force(u2 + s * du));
  }
  const double u_break = u2 + s * du;
  const double u_f = u_y + (sigma_c - sigma_y) * area / (h * k);
  std::printf("[plastic bond h %.2f] max |F - F_closed| / F_y %.3g; permanent set %.6g um (closed form %.6g); "
              "breaks at u %.6g um (closed form %.6g, step %.3g um); pull work booked %.9g J (closed form %.9g)\n",
              h, worst, 1e6 * zero_crossing, 1e6 * set_expected, 1e6 * u_break, 1e6 * u_f, 1e6 * du, booked, work);
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(zero_crossing / set_expected, 1.0, 1e-9);
  ASSERT_EQ(pair.sys.bonds.broken[0], 1);
  EXPECT_EQ(pair.sys.bonds.breaks.at(0).mode, BondFailure::tension);
  EXPECT_GE(u_break, u_f - 1e-9 * u_f);
  EXPECT_LT(u_break, u_f + du);
}

TEST(NonlinearBond, PerfectlyPlasticBondHoldsTheYieldForce) {
  HeldPair pair(plastic_law(sigma_y, 0.0));
  const double du = u_y / steps_per_uy;
  pair.move(5 * steps_per_uy, du);
  EXPECT_EQ(pair.sys.bonds.broken[0], 0);
  EXPECT_NEAR(pair.force() / f_y, 1.0, 1e-12);
  EXPECT_NEAR(pair.sys.bonds.state[0].up / (4.0 * u_y), 1.0, 1e-9);
  // Compression yields at -F_y after elastic unloading over 2 u_y.
  pair.move(3 * steps_per_uy, -du);
  EXPECT_NEAR(pair.force() / f_y, -1.0, 1e-12);
}

/// Bytes of the state of a free bonded pair (sphere 2 thrown sideways and spinning) after 3000
/// steps; a second material pair with `other` as its law makes compute_bonds look laws up.
std::vector<unsigned char> free_pair_bytes(const ParallelBondLaw& law, const ParallelBondLaw* other) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2650.0);
  sys.laws.set_bond(mat, mat, law);
  if (other != nullptr) {
    const MaterialIndex extra = sys.laws.add_material("hdpe", 950.0);
    sys.laws.set_bond(extra, extra, *other);
  }
  const double m = ball_mass(2650.0, r);
  sys.settings.dt = 0.02 * std::sqrt(m / k);
  sys.settings.skin = 0.1 * r;
  sys.particles.add(1, Vec3(0.5, 0.5, 0.5), r, m, mat, 1);
  sys.particles.add(2, Vec3(0.5 + 2.0 * r, 0.5, 0.5), r, m, mat, 1);
  sys.particles.fixity[0] = fix_all;
  sys.initialize();
  EXPECT_EQ(sys.install_bonds(), 1);
  sys.particles.v[1] = Vec3(1e-3, 4e-4, -2e-4);
  sys.particles.w[1] = Vec3(0.05, -0.02, 0.03);
  for (int s = 0; s < 3000; ++s) sys.advance();
  std::vector<unsigned char> out;
  auto put = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out.insert(out.end(), b, b + n);
  };
  put(sys.particles.x[1].data(), 3 * sizeof(double));
  put(sys.particles.v[1].data(), 3 * sizeof(double));
  put(sys.particles.w[1].data(), 3 * sizeof(double));
  const BondState& st = sys.bonds.state[0];
  put(&st.fn, sizeof st.fn);
  put(st.fs.data(), 3 * sizeof(double));
  put(&st.mt, sizeof st.mt);
  put(st.mb.data(), 3 * sizeof(double));
  return out;
}

TEST(NonlinearBond, OffValuesAreTheLinearBondBitForBit) {
  ParallelBondLaw linear = plastic_law(0.0, 0.0);
  linear.tensile_strength = 1e12;
  const ParallelBondLaw on = plastic_law(sigma_y, h);
  // With a plastic law in the table compute_bonds takes the per-bond loop; its linear bond is the
  // reference. (Without one it takes the SIMD batch: TheBatchedLinearBondAgreesWithThePerBondLoop.)
  const auto reference = free_pair_bytes(linear, &on);
  // Off by yield_stress 0 or hardening_ratio 1.
  ParallelBondLaw elastic = linear;
  elastic.yield_stress = sigma_y;
  elastic.hardening_ratio = 1.0;
  EXPECT_EQ(free_pair_bytes(elastic, &on), reference);
  // Crack closure off (crack_density 0, or closure_strain 0).
  ParallelBondLaw closed = linear;
  closed.closure_strain = 1e-3;
  EXPECT_EQ(free_pair_bytes(closed, &on), reference);
  closed.closure_strain = 0.0;
  closed.crack_density = 0.5;
  EXPECT_EQ(free_pair_bytes(closed, &on), reference);
  // On, but never reaching yield: the elastic branch is the linear increment.
  ParallelBondLaw high = linear;
  high.yield_stress = 1e11;
  high.hardening_ratio = 0.5;
  EXPECT_EQ(free_pair_bytes(high, nullptr), reference);
}

TEST(NonlinearBond, TheBatchedLinearBondAgreesWithThePerBondLoop) {
  ParallelBondLaw linear = plastic_law(0.0, 0.0);
  linear.tensile_strength = 1e12;
  const ParallelBondLaw on = plastic_law(sigma_y, h);
  const auto per_bond = free_pair_bytes(linear, &on);
  const auto batched = free_pair_bytes(linear, nullptr);
  ASSERT_EQ(per_bond.size(), batched.size());
  // The same formulas, contracted into fused multiply-adds in other places: after 3,000 steps the
  // free pair's position, velocities and bond state agree to roundoff.
  const std::size_t n = per_bond.size() / sizeof(double);
  std::vector<double> a(n), b(n);
  std::memcpy(a.data(), per_bond.data(), n * sizeof(double));
  std::memcpy(b.data(), batched.data(), n * sizeof(double));
  double largest = 0.0;
  for (std::size_t q = 0; q < n; ++q) largest = std::max(largest, std::abs(a[q]));
  for (std::size_t q = 0; q < n; ++q) EXPECT_NEAR(b[q], a[q], 1e-9 * std::max(std::abs(a[q]), 1e-6 * largest)) << q;
}

}  // namespace
}  // namespace ballast::verification
