#pragma once
// The linear parallel bond evaluated for a batch of bonds at once, in SIMD lanes.
//
// Why: one bond update is a chain of a square root and divisions (the bond axis), then two
// rotations of its shear force and bending moment into the new contact plane and the strength
// check; the core waits on that chain bond after bond. Side by side in vector lanes the chains
// overlap. compute_bonds gathers the acting bonds into a BondBatch in bond order, this evaluates
// it, and the loop scatters the forces back in the same order, so every sphere's sums are added
// as in the scalar loop. Same formulas as evaluate_parallel_bond() and parallel_bond_failure()
// (engine/bond/parallel_bond.hpp); the branches become lane selects.

#include "engine/bond/parallel_bond.hpp"
#include "engine/system/contact_batch.hpp"

#include <cstddef>
#include <cstdint>

namespace ballast {

/// Acting bonds in structure-of-arrays form: inputs, the state (read and written back), then the
/// results. Entries [count, capacity) are padding (kept harmless).
struct BondBatch {
  static constexpr std::size_t capacity = 64;
  std::size_t count = 0;
  std::uint32_t k[capacity];  ///< bond index
  // Inputs: centre offset x_j - x_i (minimum image), radii, velocities.
  alignas(64) double dx[capacity], dy[capacity], dz[capacity];
  alignas(64) double ri[capacity], rj[capacity];
  alignas(64) double vix[capacity], viy[capacity], viz[capacity];
  alignas(64) double vjx[capacity], vjy[capacity], vjz[capacity];
  alignas(64) double wix[capacity], wiy[capacity], wiz[capacity];
  alignas(64) double wjx[capacity], wjy[capacity], wjz[capacity];
  // The section (BondSection): its constants are computed in the lanes.
  alignas(64) double radius[capacity], kn[capacity], ks[capacity];
  alignas(64) double sigma_c[capacity], cohesion[capacity], tan_phi[capacity], beta[capacity];
  // State in and out (BondState).
  alignas(64) double fn[capacity], fsx[capacity], fsy[capacity], fsz[capacity];
  alignas(64) double mt[capacity], mbx[capacity], mby[capacity], mbz[capacity];
  // Results: the axis n, centre distance and surface gap; force and moment on j; the failure
  // (0 none, 1 tension, 2 shear: BondFailure's values).
  alignas(64) double nx[capacity], ny[capacity], nz[capacity], r[capacity], gap[capacity];
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double mx[capacity], my[capacity], mz[capacity];
  alignas(64) double failure[capacity];

