#include "engine/effects/catalog.hpp"

#include <utility>

namespace ballast::effects {
namespace {

std::vector<Effect> build_catalog() {
  std::vector<Effect> out;

  out.push_back(Effect{
      "hertz_mindlin",
      "Non-linear elastic contact: Hertz normal force F = 4/3 E* sqrt(R*) d^1.5 and the Mindlin no-slip "
      "tangential stiffness k_t = 8 G* sqrt(R* d), the tangential force kept as incremental history and "
      "shrunk with the contact radius on unloading (LAMMPS `tangential mindlin_rescale/force`; Thornton, "
      "Cummins & Cleary 2013, Powder Technol. 233). Damping from a restitution coefficient (LIGGGHTS "
      "`model hertz` form) or Tsuji et al. (1992). Verified against Chung & Ooi (2011) Tests 1-4. The "
      "contact stiffens with load, so the specimen modulus grows with confining stress (as p^1/3) and the "
      "contact duration falls with impact speed (v^-1/5).",
      {{"contacts.{contact}.model", "hertz_mindlin"}, {"contacts.{contact}.hertz_damping", "restitution"}},
      {{"contacts.{contact}.youngs_modulus", 1e8, 1e11, 0.0, "Pa", true, "Young's modulus of the grains"},
       {"contacts.{contact}.poisson", 0.0, 0.45, 0.0, "", false, "Poisson's ratio"},
       {"contacts.{contact}.restitution", 0.1, 1.0, 1.0, "", false, "coefficient of restitution"}},
      "Stiffness rises with strain and with confining stress where the linear model's is constant: the "
      "residual of modulus or of early stress-strain slope correlates with confining stress (low stress: "
      "model too stiff, high stress: too soft); the impact contact time depends on speed.",
      {"stiffening_with_strain", "correlates_with_confining_stress", "initial_modulus_mismatch",
       "correlates_with_impact_speed"},
      true});

  out.push_back(Effect{
      "rolling_resistance",
      "Rolling and twisting resistance in PFC's `rrlinear` form (Itasca PFC 5.0, Rolling Resistance Linear "
      "Model; Iwashita & Oda 1998, J. Eng. Mech. 124; Ai et al. 2011, Powder Technol. 206, type A): a "
      "rolling moment built incrementally from the relative rotation with stiffness k_r = k_s Rbar^2 and "
      "limited to mu_r Rbar F_n (Rbar = R1 R2 / (R1 + R2)); twisting about the normal in the same form "
      "with its own coefficient. It stands for the interlocking of angular grains that spheres lack: higher "
      "peak strength and dilatancy, stable slopes and piles.",
      {},
      {{"contacts.{contact}.rolling_friction", 0.0, 0.5, 0.0, "", false, "rolling friction mu_r"},
       {"contacts.{contact}.twisting_friction", 0.0, 0.5, 0.0, "", false, "twisting friction"}},
      "The model is too weak and too contractive: peak stress and friction angle under-predicted, at all "
      "confining stresses in proportion; too much settlement per cycle; angle of repose too low. The "
      "residual is a roughly constant fraction of the peak and grows after the elastic range.",
      {"strength_too_low", "dilatancy_too_low", "softening_after_peak", "grows_after_yield",
       "settlement_too_high"},
      true});

  out.push_back(Effect{
      "fouling",
      "Fines or fouling at contacts: a constant adhesive (pull-off) force F_a while two grains touch, which "
      "also raises the Coulomb limit to mu (F_n + F_a), and a friction coefficient lowered with a fouling "
      "index, mu_eff = mu (1 - loss FI), after the lubricating effect of clay fines in ballast (Indraratna, "
      "Ngo & Rujikiatkamjorn 2011, J. Geotech. Geoenviron. Eng. 137(3); Tennakoon et al. 2012, Geotech. "
      "Test. J. 35(4): strength falls with the void contaminant index). The adhesion part is the constant "
      "cohesion of Luding (2008)-type models without its rate terms.",
      {},
      {{"contacts.{contact}.fouling_index", 0.0, 1.0, 0.0, "", false, "fouling index FI"},
       {"contacts.{contact}.fouling_friction_loss", 0.0, 0.9, 0.0, "", false, "relative friction loss at FI = 1"},
       {"contacts.{contact}.adhesion", 0.0, 50.0, 0.0, "N", false, "adhesive force per contact"}},
      "Strength and stiffness lower than the clean model in proportion to the fouling of the specimen: the "
      "residual correlates with the fouling index (or void contaminant index) of the test; at low confining "
      "stress an apparent cohesion (strength intercept) appears.",
      {"lower_strength_with_fouling", "correlates_with_fouling_index", "apparent_cohesion",
       "settlement_too_low"},
      true});

  out.push_back(Effect{
      "bond_stress_corrosion",
      "Time-dependent bond damage: Potyondy's parallel-bond stress-corrosion model (Potyondy 2007, IJRMMS 44: "
      "677-691): a loaded bond's radius shrinks at dR/dt = -beta1 exp(beta2 sigma / sigma_c) while its "
      "tensile stress exceeds a threshold, so bonds fail after a time under load (static fatigue), and a "
      "specimen weakens with the number and duration of load cycles.",
      {},
      {{"bonds.{bond}.psc_rate", 1e-12, 1e-3, 0.0, "m/s", true, "beta1"},
       {"bonds.{bond}.psc_exponent", 0.0, 40.0, 0.0, "", false, "beta2"},
       {"bonds.{bond}.psc_threshold", 0.0, 1.0, 1.0, "", false, "sigma_threshold / sigma_c"}},
      "Damage that grows with time under load: permanent strain or breakage grows with log N (cycles) or "
      "log t, more at high stress ratio and at low frequency; creep at constant load; the base model "
      "reaches a steady state instead.",
      {"grows_with_log_cycles", "grows_with_time_under_load", "correlates_with_stress_ratio",
       "correlates_with_low_frequency"},
      true});

  out.push_back(Effect{
      "viscous_bond",
      "Rate-dependent parallel bond: normal and shear dashpots across the bond, as a fraction of critical "
      "damping of the bonded pair, c = 2 beta sqrt(m* kbar A) (a Kelvin-Voigt bond; the dashpots of PFC's "
      "linear contact model applied across the bond). Dissipation, and the forces transmitted at a given "
      "strain, then depend on the loading rate; the bond's strength is checked on its elastic forces.",
      {},
      {{"bonds.{bond}.damping_normal", 0.0, 0.9, 0.0, "", false, "fraction of critical damping"},
       {"bonds.{bond}.damping_shear", 0.0, 0.9, 0.0, "", false, "fraction of critical damping"}},
      "Residual that correlates with loading rate or frequency: hysteresis loops wider than the model's, "
      "modulus and strength rising with rate.",
      {"correlates_with_loading_rate", "correlates_with_frequency", "hysteresis_too_narrow"},
      true});

  out.push_back(Effect{
      "nonlinear_bond",
      "Elasto-plastic parallel bond for ductile materials such as the HDPE of geocells: the bond's axial "
      "force yields at yield_stress times the bond area and hardens with a post-yield tangent "
      "hardening_ratio times the elastic one (1D plasticity with linear kinematic hardening, Simo & Hughes "
      "1998), unloads elastically and keeps a plastic normal displacement (a permanent set); it still "
      "breaks when sigma reaches sigma_c. Shear, twist and bending stay elastic. Seed 002 (Sec. 6) names a "
      "user-defined non-linear parallel bond as the way to close the gap between simulated and laboratory "
      "calibration curves of the geocell.",
      {},
      {{"bonds.{bond}.yield_stress", 1e4, 1e8, 0.0, "Pa", true, "axial yield stress of the bond (0 = elastic)"},
       {"bonds.{bond}.hardening_ratio", 0.0, 0.95, 1.0, "", false,
        "post-yield / elastic tangent (0 = perfectly plastic, 1 = elastic)"}},
      "Softening before peak and a curved force-strain response where the linear bond is straight up to "
      "brittle failure, the same at every loading rate; permanent set after unloading.",
      {"softening_before_peak", "nonlinear_before_peak", "permanent_set", "grows_after_yield"},
      true});

  out.push_back(Effect{
      "crack_closure",
      "Crack-closure stiffening: open micro-cracks lower the bond's compressive stiffness to "
      "kbar (1 - d0 exp(-eps / eps_c)) at compressive bond strain eps (L = R1 + R2), the mean-field form "
      "of a fraction d0 of the stiffness held by cracks whose closure strains spread exponentially with mean "
      "eps_c (Walsh 1965, J. Geophys. Res. 70; the initial concave stress-strain curve of rock in "
      "compression). Non-linear elastic, the linear bond in tension. Seed 002 (UCS calibration, Fig. 7b): "
      "the laboratory curve of the ballast rock shows a slight strain hardening, attributed to closing "
      "micro-cracks, that the linear-bond simulation does not reproduce.",
      {},
      {{"bonds.{bond}.crack_density", 0.0, 0.9, 0.0, "", false, "d0, compressive stiffness fraction lost when open"},
       {"bonds.{bond}.closure_strain", 1e-5, 1e-2, 0.0, "", true, "eps_c, strain scale of closure"}},
      "Stiffness rising with strain at the start of compression (concave-up stress-strain curve) and a "
      "lower initial modulus, the tangent reaching the linear model's once the cracks are closed; nothing "
      "in tension; the residual is concentrated at small strain.",
      {"stiffening_with_strain", "initial_modulus_mismatch", "residual_at_small_strain"},
      true});
  return out;
}

}  // namespace

const std::vector<Effect>& catalog() {
  static const std::vector<Effect> all = build_catalog();
  return all;
}

std::vector<Effect> implemented_effects() {
  std::vector<Effect> out;
  for (const Effect& e : catalog())
    if (e.implemented) out.push_back(e);
  return out;
}

const Effect* find_effect(const std::string& name) {
  for (const Effect& e : catalog())
    if (e.name == name) return &e;
  return nullptr;
}

const std::vector<std::pair<std::string, std::string>>& signature_tags() {
  static const std::vector<std::pair<std::string, std::string>> tags = {
      {"stiffening_with_strain", "tangent stiffness of the data rises with strain faster than the model's"},
      {"initial_modulus_mismatch", "the residual of the initial slope is large while the peak fits"},
      {"residual_at_small_strain", "the residual is concentrated at the start of loading"},
      {"correlates_with_confining_stress", "the residual changes sign or size with confining stress"},
      {"correlates_with_impact_speed", "the residual depends on the impact or loading speed"},
      {"strength_too_low", "the model's peak is below the data at every condition"},
      {"dilatancy_too_low", "the model contracts where the specimen dilates"},
      {"softening_after_peak", "the data soften after the peak more or less than the model"},
      {"grows_after_yield", "the residual is small in the elastic range and grows beyond it"},
      {"settlement_too_high", "the model settles more than the data"},
      {"settlement_too_low", "the model settles less than the data"},
      {"lower_strength_with_fouling", "the data are weaker than the model as fouling rises"},
      {"correlates_with_fouling_index", "the residual correlates with the fouling condition"},
      {"apparent_cohesion", "the data have a strength intercept at zero confinement"},
      {"grows_with_log_cycles", "the residual grows linearly in log of the cycle count"},
      {"grows_with_time_under_load", "the residual grows with time at constant load (creep)"},
      {"correlates_with_stress_ratio", "the residual grows with the cyclic stress ratio"},
      {"correlates_with_low_frequency", "the residual is larger at lower loading frequency"},
      {"correlates_with_loading_rate", "the residual correlates with strain rate"},
      {"correlates_with_frequency", "the residual correlates with loading frequency"},
      {"hysteresis_too_narrow", "the data dissipate more per cycle than the model"},
      {"softening_before_peak", "the data curve over before the peak where the model is linear"},
      {"nonlinear_before_peak", "the data are non-linear before the peak"},
      {"permanent_set", "the data keep a strain after unloading that the model does not"},
  };
  return tags;
}

}  // namespace ballast::effects
