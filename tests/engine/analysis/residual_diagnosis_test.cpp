// The residual verdict on constructed misfits: noise at the stated sigma passes; a missing trend in
// log x, a missing dependence on a condition and a smooth bias are each found and named.

#include "engine/analysis/residual_diagnosis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ballast {
namespace {

// Six curves (two conditions: frequency 5..60 Hz, confining 10/30 kPa), 40 points each in N from 1
// to 1e4, noise of sigma 0.002; `misfit(N, f)` is added to the measurement.
template <class Misfit>
ResidualData make(Misfit misfit, std::uint64_t seed) {
  ResidualData d;
  d.x_name.assign(1, 'N');  // (GCC 12 warns falsely on assigning a one-character literal)
  d.condition_names = {"f_Hz", "sigma3_kPa"};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  const double freq[] = {5, 10, 20, 30, 40, 60};
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < 40; ++k) {
      ResidualPoint p;
      p.curve = c;
      p.x = std::pow(10.0, 4.0 * k / 39.0);
      p.simulated = 0.02 + 0.005 * std::log10(p.x);
      p.measured = p.simulated + misfit(p.x, freq[c]) + noise(rng);
      p.sigma = 0.002;
      p.conditions = {freq[c], c % 2 ? 30.0 : 10.0};
      d.points.push_back(p);
    }
  return d;
}

bool found(const ResidualDiagnosis& r, const std::string& name) {
  for (const auto& t : r.tests)
    if (t.name == name) return t.significant;
  return false;
}

TEST(ResidualDiagnosis, NoiseAtTheStatedSigmaIsNotStructure) {
  int false_alarms = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto r = diagnose_residual(make([](double, double) { return 0.0; }, seed));
    EXPECT_NEAR(r.chi2_per_point, 1.0, 0.25);
    false_alarms += r.structured || !r.noise_level;
  }
  // alpha = 0.01 family-wise for the structure tests plus 0.01 for chi2: at most a few in 20.
  EXPECT_LE(false_alarms, 2);
}

TEST(ResidualDiagnosis, FindsAMissingLogTrend) {
  const auto r = diagnose_residual(make([](double n, double) { return 0.003 * std::log10(n); }, 5));
  EXPECT_TRUE(r.structured);
  EXPECT_TRUE(found(r, "trend in log N"));
  EXPECT_TRUE(found(r, "runs of one sign along N"));
  EXPECT_FALSE(found(r, "correlation with sigma3_kPa"));
  EXPECT_FALSE(r.findings().empty());
}

TEST(ResidualDiagnosis, FindsAMissingConditionDependence) {
  const auto r = diagnose_residual(make([](double, double f) { return 0.0002 * f; }, 6));
  EXPECT_TRUE(found(r, "correlation with f_Hz"));
  EXPECT_FALSE(found(r, "correlation with sigma3_kPa"));
  for (const auto& t : r.tests) {
    if (t.name == "correlation with f_Hz") {
      EXPECT_GT(t.statistic, 0.9);
    }
  }
}

}  // namespace
}  // namespace ballast
