// The SIMD batch evaluates the same linear law as evaluate_linear_scalar(), entry by entry, with
// each entry's own stiffness and friction (a batch mixes pairs of different laws: ballast on
// ballast, geocell on geocell, geocell on ballast). Random contacts, sticking and sliding, with
// and without shear history, dashpots on and off, tension clamped or not.
#include "engine/system/contact_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast {
namespace {

struct Entry {
  Scalar3 d, vi, vj, wi, wj, shear;
  double ri, rj, inv_mass_sum, kn, ks, mu;
};

Entry random_entry(std::mt19937_64& rng, int c) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Entry e{};
  e.ri = 0.004 + 0.02 * std::abs(u(rng));
  e.rj = 0.001 + 0.02 * std::abs(u(rng));
  // Overlap 0-5 % of the smaller radius, along a random direction.
  Scalar3 n{u(rng), u(rng), u(rng)};
  const double nn = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  const double r = (e.ri + e.rj) - 0.05 * std::min(e.ri, e.rj) * std::abs(u(rng));
  e.d = Scalar3{r * n.x / nn, r * n.y / nn, r * n.z / nn};
  e.vi = Scalar3{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
  e.vj = Scalar3{0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
  e.wi = Scalar3{5 * u(rng), 5 * u(rng), 5 * u(rng)};
  e.wj = Scalar3{5 * u(rng), 5 * u(rng), 5 * u(rng)};
  // Two laws' worth of stiffness (ballast-like and geocell-like), friction 0.18-0.5.
  e.kn = c % 2 == 0 ? 1e8 * (1.0 + 0.5 * u(rng)) : 2e4 * (1.0 + 0.5 * u(rng));
  e.ks = e.kn / (1.0 + 0.5 * std::abs(u(rng)));
  e.mu = 0.34 + 0.16 * u(rng);
  // Shear history: none (every fifth), small (sticks) or large (slides).
  const double scale = c % 5 == 0 ? 0.0 : (c % 3 == 0 ? 10.0 : 1e-3) * e.kn * 1e-4;
  e.shear = Scalar3{scale * u(rng), scale * u(rng), scale * u(rng)};
  e.inv_mass_sum = 1.0 / (0.01 + 0.1 * std::abs(u(rng)));
  return e;
}

void check(const LinearContactLaw& law, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double dt = 1e-5;
  ContactBatch b;
  const std::size_t count = 77;  // not a multiple of the lane width: padding is exercised
  std::vector<Entry> entries;
  for (std::size_t c = 0; c < count; ++c) {
    const Entry e = random_entry(rng, static_cast<int>(c));
    entries.push_back(e);
    b.dx[c] = e.d.x, b.dy[c] = e.d.y, b.dz[c] = e.d.z;
    b.ri[c] = e.ri, b.rj[c] = e.rj;
    b.vix[c] = e.vi.x, b.viy[c] = e.vi.y, b.viz[c] = e.vi.z;
    b.vjx[c] = e.vj.x, b.vjy[c] = e.vj.y, b.vjz[c] = e.vj.z;
    b.wix[c] = e.wi.x, b.wiy[c] = e.wi.y, b.wiz[c] = e.wi.z;
    b.wjx[c] = e.wj.x, b.wjy[c] = e.wj.y, b.wjz[c] = e.wj.z;
    b.inv_mass_sum[c] = e.inv_mass_sum;
    b.sx[c] = e.shear.x, b.sy[c] = e.shear.y, b.sz[c] = e.shear.z;
    b.kn[c] = e.kn, b.ks[c] = e.ks, b.mu[c] = e.mu;
  }
  b.count = count;
  b.pad();
  evaluate_linear_batch(law, dt, b);

  int sliding = 0, sticking = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const Entry& e = entries[c];
    const double r = std::sqrt(e.d.x * e.d.x + e.d.y * e.d.y + e.d.z * e.d.z);
    const Scalar3 n{e.d.x / r, e.d.y / r, e.d.z / r};
    const double overlap = e.ri + e.rj - r;
    const double ai = e.ri - 0.5 * overlap, aj = e.rj - 0.5 * overlap;
    const Scalar3 v{e.vj.x - aj * (e.wj.y * n.z - e.wj.z * n.y) - e.vi.x - ai * (e.wi.y * n.z - e.wi.z * n.y),
                    e.vj.y - aj * (e.wj.z * n.x - e.wj.x * n.z) - e.vi.y - ai * (e.wi.z * n.x - e.wi.x * n.z),
                    e.vj.z - aj * (e.wj.x * n.y - e.wj.y * n.x) - e.vi.z - ai * (e.wi.x * n.y - e.wi.y * n.x)};
    LinearContactLaw own = law;
    own.mu = e.mu;
    double shear[3] = {e.shear.x, e.shear.y, e.shear.z};
    const ScalarContactResult s = evaluate_linear_scalar(own, n, overlap, v, 1.0 / e.inv_mass_sum, e.kn, e.ks, dt, shear);
    (s.sliding ? sliding : sticking) += 1;
    const double fscale = std::abs(s.normal_force) + std::abs(shear[0]) + std::abs(shear[1]) + std::abs(shear[2]) + 1e-30;
    const double tol = 1e-12 * fscale;
    EXPECT_NEAR(b.fx[c], s.force.x, tol) << c;
    EXPECT_NEAR(b.fy[c], s.force.y, tol) << c;
    EXPECT_NEAR(b.fz[c], s.force.z, tol) << c;
    EXPECT_NEAR(b.fn[c], s.normal_force, tol) << c;
    EXPECT_NEAR(b.sx[c], shear[0], tol) << c;
    EXPECT_NEAR(b.sy[c], shear[1], tol) << c;
    EXPECT_NEAR(b.sz[c], shear[2], tol) << c;
    EXPECT_NEAR(b.arm_i[c], ai, 1e-15) << c;
    EXPECT_NEAR(b.arm_j[c], aj, 1e-15) << c;
    const double escale = std::abs(s.slip_energy) + std::abs(s.dashpot_energy) + fscale * 1e-9;
    EXPECT_NEAR(b.slip[c], s.slip_energy, 1e-9 * escale) << c;
    EXPECT_NEAR(b.dash[c], s.dashpot_energy, 1e-9 * escale) << c;
  }
  EXPECT_GT(sliding, 10);
  EXPECT_GT(sticking, 10);
}

TEST(ContactBatch, MatchesTheScalarLawPerEntryWithoutDashpots) { check(LinearContactLaw{}, 1); }

TEST(ContactBatch, MatchesTheScalarLawPerEntryWithDashpots) {
  LinearContactLaw law;
  law.beta_n = 0.3;
  law.beta_s = 0.2;
  law.gamma_n = 50.0;
  law.no_tension = true;
  check(law, 2);
}

}  // namespace
}  // namespace ballast
