// The derivative-free least-squares minimiser on analytic problems: Rosenbrock as residuals, a
// noisy quadratic, bounds, failed evaluations, determinism, and curve fits whose parameter
// covariance is known in closed form.

// GCC 12 reports false -Wmaybe-uninitialized and -Wnull-dereference inside Eigen's AVX-512 kernels
// for dynamic-size matrices (the whole translation unit, as the warnings point into Eigen).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include "engine/optimize/least_squares.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ballast::optimize {
namespace {

using Vec = Eigen::VectorXd;

TEST(ParameterSpace, LinearAndLogMapsRoundTrip) {
  const ParameterSpace space({{"a", -1.0, 3.0, false, {}}, {"b", 1e6, 1e8, true, 1e7}});
  const Vec u = space.start_unit();
  EXPECT_DOUBLE_EQ(u[0], 0.5);
  EXPECT_NEAR(u[1], 0.5, 1e-12);  // 1e7 is the geometric middle of [1e6, 1e8]
  Vec x(2);
  x << 2.0, 3e6;
  const Vec back = space.to_physical(space.to_unit(x));
  EXPECT_NEAR(back[0], 2.0, 1e-12);
  EXPECT_NEAR(back[1], 3e6, 1e-6);
  // dx/du: the range for a linear parameter, x ln(upper / lower) for a log one.
  const Vec d = space.scale_at(space.to_unit(x));
  EXPECT_DOUBLE_EQ(d[0], 4.0);
  EXPECT_NEAR(d[1], 3e6 * std::log(100.0), 1e-3);
  EXPECT_THROW(ParameterSpace({{"c", 0.0, 1.0, true, {}}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"c", 1.0, 1.0, false, {}}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace({{"c", 0.0, 1.0, false, 2.0}}), std::invalid_argument);
}

// Rosenbrock's function as residuals r = (10 (y - x^2), 1 - x); minimum 0 at (1, 1).
Vec rosenbrock(const Vec& x) {
  Vec r(2);
  r << 10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0];
  return r;
}

TEST(LeastSquares, RosenbrockFromTheClassicStart) {
  const ParameterSpace space({{"x", -2.0, 2.0, false, -1.2}, {"y", -1.0, 3.0, false, 1.0}});
  LeastSquaresOptions o;
  o.max_evaluations = 200;
  o.min_radius = 1e-7;
  const LeastSquaresResult res = minimize_least_squares(space, ResidualFunction(rosenbrock), o);
  EXPECT_NEAR(res.best[0], 1.0, 1e-4) << res.stop_reason;
  EXPECT_NEAR(res.best[1], 1.0, 2e-4);
  EXPECT_LT(res.objective, 1e-8);
  EXPECT_LE(res.history.size(), 200u);
  // The history's best is the reported best.
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& e : res.history) lowest = std::min(lowest, e.objective);
  EXPECT_EQ(lowest, res.objective);
  std::printf("Rosenbrock: %zu evaluations, |r|^2 = %.3g, %s\n", res.history.size(), res.objective,
              res.stop_reason.c_str());
}

TEST(LeastSquares, MinimumOnABoundAndLogScale) {
  // r = log10(x / 1e9) + 1 wants x = 1e8, below the lower bound 2e8: the answer is the bound.
  const ParameterSpace space({{"k", 2e8, 1e11, true, {}}});
  const ResidualFunction f = [](const Vec& x) { return Vec::Constant(1, std::log10(x[0] / 1e9) + 1.0); };
  LeastSquaresOptions o;
  o.max_evaluations = 30;
  const auto res = minimize_least_squares(space, f, o);
  EXPECT_NEAR(res.best[0], 2e8, 2e8 * 1e-9);
}

// A quadratic bowl in two parameters with additive noise of standard deviation sigma on each
// residual (a fresh draw per evaluation, seeded): the minimiser must end within a few sigma.
TEST(LeastSquares, NoisyQuadraticEndsNearTheMinimum) {
  const double sigma = 0.01;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  const ResidualFunction f = [&](const Vec& x) {
    Vec r(3);
    r << (x[0] - 0.3) / 0.1 + noise(rng), (x[1] - 0.7) / 0.1 + noise(rng), (x[0] - x[1] + 0.4) / 0.1 + noise(rng);
    return r;
  };
  const ParameterSpace space({{"a", 0.0, 1.0, false, 0.9}, {"b", 0.0, 1.0, false, 0.1}});
  LeastSquaresOptions o;
  o.max_evaluations = 25;
  o.min_radius = 0.01;
  const auto res = minimize_least_squares(space, f, o);
  // A residual noise sigma maps to a parameter error of ~0.1 sigma here; allow 5x that plus slack.
  EXPECT_NEAR(res.best[0], 0.3, 0.005);
  EXPECT_NEAR(res.best[1], 0.7, 0.005);
  EXPECT_LE(res.history.size(), 25u);
}

TEST(LeastSquares, FailedEvaluationsAreAvoided) {
  // The region a > 0.8 "crashes" (an empty residual); the minimum (0.9) lies in it, so the best
  // feasible point is near the edge of the crash region.
  const ResidualFunction f = [](const Vec& x) { return x[0] > 0.8 ? Vec() : Vec::Constant(1, x[0] - 0.9); };
  const ParameterSpace space({{"a", 0.0, 1.0, false, 0.2}});
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  const auto res = minimize_least_squares(space, f, o);
  EXPECT_LE(res.best[0], 0.8);
  EXPECT_GT(res.best[0], 0.7);
  std::size_t failed = 0;
  for (const auto& e : res.history) failed += e.ok ? 0 : 1;
  EXPECT_GT(failed, 0u);
}

