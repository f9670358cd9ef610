#pragma once
// Which missing effect explains a structured residual? Each candidate effect's signature is its
// sensitivity: how the simulated curves move when the effect is switched on a little, at the
// calibrated point. The residual is projected on that signature after removing what the declared
// parameters can already absorb (a score test); the candidates are ranked by the chi-square they
// would remove, penalised by their parameter count (BIC).

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace ballast {

/// One candidate effect's signature at the calibrated point.
struct EffectSignature {
  std::string name;
  /// Columns: d(simulated / sigma) / d(parameter step) for each effect parameter, one row per
  /// data point (same rows as the residual).
  Eigen::MatrixXd sensitivity;
  /// For each parameter: true when only positive steps are physical (an effect switched on from
  /// its 'off' bound, e.g. a rolling friction rising from 0).
  std::vector<bool> one_sided;
};

/// Score of one candidate.
struct EffectScore {
  std::string name;
  int parameters = 0;
  double chi2_removed = 0.0;     ///< predicted drop of chi2 if the effect is added (linearised)
  double fraction = 0.0;         ///< chi2_removed / chi2 of the residual
  double match = 0.0;            ///< cosine between the residual and its best fit by the signature
  double bic_gain = 0.0;         ///< chi2_removed - parameters * ln(n): > 0 pays for the parameters
  Eigen::VectorXd step;          ///< the parameter steps of the fit (units of the sensitivity columns)
};

/// Scores and ranks the candidates, best first. `residual` holds (measured - simulated) / sigma;
/// `base` holds the sensitivities of the declared parameters (may have no columns); `signatures`
/// the candidates. One-sided parameters whose unconstrained step is negative are fixed at zero
/// (an effect that can only push the wrong way explains nothing).
std::vector<EffectScore> rank_effects(const Eigen::VectorXd& residual, const Eigen::MatrixXd& base,
                                      const std::vector<EffectSignature>& signatures);

}  // namespace ballast
