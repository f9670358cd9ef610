#pragma once
// The linear contact law evaluated for a batch of sphere-sphere contacts at once, in SIMD lanes.
//
// Why: one contact is a long chain of dependent square roots and divisions (the normal, the
// rotation of the shear spring, the Coulomb limit) and the core waits on it; evaluating eight
// contacts side by side in vector registers pays that latency once for all eight. The pair loop
// gathers touching pairs into a ContactBatch, this evaluates it, and the pair loop scatters the
// forces back in batch order (so the sums stay deterministic). Same law, same formulas as
// evaluate_linear_scalar(); the branches become lane selects.

#include "engine/contact/linear_contact.hpp"

#include <cstddef>
#include <cstdint>
#include <experimental/simd>

namespace ballast {

/// Touching pairs in structure-of-arrays form: inputs, then the results written by
/// evaluate_linear_batch(). Entries [count, capacity) are padding (kept harmless).
struct ContactBatch {
  static constexpr std::size_t capacity = 128;
  /// List entries of one sphere scanned at a time; the batch is flushed first when fewer than
  /// this many slots are free, so a scan can write every entry before compaction.
  static constexpr std::uint32_t chunk = 64;
  std::size_t count = 0;
  std::uint32_t i[capacity];  ///< owned sphere
  std::uint32_t j[capacity];  ///< partner
  std::uint32_t k[capacity];  ///< pair index in the neighbour list
  // Inputs: centre offset x_j - x_i, radii, velocities, summed contact inverse mass, shear.
  alignas(64) double dx[capacity], dy[capacity], dz[capacity];
  alignas(64) double ri[capacity], rj[capacity];
  alignas(64) double vix[capacity], viy[capacity], viz[capacity];
  alignas(64) double vjx[capacity], vjy[capacity], vjz[capacity];
  alignas(64) double wix[capacity], wiy[capacity], wiz[capacity];
  alignas(64) double wjx[capacity], wjy[capacity], wjz[capacity];
  alignas(64) double inv_mass_sum[capacity];
  alignas(64) double sx[capacity], sy[capacity], sz[capacity];  ///< shear history in and out
  alignas(64) double kn[capacity], ks[capacity], mu[capacity];  ///< the pair's law
  // Results: force on j, n x force, lever arms, normal force, dissipation.
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double nfx[capacity], nfy[capacity], nfz[capacity];
  alignas(64) double arm_i[capacity], arm_j[capacity];
  alignas(64) double fn[capacity], slip[capacity], dash[capacity];

  /// Makes the padding lanes a harmless touching pair (unit offset, unit radii, at rest).
  void pad() {
    for (std::size_t c = count; c < capacity; ++c) {
      dx[c] = 1.0;
      dy[c] = dz[c] = 0.0;
      ri[c] = rj[c] = 1.0;
      vix[c] = viy[c] = viz[c] = vjx[c] = vjy[c] = vjz[c] = 0.0;
      wix[c] = wiy[c] = wiz[c] = wjx[c] = wjy[c] = wjz[c] = 0.0;
      inv_mass_sum[c] = 1.0;
      sx[c] = sy[c] = sz[c] = 0.0;
      kn[c] = ks[c] = 1.0;
      mu[c] = 0.0;
    }
  }
};

// libstdc++'s simd sqrt passes an unset merge operand to a masked intrinsic; GCC then warns
// from inside its own headers about a value that the full mask never reads.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace batch_detail {
namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;

inline Lanes load(const double* p) { return Lanes(p, stdx::vector_aligned); }
inline void store(const Lanes& v, double* p) { v.copy_to(p, stdx::vector_aligned); }
inline Lanes select(const Lanes::mask_type& m, const Lanes& a, const Lanes& b) {
  Lanes out = b;
  stdx::where(m, out) = a;
  return out;
}
/// critical_part() in lanes: beta * 2 sqrt(m k), skipped when beta is zero.
inline Lanes critical_lanes(double beta, const Lanes& m, const Lanes& k) {
  if (!(beta > 0.0)) return Lanes(0.0);
  return 2.0 * beta * stdx::sqrt(m * k);
}
}  // namespace batch_detail