  /// Makes the padding lanes a harmless bond (unit offset, unit radii, at rest, unit section, no
  /// moment terms in the strength).
  void pad() {
    for (std::size_t c = count; c < capacity; ++c) {
      dx[c] = 1.0;
      dy[c] = dz[c] = 0.0;
      ri[c] = rj[c] = 0.5;
      vix[c] = viy[c] = viz[c] = vjx[c] = vjy[c] = vjz[c] = 0.0;
      wix[c] = wiy[c] = wiz[c] = wjx[c] = wjy[c] = wjz[c] = 0.0;
      radius[c] = kn[c] = ks[c] = sigma_c[c] = cohesion[c] = 1.0;
      tan_phi[c] = beta[c] = 0.0;
      fn[c] = fsx[c] = fsy[c] = fsz[c] = mt[c] = mbx[c] = mby[c] = mbz[c] = 0.0;
    }
  }
};

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace batch_detail {
/// rotate_into_plane() in lanes: v loses its component along n and keeps its magnitude, by the
/// series for the tiny turns of one step and by the square root otherwise.
inline void rotate_lanes(Lanes& x, Lanes& y, Lanes& z, const Lanes& nx, const Lanes& ny, const Lanes& nz) {
  const Lanes old2 = x * x + y * y + z * z;
  const auto nonzero = old2 != 0.0;
  const Lanes along = x * nx + y * ny + z * nz;
  Lanes px = x - along * nx, py = y - along * ny, pz = z - along * nz;
  const Lanes q = along * along / select(nonzero, old2, Lanes(1.0));
  const auto small = q < 1e-5;
  const Lanes series = 1.0 + q * (0.5 + q * (0.375 + q * 0.3125));
  const Lanes new2 = px * px + py * py + pz * pz;
  const auto rescale = new2 > 0.0;
  const Lanes root = select(rescale, stdx::sqrt(old2 / select(rescale, new2, Lanes(1.0))), Lanes(1.0));
  const Lanes scale = select(small, series, root);
  px *= scale;
  py *= scale;
  pz *= scale;
  // A zero vector stays as it was (the scalar version returns before touching it).
  x = select(nonzero, px, x);
  y = select(nonzero, py, y);
  z = select(nonzero, pz, z);
}
}  // namespace batch_detail

/// Advances every entry of `b` by one step `dt` as evaluate_parallel_bond() does (the linear
/// normal increment), and checks its strength as parallel_bond_failure() does.
inline void evaluate_parallel_bond_batch(double dt, BondBatch& b) {
  using namespace batch_detail;
  for (std::size_t c = 0; c < b.count; c += Lanes::size()) {
    const Lanes dx = load(b.dx + c), dy = load(b.dy + c), dz = load(b.dz + c);
    const Lanes r = stdx::sqrt(dx * dx + dy * dy + dz * dz);
    const Lanes nx = dx / r, ny = dy / r, nz = dz / r;
    const Lanes ri = load(b.ri + c);
    const Lanes gap = r - ri - load(b.rj + c);
    // Lever arms from each centre to the bond's centre: arm_i = (ri + gap / 2) n, arm_j = arm_i - r n.
    const Lanes arm = ri + 0.5 * gap;
    const Lanes aix = arm * nx, aiy = arm * ny, aiz = arm * nz;
    const Lanes ajx = aix - r * nx, ajy = aiy - r * ny, ajz = aiz - r * nz;
    const Lanes wix = load(b.wix + c), wiy = load(b.wiy + c), wiz = load(b.wiz + c);
    const Lanes wjx = load(b.wjx + c), wjy = load(b.wjy + c), wjz = load(b.wjz + c);
    // v_rel = (v_j + w_j x arm_j) - (v_i + w_i x arm_i); w_rel = w_j - w_i.
    const Lanes vx = (load(b.vjx + c) + (wjy * ajz - wjz * ajy)) - (load(b.vix + c) + (wiy * aiz - wiz * aiy));
    const Lanes vy = (load(b.vjy + c) + (wjz * ajx - wjx * ajz)) - (load(b.viy + c) + (wiz * aix - wix * aiz));
    const Lanes vz = (load(b.vjz + c) + (wjx * ajy - wjy * ajx)) - (load(b.viz + c) + (wix * aiy - wiy * aix));
    const Lanes qx = wjx - wix, qy = wjy - wiy, qz = wjz - wiz;

    Lanes fsx = load(b.fsx + c), fsy = load(b.fsy + c), fsz = load(b.fsz + c);
    Lanes mbx = load(b.mbx + c), mby = load(b.mby + c), mbz = load(b.mbz + c);
    rotate_lanes(fsx, fsy, fsz, nx, ny, nz);
    rotate_lanes(mbx, mby, mbz, nx, ny, nz);

    const Lanes vn = vx * nx + vy * ny + vz * nz;
    const Lanes vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;
    const Lanes wn = qx * nx + qy * ny + qz * nz;
    const Lanes wbx = qx - wn * nx, wby = qy - wn * ny, wbz = qz - wn * nz;

    // The section's constants, in BondSection's expressions operation for operation.
    const Lanes rbar = load(b.radius + c), kn = load(b.kn + c), ks = load(b.ks + c);
    const Lanes area = pi * rbar * rbar;
    const Lanes inertia = (0.25 * pi) * rbar * rbar * rbar * rbar;
    const Lanes polar = (0.5 * pi) * rbar * rbar * rbar * rbar;

    const Lanes fn = load(b.fn + c) + (kn * area) * vn * dt;  // separating (vn > 0) builds tension
    const Lanes ks_dt = (ks * area) * dt;
    fsx -= ks_dt * vtx;
    fsy -= ks_dt * vty;
    fsz -= ks_dt * vtz;
    const Lanes mt = load(b.mt + c) - (ks * polar) * wn * dt;
    const Lanes kb_dt = (kn * inertia) * dt;
    mbx -= kb_dt * wbx;
    mby -= kb_dt * wby;
    mbz -= kb_dt * wbz;

    // Strength, tension before shear, without square roots (parallel_bond_failure).
    const Lanes inv_area = 1.0 / area, beta = load(b.beta + c);
    const Lanes normal_stress = fn * inv_area;
    const Lanes tension_room = load(b.sigma_c + c) - normal_stress;
    const Lanes bending = beta * (rbar / inertia);
    const Lanes mb2 = mbx * mbx + mby * mby + mbz * mbz;
    const auto tension = (tension_room <= 0.0) || (bending * bending * mb2 >= tension_room * tension_room);
    const Lanes shear_room =
        load(b.cohesion + c) - normal_stress * load(b.tan_phi + c) - beta * stdx::abs(mt) * (rbar / polar);
    const Lanes fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const auto shear = (shear_room <= 0.0) || (fs2 * (inv_area * inv_area) >= shear_room * shear_room);

    store(fn, b.fn + c);
    store(fsx, b.fsx + c);
    store(fsy, b.fsy + c);
    store(fsz, b.fsz + c);
    store(mt, b.mt + c);
    store(mbx, b.mbx + c);
    store(mby, b.mby + c);
    store(mbz, b.mbz + c);
    store(nx, b.nx + c);
    store(ny, b.ny + c);
    store(nz, b.nz + c);
    store(r, b.r + c);
    store(gap, b.gap + c);
    store(-fn * nx + fsx, b.fx + c);
    store(-fn * ny + fsy, b.fy + c);
    store(-fn * nz + fsz, b.fz + c);
    store(mt * nx + mbx, b.mx + c);
    store(mt * ny + mby, b.my + c);
    store(mt * nz + mbz, b.mz + c);
    store(select(tension, Lanes(1.0), select(shear, Lanes(2.0), Lanes(0.0))), b.failure + c);
  }
}

#pragma GCC diagnostic pop

}  // namespace ballast
