#pragma once
// A bounded, derivative-free least-squares minimiser for expensive, slightly noisy residuals
// (each evaluation is a DEM run): a trust-region Gauss-Newton method on linear models of the
// residual vector built from the evaluated points (the DFO-GN method of Cartis & Roberts 2019,
// "A derivative-free Gauss-Newton method", Math. Prog. Comp. 11), in the unit cube of the
// parameters (log-scaled where asked), with restarts. It needs n + 1 evaluations to build its
// first model and typically one per iteration after that; no random numbers except the seeded
// rotation of a restart's model points, so a run is deterministic given its seed.
//
// The result carries the linearised covariance of the fitted parameters, cov = s^2 (J^T J)^-1,
// from the model Jacobian J at the best point (s^2 = 1 when the residuals are already divided by
// their standard deviations, else the estimate |r|^2 / (m - n)).

#include "engine/optimize/parameter_space.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ballast::optimize {

/// Residual vector at physical parameter values. Return an empty vector (or one with a
/// non-finite entry) for a failed evaluation; the optimiser then avoids that point.
using ResidualFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>;
/// Residual vectors at several independent points (may run them in parallel); same rules.
using BatchResidualFunction = std::function<std::vector<Eigen::VectorXd>(const std::vector<Eigen::VectorXd>& xs)>;

/// How the residual variance s^2 in the covariance is chosen.
enum class ResidualScale {
  unit,       ///< residuals are already in units of their standard deviation: s^2 = 1
  estimated,  ///< s^2 = |r|^2 / (m - n) (unit when m <= n)
};

/// Settings of minimize_least_squares.
struct LeastSquaresOptions {
  int max_evaluations = 40;
  std::uint64_t seed = 1;
  double initial_radius = 0.1;   ///< trust radius at the start, in unit-cube coordinates
  double min_radius = 1e-3;      ///< converged (or restart) when the radius falls below this
  int max_restarts = 1;          ///< restarts from the best point with a fresh model
  double stop_objective = 0.0;   ///< stop as soon as |r|^2 <= this
  ResidualScale scale = ResidualScale::unit;
};

/// One evaluation.
struct Evaluation {
  Eigen::VectorXd x;          ///< physical parameter values
  Eigen::VectorXd residuals;  ///< empty when the evaluation failed
  double objective = 0.0;     ///< |r|^2 (infinity when failed)
  bool ok = true;
};

/// What minimize_least_squares found.
struct LeastSquaresResult {
  Eigen::VectorXd best;         ///< physical parameter values of the best evaluation
  Eigen::VectorXd residuals;    ///< at best
  double objective = 0.0;       ///< |r|^2 at best
  std::size_t best_index = 0;   ///< into history
  std::vector<Evaluation> history;  ///< every evaluation, in order
  Eigen::MatrixXd jacobian;     ///< dr/dx (physical units) of the model at best
  Eigen::MatrixXd covariance;   ///< linearised covariance of the parameters (physical units)
  Eigen::VectorXd standard_error;  ///< sqrt(diag(covariance)); infinite where not identifiable
  double residual_variance = 1.0;  ///< the s^2 used
  std::string stop_reason;
};

/// Observer called after every evaluation (progress lines); may be empty.
using EvaluationObserver = std::function<void(std::size_t index, const Evaluation&, bool new_best)>;

/// Minimises |r(x)|^2 over the box of `space`.
LeastSquaresResult minimize_least_squares(const ParameterSpace& space, const BatchResidualFunction& residuals,
                                          const LeastSquaresOptions& options, const EvaluationObserver& observer = {});
/// The same with a one-point residual function.
LeastSquaresResult minimize_least_squares(const ParameterSpace& space, const ResidualFunction& residuals,
                                          const LeastSquaresOptions& options, const EvaluationObserver& observer = {});

/// Linearised covariance s^2 (J^T J)^-1 for the Jacobian dr/dx; a direction J does not see gets
/// infinite variance (pseudo-inverse with the null space set to infinity on the diagonal).
Eigen::MatrixXd linearised_covariance(const Eigen::MatrixXd& jacobian, double residual_variance);

}  // namespace ballast::optimize
