// Ranking candidate effects by the chi-square their signature removes from a residual: the effect
// that made the residual wins, one a declared parameter can mimic scores nothing, and a one-sided
// effect that can only push the wrong way is not credited.

// GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512 kernels (-march=native).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "engine/analysis/effect_ranking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast {
namespace {

constexpr int n = 120;

Eigen::VectorXd column(double (*f)(double)) {
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c(i) = f(i / double(n - 1));
  return c;
}

TEST(RankEffects, TheEffectBehindTheResidualWins) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::VectorXd offset = Eigen::VectorXd::Ones(n);                    // a declared parameter
  const Eigen::VectorXd log_growth = column([](double x) { return std::log1p(9.0 * x); });
  const Eigen::VectorXd stiffening = column([](double x) { return x * x * x; });
  const Eigen::VectorXd mimic = column([](double) { return 2.0; });           // same shape as offset
  Eigen::VectorXd residual = 4.0 * stiffening;
  for (int i = 0; i < n; ++i) residual(i) += g(rng);
  residual.array() -= residual.mean();  // what the calibrated offset leaves

  Eigen::MatrixXd base(n, 1);
  base.col(0) = offset;
  std::vector<EffectSignature> sigs(3);
  sigs[0] = {"log_growth", log_growth, {true}};
  sigs[1] = {"stiffening", stiffening, {true}};
  sigs[2] = {"mimic", mimic, {false}};
  const auto ranked = rank_effects(residual, base, sigs);
  ASSERT_EQ(ranked.size(), 3u);
  EXPECT_EQ(ranked[0].name, "stiffening");
  EXPECT_GT(ranked[0].fraction, 0.5);
  EXPECT_GT(ranked[0].match, 0.7);
  EXPECT_GT(ranked[0].bic_gain, 0.0);
  // Fitted step close to the amplitude that made it (noise of 1 per point over 120 points).
  EXPECT_NEAR(ranked[0].step(0), 4.0, 0.6);
  const auto& mimic_score = ranked[0].name == "mimic" ? ranked[0] : (ranked[1].name == "mimic" ? ranked[1] : ranked[2]);
  EXPECT_NEAR(mimic_score.chi2_removed, 0.0, 1e-8);
  EXPECT_LT(mimic_score.bic_gain, 0.0);
}

TEST(RankEffects, OneSidedEffectPushingTheWrongWayExplainsNothing) {
  const Eigen::VectorXd s = column([](double x) { return x; });
  const Eigen::VectorXd residual = -3.0 * s;
  std::vector<EffectSignature> sigs{{"one_sided", s, {true}}, {"two_sided", s, {false}}};
  const auto ranked = rank_effects(residual, Eigen::MatrixXd(n, 0), sigs);
  EXPECT_EQ(ranked[0].name, "two_sided");
  EXPECT_NEAR(ranked[0].fraction, 1.0, 1e-12);
  EXPECT_NEAR(ranked[0].step(0), -3.0, 1e-12);
  EXPECT_EQ(ranked[1].chi2_removed, 0.0);
}

// A declared parameter the data cannot see (an all-zero Jacobian column) absorbs nothing: the
// ranking is that of no declared parameters, not NaN.
TEST(RankEffects, AnUnidentifiedDeclaredParameterAbsorbsNothing) {
  const int m = 20;
  Eigen::VectorXd residual(m);
  Eigen::MatrixXd hidden(m, 1), other(m, 1);
  for (int i = 0; i < m; ++i) {
    residual(i) = 3.0 * (i + 1.0) / m;
    hidden(i, 0) = (i + 1.0) / m;
    other(i, 0) = std::cos(0.7 * i);
  }
  const Eigen::MatrixXd blind = Eigen::MatrixXd::Zero(m, 1);
  std::vector<EffectSignature> sigs(2);
  sigs[0] = {"hidden", hidden, {true}};
  sigs[1] = {"other", other, {false}};
  const auto scores = rank_effects(residual, blind, sigs);
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[0].name, "hidden");
  EXPECT_NEAR(scores[0].fraction, 1.0, 1e-12);
  EXPECT_TRUE(std::isfinite(scores[1].bic_gain));
}

}  // namespace
}  // namespace ballast
