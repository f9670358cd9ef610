// Statistics for residual analysis against tabulated values (chi-square, Student t and normal
// quantiles from standard tables) and hand-computed rank and runs statistics.

#include "engine/analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast::stats {
namespace {

TEST(Distributions, TailsMatchTables) {
  EXPECT_NEAR(gamma_q(1.0, 2.5), std::exp(-2.5), 1e-13);
  EXPECT_NEAR(gamma_q(3.0, 0.7), std::exp(-0.7) * (1.0 + 0.7 + 0.245), 1e-13);  // Q(n,x) = e^-x sum x^k/k!
  EXPECT_NEAR(chi2_upper(3.841459, 1.0), 0.05, 1e-6);
  EXPECT_NEAR(chi2_upper(18.307038, 10.0), 0.05, 1e-6);
  EXPECT_NEAR(chi2_upper(124.342113, 100.0), 0.05, 1e-6);
  EXPECT_NEAR(normal_two_sided(1.959964), 0.05, 1e-6);
  EXPECT_NEAR(student_t_two_sided(2.228139, 10.0), 0.05, 1e-6);
  EXPECT_NEAR(student_t_two_sided(-12.706205, 1.0), 0.05, 1e-6);
  EXPECT_NEAR(student_t_two_sided(0.0, 5.0), 1.0, 1e-12);
}

TEST(FitLine, RecoversASlopeAndTestsIt) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> x, y, w;
  for (int i = 0; i < 200; ++i) {
    x.push_back(i * 0.05);
    y.push_back(1.0 + 0.3 * x.back() + noise(rng));
    w.push_back(1.0);
  }
  const LineFit f = fit_line(x, y, w);
  // Slope error of an OLS line: sigma / sqrt(sum (x - mean)^2) = 0.1 / sqrt(200 * var(x)).
  double mx = 0.0, sxx = 0.0;
  for (double v : x) mx += v / 200.0;
  for (double v : x) sxx += (v - mx) * (v - mx);
  EXPECT_NEAR(f.slope, 0.3, 4.0 * 0.1 / std::sqrt(sxx));
  EXPECT_NEAR(f.slope_error / (0.1 / std::sqrt(sxx)), 1.0, 0.15);
  EXPECT_LT(f.p, 1e-10);
  // Pure noise has no slope worth reporting.
  for (auto& v : y) v = noise(rng);
  EXPECT_GT(fit_line(x, y, w).p, 0.01);
}

TEST(Spearman, HandComputedExample) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 1, 4, 3, 5};
  EXPECT_NEAR(spearman(x, y).rho, 0.8, 1e-12);  // 1 - 6 * 4 / (5 * 24)
  const std::vector<double> ties{1, 1, 2, 2, 3};
  const auto r = ranks(ties);
  EXPECT_DOUBLE_EQ(r[0], 1.5);
  EXPECT_DOUBLE_EQ(r[3], 3.5);
  EXPECT_DOUBLE_EQ(r[4], 5.0);
  const std::vector<double> constant{2, 2, 2, 2, 2};
  EXPECT_EQ(spearman(x, constant).rho, 0.0);
  EXPECT_EQ(spearman(x, constant).p, 1.0);
}

TEST(RunsTest, HandComputedExample) {
  const std::vector<double> s{1, 2, -1, -3, 0.5, 0.0};
  const RunsTest t = runs_test(s);
  EXPECT_EQ(t.runs, 3);
  EXPECT_EQ(t.positive, 3);
  EXPECT_EQ(t.negative, 2);
  EXPECT_NEAR(t.expected, 3.4, 1e-12);   // 1 + 2 n1 n2 / n
  EXPECT_NEAR(t.variance, 0.84, 1e-12);  // 2 n1 n2 (2 n1 n2 - n) / (n^2 (n - 1))
}

TEST(RunsTest, FindsASmoothMisfitAndPassesNoise) {
  std::vector<double> smooth, noise;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    smooth.push_back(std::sin(i * 0.1) + 0.2 * g(rng));
    noise.push_back(g(rng));
  }
  EXPECT_LT(runs_test(smooth).p, 1e-6);
  EXPECT_GT(runs_test(noise).p, 0.01);
  const std::vector<RunsTest> both{runs_test(smooth), runs_test(noise)};
  EXPECT_LT(combine_runs(both).p, 1e-3);
  const std::vector<double> one_sided{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_NEAR(runs_test(one_sided).p, 2.0 * std::pow(0.5, 10), 1e-15);
  // A single one-signed curve: the combined test has no variance but the fewest runs there are.
  const std::vector<RunsTest> alone{runs_test(one_sided)};
  EXPECT_NEAR(combine_runs(alone).p, 2.0 * std::pow(0.5, 10), 1e-15);
  EXPECT_LT(combine_runs(alone).z, 0.0);
}

}  // namespace
}  // namespace ballast::stats