/// Evaluates the linear law for every entry of `b` over the step `dt`: each entry's kn, ks and mu,
/// and the dashpot settings of `law` (the same for all entries).
inline void evaluate_linear_batch(const LinearContactLaw& law, double dt, ContactBatch& b) {
  using namespace batch_detail;
  for (std::size_t c = 0; c < b.count; c += Lanes::size()) {
    const Lanes kn = load(b.kn + c), ks = load(b.ks + c);
    const Lanes dx = load(b.dx + c), dy = load(b.dy + c), dz = load(b.dz + c);
    const Lanes ri = load(b.ri + c), rj = load(b.rj + c);
    const Lanes r = stdx::sqrt(dx * dx + dy * dy + dz * dz);
    const Lanes inv_r = 1.0 / r;
    const Lanes nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
    const Lanes overlap = (ri + rj) - r;
    const Lanes arm_i = ri - 0.5 * overlap;
    const Lanes arm_j = rj - 0.5 * overlap;
    // Velocity of j relative to i at the contact point: v_j - w_j x (arm_j n) - v_i - w_i x (arm_i n).
    const Lanes wix = load(b.wix + c), wiy = load(b.wiy + c), wiz = load(b.wiz + c);
    const Lanes wjx = load(b.wjx + c), wjy = load(b.wjy + c), wjz = load(b.wjz + c);
    const Lanes vx = load(b.vjx + c) - arm_j * (wjy * nz - wjz * ny) - load(b.vix + c) - arm_i * (wiy * nz - wiz * ny);
    const Lanes vy = load(b.vjy + c) - arm_j * (wjz * nx - wjx * nz) - load(b.viy + c) - arm_i * (wiz * nx - wix * nz);
    const Lanes vz = load(b.vjz + c) - arm_j * (wjx * ny - wjy * nx) - load(b.viz + c) - arm_i * (wix * ny - wiy * nx);
    const Lanes m_eff = 1.0 / load(b.inv_mass_sum + c);

    const Lanes vn = vx * nx + vy * ny + vz * nz;
    const Lanes vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;

    // Normal: spring plus dashpot.
    const Lanes fn_spring = kn * overlap;
    const Lanes cn = critical_lanes(law.beta_n, m_eff, kn) + m_eff * law.gamma_n;
    Lanes fn_dash = -cn * vn;
    if (law.no_tension) stdx::where(fn_spring + fn_dash < 0.0, fn_dash) = -fn_spring;
    const Lanes fn = fn_spring + fn_dash;

    // Shear: rotate the spring into the new plane keeping its magnitude, increment, slip.
    Lanes sx = load(b.sx + c), sy = load(b.sy + c), sz = load(b.sz + c);
    const Lanes old_mag2 = sx * sx + sy * sy + sz * sz;
    const Lanes sn = sx * nx + sy * ny + sz * nz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const Lanes new_mag2 = sx * sx + sy * sy + sz * sz;
    const auto rescale = (old_mag2 > 0.0) && (new_mag2 > 0.0);
    const Lanes keep = select(rescale, stdx::sqrt(old_mag2 / select(rescale, new_mag2, Lanes(1.0))), Lanes(1.0));
    sx *= keep;
    sy *= keep;
    sz *= keep;
    const Lanes ox = sx, oy = sy, oz = sz;
    const Lanes ks_dt = ks * dt;
    sx -= ks_dt * vtx;
    sy -= ks_dt * vty;
    sz -= ks_dt * vtz;
    const Lanes limit = load(b.mu + c) * stdx::max(fn_spring, Lanes(0.0));
    const Lanes mag2 = sx * sx + sy * sy + sz * sz;
    const auto sliding = mag2 > limit * limit;
    const Lanes slide_scale = select(mag2 > 0.0, limit / stdx::sqrt(select(mag2 > 0.0, mag2, Lanes(1.0))), Lanes(0.0));
    const Lanes scale = select(sliding, slide_scale, Lanes(1.0));
    sx *= scale;
    sy *= scale;
    sz *= scale;
    // Work of the relative motion not stored in the spring went into slip.
    const Lanes work = -0.5 * ((ox + sx) * vtx + (oy + sy) * vty + (oz + sz) * vtz) * dt;
    const Lanes stored = ((sx * sx + sy * sy + sz * sz) - (ox * ox + oy * oy + oz * oz)) / (2.0 * ks);
    const Lanes slip = select(sliding, stdx::max(work - stored, Lanes(0.0)), Lanes(0.0));
    // The shear dashpot acts only while sticking.
    const Lanes cs = select(sliding, Lanes(0.0), critical_lanes(law.beta_s, m_eff, ks) + m_eff * law.gamma_s);
    const Lanes ddx = -cs * vtx, ddy = -cs * vty, ddz = -cs * vtz;

    const Lanes fx = fn * nx + sx + ddx, fy = fn * ny + sy + ddy, fz = fn * nz + sz + ddz;
    store(sx, b.sx + c);
    store(sy, b.sy + c);
    store(sz, b.sz + c);
    store(fx, b.fx + c);
    store(fy, b.fy + c);
    store(fz, b.fz + c);
    store(ny * fz - nz * fy, b.nfx + c);
    store(nz * fx - nx * fz, b.nfy + c);
    store(nx * fy - ny * fx, b.nfz + c);
    store(arm_i, b.arm_i + c);
    store(arm_j, b.arm_j + c);
    store(fn, b.fn + c);
    store(slip, b.slip + c);
    store(-(fn_dash * vn + (ddx * vtx + ddy * vty + ddz * vtz)) * dt, b.dash + c);
  }
}

#pragma GCC diagnostic pop

}  // namespace ballast
