// The SIMD bond batch advances each bond as evaluate_parallel_bond() does and finds the same
// failures as parallel_bond_failure(), entry by entry: random bonds of two sections (ballast- and
// geocell-like), fresh (no force yet), turning a little (the rotation's series) or a lot (its
// square root), intact, failing in tension and failing in shear.
#include "engine/system/bond_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace ballast {
namespace {

struct Entry {
  Vec3 d, vi, vj, wi, wj;
  double ri = 0.0, rj = 0.0;
  BondSection s;
  BondState st;
};

Vec3 random_vec(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Vec3(scale * u(rng), scale * u(rng), scale * u(rng));
}

Entry random_entry(std::mt19937_64& rng, int c) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Entry e;
  const bool ballast = c % 2 == 0;
  e.ri = ballast ? 0.004 + 0.01 * std::abs(u(rng)) : 1e-3;
  e.rj = ballast ? 0.004 + 0.01 * std::abs(u(rng)) : 1e-3;
  // A gap of +-2 % of the smaller radius (overlapping cluster spheres and stretched wall bonds).
  const Vec3 dir = random_vec(rng, 1.0).normalized();
  e.d = (e.ri + e.rj + 0.02 * std::min(e.ri, e.rj) * u(rng)) * dir;
  e.vi = random_vec(rng, 0.1);
  e.vj = random_vec(rng, 0.1);
  e.wi = random_vec(rng, 5.0);
  e.wj = random_vec(rng, 5.0);
  const double kn = ballast ? 1.2e8 / (e.ri + e.rj) : 5.3e7 / (e.ri + e.rj);
  const double rbar = std::min(e.ri, e.rj);
  e.s = ballast ? BondSection::make(rbar, kn, kn, 1.7e7, 1.65e7, std::tan(55.0 * pi / 180.0), 1.0)
                : BondSection::make(rbar, kn, kn, 8.7e6, 3.98e7, 0.0, 1.0);
  // State: none (every fifth: a fresh bond); in the plane of a slightly turned axis (the series)
  // or a turned one (the root); mostly intact, some past their tensile or shear strength.
  if (c % 5 != 0) {
    const double load = (c % 7 == 0 ? 1.5 : 0.2) * e.s.sigma_c * e.s.area();
    const Vec3 tilt = c % 3 == 0 ? 0.3 * random_vec(rng, 1.0) : 1e-4 * random_vec(rng, 1.0);
    const Vec3 old_n = (dir + tilt).normalized();
    auto in_plane = [&](const Vec3& v) { return Vec3(v - v.dot(old_n) * old_n); };
    e.st.fn = (c % 11 == 0 ? 1.2 : 0.3 * u(rng)) * e.s.sigma_c * e.s.area();
    e.st.fs = in_plane(random_vec(rng, load));
    e.st.mt = load * rbar * u(rng);
    e.st.mb = in_plane(random_vec(rng, 0.1 * load * rbar));
  }
  return e;
}

