#pragma once
// Extensions of the base (linear) contact law, all off by default: the Hertz-Mindlin normal and
// tangential model, rolling and twisting resistance, and a constant adhesive force with fouled
// friction. The catalogue in engine/effects/ describes each one and its residual signature.
//
// A law with any extension switched on is evaluated by evaluate_contact_effects()
// (effect_contact.hpp) in a scalar pair loop; the plain linear law keeps its SIMD path.

#include <cmath>

namespace ballast {

/// Normal and tangential model of a contact.
enum class ContactModel : unsigned char { linear = 0, hertz_mindlin = 1 };

/// Normal damping of the Hertz-Mindlin model.
enum class HertzDamping : unsigned char {
  none = 0,
  /// Tsuji et al. (1992) as LAMMPS `damping tsuji`: eta_n = alpha(e) sqrt(m* F_e / delta).
  tsuji = 1,
  /// Coefficient-of-restitution form of LIGGGHTS `model hertz`:
  /// eta = 2 sqrt(5/6) beta sqrt(S m*), S_n = 2 E* a, S_t = 8 G* a, beta = -ln e / sqrt(ln^2 e + pi^2).
  restitution = 2,
};

/// Hertz-Mindlin parameters of one material pair (effective moduli resolved at set-up).
struct HertzMindlinParams {
  double e_star = 0.0;  ///< effective Young's modulus E*, Pa: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2
  double g_star = 0.0;  ///< effective shear modulus G*, Pa: 1/G* = 2(2-nu1)(1+nu1)/E1 + ...
  HertzDamping damping = HertzDamping::none;
  double restitution = 1.0;   ///< target coefficient of restitution e
  double damping_factor = 0.0;  ///< alpha(e) (tsuji) or 2 sqrt(5/6) |beta(e)| (restitution)
  /// Overlap / R* at which normal_stiffness() quotes the tangent stiffness (time-step estimates).
  double reference_overlap = 0.01;
  friend bool operator==(const HertzMindlinParams&, const HertzMindlinParams&) = default;
};

/// Tsuji's alpha(e), the polynomial fit used by LAMMPS `damping tsuji` (gran_sub_mod_damping.cpp).
inline double tsuji_alpha(double e) {
  const double e2 = e * e, e3 = e2 * e, e4 = e3 * e, e5 = e4 * e, e6 = e5 * e;
  return 1.2728 - 4.2783 * e + 11.087 * e2 - 22.348 * e3 + 27.467 * e4 - 18.022 * e5 + 4.8218 * e6;
}

/// 2 sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2) of the LIGGGHTS restitution form.
inline double restitution_damping_factor(double e) {
  if (!(e < 1.0)) return 0.0;
  const double l = std::log(e);
  return 2.0 * std::sqrt(5.0 / 6.0) * (-l) / std::sqrt(l * l + 3.14159265358979323846 * 3.14159265358979323846);
}

/// Rolling and twisting resistance in PFC's `rrlinear` form (Itasca PFC 5.0 "Rolling Resistance
/// Linear Model"; Iwashita & Oda 1998): k_r = k_s Rbar^2, |M_r| <= mu_r Rbar F_n, the moment
/// built incrementally from the relative rotation. Twisting uses the same form about the normal.
struct RollingParams {
  double mu_roll = 0.0;   ///< rolling friction coefficient mu_r (0 = off)
  double mu_twist = 0.0;  ///< twisting friction coefficient (0 = off)
  friend bool operator==(const RollingParams&, const RollingParams&) = default;
};

/// Fines/fouling at contacts: a constant adhesive (pull-off) force while the spheres touch, and
/// a friction coefficient reduced with a fouling index: mu_eff = mu (1 - friction_loss FI).
struct FoulingParams {
  double adhesion = 0.0;       ///< adhesive force F_a, N (0 = off)
  double fouling_index = 0.0;  ///< FI, dimensionless, in [0, 1]
  double friction_loss = 0.0;  ///< relative friction loss at FI = 1, in [0, 1]
  friend bool operator==(const FoulingParams&, const FoulingParams&) = default;
};

/// Every extension of one contact law.
struct ContactEffects {
  ContactModel model = ContactModel::linear;
  HertzMindlinParams hertz;
  RollingParams rolling;
  FoulingParams fouling;

  friend bool operator==(const ContactEffects&, const ContactEffects&) = default;

  /// Extra history doubles per contact when any effect is on: rolling moment (3), twisting
  /// moment (1), previous contact radius of the Mindlin rescale (1).
  static constexpr int history_size = 5;
  static constexpr int slot_roll = 0;
  static constexpr int slot_twist = 3;
  static constexpr int slot_radius = 4;

  [[nodiscard]] bool any() const {
    return model != ContactModel::linear || rolling.mu_roll > 0.0 || rolling.mu_twist > 0.0 ||
           fouling.adhesion > 0.0 || (fouling.fouling_index > 0.0 && fouling.friction_loss > 0.0);
  }
  /// The friction coefficient after fouling.
  [[nodiscard]] double friction(double mu) const {
    return mu * (1.0 - fouling.friction_loss * fouling.fouling_index);
  }
};

}  // namespace ballast
