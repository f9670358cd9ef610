#pragma once
// One contact evaluated with its extensions (contact_effects.hpp): the normal and tangential
// model (linear or Hertz-Mindlin), then fouling (adhesion, reduced friction), then rolling and
// twisting resistance. Conventions as in linear_contact.hpp: n points from i to j, forces and
// moments are those on j (i gets minus), overlap positive in contact.
//
// History: `shear` is the tangential elastic force (3 doubles, as the linear law); `extra` holds
// ContactEffects::history_size doubles (rolling moment, twisting moment, previous contact radius).

#include "engine/contact/linear_contact.hpp"

#include <algorithm>
#include <cmath>

namespace ballast {

/// Geometry and relative motion of one contact.
struct EffectContactInput {
  Scalar3 n;             ///< unit normal from i to j
  double overlap = 0.0;  ///< m
  Scalar3 v_rel;         ///< velocity of j relative to i at the contact point, m/s
  Scalar3 w_rel;         ///< angular velocity of j minus that of i, rad/s
  double m_eff = 0.0;    ///< kg
  double r_eff = 0.0;    ///< R* = Rbar = ri rj / (ri + rj), or ri against a wall, m
  double kn = 0.0;       ///< linear model: normal stiffness, N/m
  double ks = 0.0;       ///< linear model: shear stiffness, N/m
};

/// What one evaluation produces.
struct EffectContactResult {
  Scalar3 force;           ///< force on j, N
  Scalar3 moment;          ///< moment on j besides the force's lever arm (rolling, twisting), N m
  double normal_force = 0.0;  ///< N (compression positive, adhesion included)
  double normal_stiffness = 0.0;  ///< tangent normal stiffness, N/m
  double slip_energy = 0.0;       ///< J, Coulomb, rolling and twisting slip
  double dashpot_energy = 0.0;    ///< J
};

namespace effect_detail {

inline double dot(const Scalar3& a, const Scalar3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Removes the component of v along n and restores |v| (the contact plane rotated).
inline void rotate_into_plane(double* v, const Scalar3& n) {
  const double old2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (old2 == 0.0) return;
  const double vn = v[0] * n.x + v[1] * n.y + v[2] * n.z;
  v[0] -= vn * n.x;
  v[1] -= vn * n.y;
  v[2] -= vn * n.z;
  const double new2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (new2 > 0.0) {
    const double keep = std::sqrt(old2 / new2);
    v[0] *= keep;
    v[1] *= keep;
    v[2] *= keep;
  }
}

/// Increments the elastic vector `s` by -k * rate * dt, limits |s| to `limit`; returns the work
/// not stored in the spring (slip), J, and sets `slid` if the limit acted. `k` must be positive.
inline double spring_with_limit(double* s, double k, const double* rate, double dt, double limit, bool& slid) {
  const double o[3] = {s[0], s[1], s[2]};
  for (int c = 0; c < 3; ++c) s[c] -= k * rate[c] * dt;
  const double mag2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
  slid = mag2 > limit * limit;
  if (!slid) return 0.0;
  const double scale = mag2 > 0.0 ? limit / std::sqrt(mag2) : 0.0;
  for (int c = 0; c < 3; ++c) s[c] *= scale;
  const double work = -0.5 * ((o[0] + s[0]) * rate[0] + (o[1] + s[1]) * rate[1] + (o[2] + s[2]) * rate[2]) * dt;
  const double stored = ((s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) - (o[0] * o[0] + o[1] * o[1] + o[2] * o[2])) / (2.0 * k);
  return std::max(work - stored, 0.0);
}

}  // namespace effect_detail

/// Evaluates `law` with its effects over the step `dt` (0 = no history increment).
inline EffectContactResult evaluate_contact_effects(const LinearContactLaw& law, const EffectContactInput& in,
                                                    double dt, double* shear, double* extra) {
  using namespace effect_detail;
  const ContactEffects& fx = law.effects;
  EffectContactResult out{};
  const Scalar3& n = in.n;
  const double vn = dot(in.v_rel, n);
  const double vt[3] = {in.v_rel.x - vn * n.x, in.v_rel.y - vn * n.y, in.v_rel.z - vn * n.z};
  const double m = in.m_eff;

  // Normal elastic force, tangent stiffnesses and dashpot coefficients of the model.
  double fn_elastic = 0.0, kn_tan = 0.0, kt = 0.0, cn = 0.0, ct = 0.0;
  if (fx.model == ContactModel::hertz_mindlin) {
    // Hertz (1882): F = 4/3 E* sqrt(R*) delta^1.5 = 4/3 E* a delta, a = sqrt(R* delta);
    // Mindlin (1949) no-slip tangential stiffness 8 G* a.
    const HertzMindlinParams& h = fx.hertz;
    const double a = std::sqrt(in.r_eff * std::max(in.overlap, 0.0));
    fn_elastic = 4.0 / 3.0 * h.e_star * a * in.overlap;
    kn_tan = 2.0 * h.e_star * a;
    kt = 8.0 * h.g_star * a;
    if (h.damping == HertzDamping::tsuji) {
      // LAMMPS damping tsuji: eta_n = alpha sqrt(m* F_e / delta) = alpha sqrt(m* 4/3 E* a);
      // the tangential dashpot takes the same coefficient (LAMMPS x_gamma,t = 1).
      cn = h.damping_factor * std::sqrt(m * 4.0 / 3.0 * h.e_star * a);
      ct = cn;
    } else if (h.damping == HertzDamping::restitution) {
      cn = h.damping_factor * std::sqrt(kn_tan * m);
      ct = h.damping_factor * std::sqrt(kt * m);
    }
    // LAMMPS mindlin_rescale/force: the elastic tangential force shrinks with the contact radius
    // while the contact unloads (Thornton et al. 2013, eq. 18b).
    const double a_prev = extra[ContactEffects::slot_radius];
    rotate_into_plane(shear, n);
    if (a < a_prev && a_prev > 0.0) {
      const double keep = a / a_prev;
      for (int c = 0; c < 3; ++c) shear[c] *= keep;
    }
    extra[ContactEffects::slot_radius] = a;
  } else {
    fn_elastic = in.kn * in.overlap;
    kn_tan = in.kn;
    kt = in.ks;
    cn = critical_part(law.beta_n, m, in.kn) + m * law.gamma_n;
    ct = critical_part(law.beta_s, m, in.ks) + m * law.gamma_s;
    rotate_into_plane(shear, n);
  }
  out.normal_stiffness = kn_tan;

  double fn_dash = -cn * vn;
  if (law.no_tension && fn_elastic + fn_dash < 0.0) fn_dash = -fn_elastic;
  // Adhesion pulls the spheres together while they touch; the Coulomb limit takes the elastic
  // (repulsive) part, which adhesion raises at a given load (the fouled contact holds more).
  const double fn = fn_elastic + fn_dash - fx.fouling.adhesion;

  // Tangential: incremental elastic force with the Coulomb limit (fouling lowers mu).
  const double limit = fx.friction(law.mu) * std::max(fn_elastic, 0.0);
  bool sliding = false;
  if (kt > 0.0) {
    out.slip_energy += spring_with_limit(shear, kt, vt, dt, limit, sliding);
  } else {
    shear[0] = shear[1] = shear[2] = 0.0;
  }
  const double cs = sliding ? 0.0 : ct;  // PFC: no shear dashpot while sliding
  const double d[3] = {-cs * vt[0], -cs * vt[1], -cs * vt[2]};
  out.force = Scalar3{fn * n.x + shear[0] + d[0], fn * n.y + shear[1] + d[1], fn * n.z + shear[2] + d[2]};
  out.normal_force = fn;
  out.dashpot_energy = -(fn_dash * vn + (d[0] * vt[0] + d[1] * vt[1] + d[2] * vt[2])) * dt;

  // Rolling and twisting resistance (PFC rrlinear): k_r = k_s Rbar^2, |M| <= mu Rbar F_n.
  out.moment = Scalar3{0.0, 0.0, 0.0};
  const RollingParams& rr = fx.rolling;
  if ((rr.mu_roll > 0.0 || rr.mu_twist > 0.0) && kt > 0.0) {
    const double kr = kt * in.r_eff * in.r_eff;
    const double fn_limit = std::max(fn_elastic, 0.0) * in.r_eff;
    const double wn = dot(in.w_rel, n);
    const double wb[3] = {in.w_rel.x - wn * n.x, in.w_rel.y - wn * n.y, in.w_rel.z - wn * n.z};
    double* mr = extra + ContactEffects::slot_roll;
    if (rr.mu_roll > 0.0) {
      rotate_into_plane(mr, n);
      bool rolled = false;
      out.slip_energy += spring_with_limit(mr, kr, wb, dt, rr.mu_roll * fn_limit, rolled);
    }
    double& mt = extra[ContactEffects::slot_twist];
    if (rr.mu_twist > 0.0) {
      const double old = mt;
      mt -= kr * wn * dt;
      const double tlim = rr.mu_twist * fn_limit;
      if (std::abs(mt) > tlim) {
        mt = std::copysign(tlim, mt);
        const double work = -0.5 * (old + mt) * wn * dt;
        out.slip_energy += std::max(work - (mt * mt - old * old) / (2.0 * kr), 0.0);
      }
    }
    out.moment = Scalar3{mr[0] + mt * n.x, mr[1] + mt * n.y, mr[2] + mt * n.z};
  }
  return out;
}

}  // namespace ballast