TEST(BondBatchTest, MatchesTheScalarBondEntryByEntry) {
  std::mt19937_64 rng(20261223);
  const double dt = 1e-5;
  BondBatch b;
  const std::size_t count = 61;  // not a multiple of the lane width: padding is exercised
  std::vector<Entry> entries;
  for (std::size_t c = 0; c < count; ++c) {
    const Entry e = random_entry(rng, static_cast<int>(c));
    entries.push_back(e);
    b.dx[c] = e.d[0], b.dy[c] = e.d[1], b.dz[c] = e.d[2];
    b.ri[c] = e.ri, b.rj[c] = e.rj;
    b.vix[c] = e.vi[0], b.viy[c] = e.vi[1], b.viz[c] = e.vi[2];
    b.vjx[c] = e.vj[0], b.vjy[c] = e.vj[1], b.vjz[c] = e.vj[2];
    b.wix[c] = e.wi[0], b.wiy[c] = e.wi[1], b.wiz[c] = e.wi[2];
    b.wjx[c] = e.wj[0], b.wjy[c] = e.wj[1], b.wjz[c] = e.wj[2];
    const BondSection& s = e.s;
    b.radius[c] = s.radius, b.kn[c] = s.kn, b.ks[c] = s.ks;
    b.sigma_c[c] = s.sigma_c, b.cohesion[c] = s.cohesion, b.tan_phi[c] = s.tan_phi, b.beta[c] = s.beta;
    b.fn[c] = e.st.fn, b.fsx[c] = e.st.fs[0], b.fsy[c] = e.st.fs[1], b.fsz[c] = e.st.fs[2];
    b.mt[c] = e.st.mt, b.mbx[c] = e.st.mb[0], b.mby[c] = e.st.mb[1], b.mbz[c] = e.st.mb[2];
  }
  b.count = count;
  b.pad();
  evaluate_parallel_bond_batch(dt, b);

  int failures[3] = {0, 0, 0};
  for (std::size_t c = 0; c < count; ++c) {
    const Entry& e = entries[c];
    const double r = e.d.norm();
    const Vec3 n = e.d / r;
    const double gap = r - e.ri - e.rj;
    const Vec3 arm_i = (e.ri + 0.5 * gap) * n;
    const Vec3 arm_j = arm_i - r * n;
    const Vec3 v_rel = (e.vj + e.wj.cross(arm_j)) - (e.vi + e.wi.cross(arm_i));
    BondState st = e.st;
    const BondResult res = evaluate_parallel_bond(e.s, n, v_rel, e.wj - e.wi, dt, st, false);
    SCOPED_TRACE(c);
    const double f_scale = e.s.sigma_c * e.s.area();
    const double m_scale = f_scale * e.s.radius;
    const double tol = 1e-12;
    EXPECT_NEAR(b.nx[c], n[0], tol);
    EXPECT_NEAR(b.ny[c], n[1], tol);
    EXPECT_NEAR(b.nz[c], n[2], tol);
    EXPECT_NEAR(b.gap[c], gap, tol * r);
    EXPECT_NEAR(b.r[c], r, tol * r);
    EXPECT_NEAR(b.fn[c], st.fn, tol * f_scale);
    EXPECT_NEAR(b.fsx[c], st.fs[0], tol * f_scale);
    EXPECT_NEAR(b.fsy[c], st.fs[1], tol * f_scale);
    EXPECT_NEAR(b.fsz[c], st.fs[2], tol * f_scale);
    EXPECT_NEAR(b.mt[c], st.mt, tol * m_scale);
    EXPECT_NEAR(b.mbx[c], st.mb[0], tol * m_scale);
    EXPECT_NEAR(b.mby[c], st.mb[1], tol * m_scale);
    EXPECT_NEAR(b.mbz[c], st.mb[2], tol * m_scale);
    EXPECT_NEAR(b.fx[c], res.force[0], tol * f_scale);
    EXPECT_NEAR(b.fy[c], res.force[1], tol * f_scale);
    EXPECT_NEAR(b.fz[c], res.force[2], tol * f_scale);
    EXPECT_NEAR(b.mx[c], res.moment[0], tol * m_scale);
    EXPECT_NEAR(b.my[c], res.moment[1], tol * m_scale);
    EXPECT_NEAR(b.mz[c], res.moment[2], tol * m_scale);
    EXPECT_EQ(b.failure[c], static_cast<double>(res.failure));
    ++failures[static_cast<int>(res.failure)];
  }
  // The sample holds intact bonds and both kinds of failure.
  EXPECT_GT(failures[0], 10);
  EXPECT_GT(failures[1], 2);
  EXPECT_GT(failures[2], 2);
}

TEST(BondBatchTest, PaddingLanesStayHarmless) {
  BondBatch b;
  b.count = 0;
  b.pad();  // every lane a padding bond
  b.count = 1;
  evaluate_parallel_bond_batch(1e-5, b);
  // The padded lanes of the first block are finite and do not fail.
  for (std::size_t c = 1; c < 8 && c < BondBatch::capacity; ++c) {
    EXPECT_TRUE(std::isfinite(b.fx[c]));
    EXPECT_EQ(b.failure[c], 0.0);
  }
}

}  // namespace
}  // namespace ballast