TEST(LeastSquares, DeterministicGivenTheSeed) {
  const ParameterSpace space({{"x", -2.0, 2.0, false, -1.2}, {"y", -1.0, 3.0, false, 1.0}});
  LeastSquaresOptions o;
  o.max_evaluations = 60;
  const auto a = minimize_least_squares(space, ResidualFunction(rosenbrock), o);
  const auto b = minimize_least_squares(space, ResidualFunction(rosenbrock), o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) EXPECT_EQ(a.history[k].x, b.history[k].x);
}

// Straight-line fit y = a + b t with noise sigma: the least-squares estimate and its covariance
// sigma^2 (A^T A)^-1 are closed forms of the design matrix A = [1 t].
TEST(LeastSquares, LineFitMatchesTheNormalEquationsAndTheirCovariance) {
  const double sigma = 0.05, a_true = 1.5, b_true = -0.8;
  const int m = 20;
  Vec t(m), y(m);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < m; ++i) {
    t[i] = 0.1 * i;
    y[i] = a_true + b_true * t[i] + noise(rng);
  }
  Eigen::MatrixXd design(m, 2);
  design.col(0).setOnes();
  design.col(1) = t;
  const Vec exact = (design.transpose() * design).ldlt().solve(design.transpose() * y);
  const Eigen::MatrixXd cov_exact = sigma * sigma * (design.transpose() * design).inverse();

  const ResidualFunction f = [&](const Vec& x) { return Vec((y - design * x) / sigma); };
  const ParameterSpace space({{"a", -5.0, 5.0, false, {}}, {"b", -5.0, 5.0, false, {}}});
  LeastSquaresOptions o;
  o.max_evaluations = 40;
  const auto res = minimize_least_squares(space, f, o);
  EXPECT_NEAR(res.best[0], exact[0], 1e-6);
  EXPECT_NEAR(res.best[1], exact[1], 1e-6);
  // Residuals in units of sigma: s^2 = 1 gives the covariance exactly (the model is linear).
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(res.covariance(i, j), cov_exact(i, j), 1e-6 * cov_exact(0, 0));
  // Estimated s^2 = |r|^2 / (m - 2), the textbook estimator.
  o.scale = ResidualScale::estimated;
  const auto est = minimize_least_squares(space, f, o);
  const double s2 = (y - design * exact).squaredNorm() / (sigma * sigma) / (m - 2);
  EXPECT_NEAR(est.residual_variance, s2, 1e-6 * s2);
  EXPECT_NEAR(est.covariance(1, 1), s2 * cov_exact(1, 1), 1e-5 * cov_exact(1, 1));
}

// Exponential decay y = A exp(-k t), k log-scaled: the fit lies within a few standard errors of
// the truth and the standard errors match the Gauss-Newton covariance of the analytic Jacobian.
TEST(LeastSquares, ExponentialFitUncertaintyMatchesAnalyticJacobian) {
  const double sigma = 0.02, amp_true = 2.0, k_true = 1.3;
  const int m = 30;
  Vec t(m), y(m);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  for (int i = 0; i < m; ++i) {
    t[i] = 0.1 * i;
    y[i] = amp_true * std::exp(-k_true * t[i]) + noise(rng);
  }
  const ResidualFunction f = [&](const Vec& x) {
    return Vec((y.array() - x[0] * (-x[1] * t.array()).exp()) / sigma);
  };
  const ParameterSpace space({{"A", 0.1, 10.0, false, 5.0}, {"k", 0.01, 10.0, true, 0.1}});
  LeastSquaresOptions o;
  o.max_evaluations = 80;
  o.min_radius = 1e-6;
  const auto res = minimize_least_squares(space, f, o);
  const double amp = res.best[0], k = res.best[1];
  Eigen::MatrixXd jac(m, 2);  // d r / d(A, k)
  for (int i = 0; i < m; ++i) {
    const double e = std::exp(-k * t[i]);
    jac(i, 0) = -e / sigma;
    jac(i, 1) = amp * t[i] * e / sigma;
  }
  const Eigen::MatrixXd cov = (jac.transpose() * jac).inverse();
  EXPECT_NEAR(res.standard_error[0], std::sqrt(cov(0, 0)), 0.05 * std::sqrt(cov(0, 0)));
  EXPECT_NEAR(res.standard_error[1], std::sqrt(cov(1, 1)), 0.05 * std::sqrt(cov(1, 1)));
  EXPECT_NEAR(amp, amp_true, 4.0 * std::sqrt(cov(0, 0)));
  EXPECT_NEAR(k, k_true, 4.0 * std::sqrt(cov(1, 1)));
  std::printf("exp fit: A = %.4f +- %.4f, k = %.4f +- %.4f in %zu evaluations (%s)\n", amp, res.standard_error[0], k,
              res.standard_error[1], res.history.size(), res.stop_reason.c_str());
}

TEST(LeastSquares, UnidentifiableDirectionHasInfiniteVariance) {
  // Only a + b is seen by the residual.
  Eigen::MatrixXd jac(1, 2);
  jac << 1.0, 1.0;
  const Eigen::MatrixXd cov = linearised_covariance(jac, 1.0);
  EXPECT_TRUE(std::isinf(cov(0, 0)));
  EXPECT_TRUE(std::isinf(cov(1, 1)));
  jac.resize(2, 2);
  jac << 2.0, 0.0, 0.0, 4.0;
  const Eigen::MatrixXd c2 = linearised_covariance(jac, 9.0);
  EXPECT_NEAR(c2(0, 0), 9.0 / 4.0, 1e-12);
  EXPECT_NEAR(c2(1, 1), 9.0 / 16.0, 1e-12);
}

}  // namespace
}  // namespace ballast::optimize
