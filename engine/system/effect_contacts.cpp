// The sphere-sphere pair loop for contact laws with effects (engine/contact/effect_contact.hpp).
// Taken only when some law of the table has an effect on, so the base model keeps its batched
// SIMD loop (system.cpp) untouched.
#include "engine/system/system.hpp"

#include <limits>

namespace ballast {

void System::effect_contacts(double dt) {
  Particles& p = particles;
  const double* inv_m = contact_inv_mass_.data();
  const auto ew = static_cast<std::size_t>(effect_width_);
  refresh_history_flags();
  std::uint32_t* touching = touching_.data();
  double slip = 0.0;
  double dash = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const std::uint32_t count = touching_partners(i, touching);
    for (std::uint32_t c = 0; c < count; ++c) {
      const std::uint32_t k = touching[c];
      const std::size_t j = neighbors_.partner[k];
      const LinearContactLaw* law = laws.contact(p.material[i], p.material[j]);
      if (law == nullptr) continue;
      // As in the plain pair loop: spheres of one cluster do not touch each other.
      if (!law->acts_between(p.body[i], p.body[j])) continue;
      const double ri = p.radius[i];
      const double rj = p.radius[j];
      const Vec3 d = p.x[j] - p.x[i];
      const double r = d.norm();
      const Vec3 nrm = d / r;
      const double overlap = ri + rj - r;
      const double arm_i = ri - 0.5 * overlap;
      const double arm_j = rj - 0.5 * overlap;
      // Velocity of j relative to i at the contact point (as the linear loops).
      const Vec3 v_rel = p.v[j] - arm_j * p.w[j].cross(nrm) - p.v[i] - arm_i * p.w[i].cross(nrm);
      const Vec3 w_rel = p.w[j] - p.w[i];
      const EffectContactInput in{Scalar3{nrm[0], nrm[1], nrm[2]},
                                  overlap,
                                  Scalar3{v_rel[0], v_rel[1], v_rel[2]},
                                  Scalar3{w_rel[0], w_rel[1], w_rel[2]},
                                  effective_mass(inv_m[i] + inv_m[j], i, j),
                                  ri * rj / (ri + rj),
                                  law->normal_stiffness(ri, rj),
                                  law->shear_stiffness(ri, rj)};
      const EffectContactResult res =
          evaluate_contact_effects(*law, in, dt, pair_shear_[k].data(), pair_extra_.data() + k * ew);
      // A touching pair always carries history (the flag lets a separation clear it).
      pair_fn_[k] = res.normal_force != 0.0 ? res.normal_force : std::numeric_limits<double>::min();
      has_history_[k] = 1;
      const Vec3 f(res.force.x, res.force.y, res.force.z);
      const Vec3 m(res.moment.x, res.moment.y, res.moment.z);
      const Vec3 nxf = nrm.cross(f);
      p.f[j] += f;
      p.f[i] -= f;
      p.t[i] -= arm_i * nxf + m;
      p.t[j] += m - arm_j * nxf;
      slip += res.slip_energy;
      dash += res.dashpot_energy;
    }
  }
  energy.slip += slip;
  energy.dashpot += dash;
}

}  // namespace ballast
