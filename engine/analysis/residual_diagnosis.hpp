#pragma once
// Is a model's misfit to measured data noise at the level of the stated uncertainty, or does it
// have structure (a trend along the independent variable, a dependence on a test condition,
// runs of one sign)? The `ballast loop` asks this before and after adding an effect.

#include <string>
#include <vector>

namespace ballast {

/// Measured and simulated values at one point of one curve.
struct ResidualPoint {
  int curve = 0;                   ///< which measured curve (test condition set) it belongs to
  double x = 0.0;                  ///< independent variable (strain, cycles, angle, ...)
  double measured = 0.0;
  double simulated = 0.0;
  double sigma = 1.0;              ///< uncertainty of the measurement (> 0)
  std::vector<double> conditions;  ///< the curve's test conditions, in ResidualData::condition_names order

  /// Normalised residual (measured - simulated) / sigma.
  [[nodiscard]] double z() const { return (measured - simulated) / sigma; }
};

/// The points of a comparison and the names of its conditions.
struct ResidualData {
  std::string x_name;
  std::vector<std::string> condition_names;
  std::vector<ResidualPoint> points;
};

/// One test of structure in the residual.
struct StructureTest {
  std::string name;       ///< e.g. "trend in log N", "correlation with f_Hz", "runs"
  double statistic = 0.0;  ///< t, rho or z as named by `kind`
  std::string kind;       ///< "t", "rho", "z", "chi2/dof"
  double p = 1.0;         ///< p-value under "noise at the stated uncertainty"
  bool significant = false;  ///< p below the family-wise threshold
  std::string meaning;    ///< what the test says in words, e.g. "model under-predicts as f_Hz rises"
};

/// Verdict on a residual.
struct ResidualDiagnosis {
  int n = 0;
  double rms = 0.0;         ///< root mean square of measured - simulated, in data units
  double chi2 = 0.0;        ///< sum of z^2
  double chi2_per_point = 0.0;
  double chi2_p = 1.0;      ///< P(chi2 >= observed) for noise at the stated sigma (n dof)
  std::vector<StructureTest> tests;
  bool structured = false;  ///< any structure test significant
  bool noise_level = false;  ///< chi2 consistent with the stated uncertainty (p >= alpha)
  /// Lines describing where and how the model fails (empty when it does not).
  [[nodiscard]] std::vector<std::string> findings() const;
};

/// Tests the residual for structure at family-wise level `alpha` (Bonferroni over the tests run):
/// a weighted trend in x and, when every x > 0, in log x; the Spearman correlation of the curve
/// mean residual with each condition that varies; a runs test of the signs along x within each
/// curve, combined over curves; and chi-square against the stated uncertainty.
ResidualDiagnosis diagnose_residual(const ResidualData& data, double alpha = 0.01);

}  // namespace ballast
