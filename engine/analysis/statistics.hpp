#pragma once
// Small, dependency-free statistics for residual analysis: distribution tails, weighted linear
// regression, rank correlation and the Wald-Wolfowitz runs test. Each function states its
// approximation; none of them allocates more than its inputs' size.

#include <span>
#include <vector>

namespace ballast::stats {

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0
/// (series for x < a + 1, continued fraction otherwise; relative accuracy ~1e-12).
double gamma_q(double a, double x);

/// Upper tail P(X >= x) of a chi-square variable with `dof` degrees of freedom.
double chi2_upper(double x, double dof);

/// Two-sided tail P(|Z| >= |z|) of a standard normal variable.
double normal_two_sided(double z);

/// Two-sided tail of Student's t with `dof` degrees of freedom (exact via the incomplete beta
/// function, computed by continued fraction).
double student_t_two_sided(double t, double dof);

/// Weighted least-squares straight line y = a + b x with weights w (1 / sigma^2).
struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double slope_error = 0.0;  ///< standard error of the slope, from the scatter about the line
  double t = 0.0;            ///< slope / slope_error
  double p = 1.0;            ///< two-sided p-value of the slope (Student t, n - 2 dof)
  int n = 0;
};
LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> w);

/// Spearman rank correlation (average ranks for ties) with its two-sided p-value from the
/// t-approximation t = rho sqrt((n - 2) / (1 - rho^2)).
struct Correlation {
  double rho = 0.0;
  double p = 1.0;
  int n = 0;
};
Correlation spearman(std::span<const double> x, std::span<const double> y);

/// Wald-Wolfowitz runs test on the signs of a sequence (zeros skipped): the number of runs, its
/// expectation and variance under independence, and the normal z-score (negative: too few runs,
/// i.e. residuals that stay on one side, the mark of a missing trend).
struct RunsTest {
  int runs = 0, positive = 0, negative = 0;
  double expected = 0.0, variance = 0.0;
  double z = 0.0;
  double p = 1.0;  ///< two-sided
};
RunsTest runs_test(std::span<const double> sequence);
/// Combines independent runs tests (one per curve) by summing runs, expectations and variances.
RunsTest combine_runs(std::span<const RunsTest> tests);

/// Ranks (1-based, ties get their average rank).
std::vector<double> ranks(std::span<const double> values);

}  // namespace ballast::stats
