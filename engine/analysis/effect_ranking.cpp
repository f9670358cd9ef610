// GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512 kernels (-march=native).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "engine/analysis/effect_ranking.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ballast {
namespace {

// Removes from the columns of `m` what a combination of the columns of `base` can reproduce.
Eigen::MatrixXd orthogonal_to(const Eigen::MatrixXd& m, const Eigen::MatrixXd& base) {
  if (base.cols() == 0) return m;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(base);
  // Declared parameters the data cannot see (a zero Jacobian) absorb nothing; Eigen's solve of a
  // rank-0 system is not defined.
  if (qr.rank() == 0) return m;
  return m - base * qr.solve(m);
}

}  // namespace

std::vector<EffectScore> rank_effects(const Eigen::VectorXd& residual, const Eigen::MatrixXd& base,
                                      const std::vector<EffectSignature>& signatures) {
  const auto n = residual.size();
  if (base.cols() > 0 && base.rows() != n) throw std::invalid_argument("rank_effects: base rows differ from residual");
  // The residual is the calibrated one, so it should already be orthogonal to `base`; projecting
  // again makes the score independent of how well the optimiser converged.
  const Eigen::VectorXd r = orthogonal_to(residual, base);
  const double chi2 = r.squaredNorm();
  std::vector<EffectScore> scores;
  for (const auto& sig : signatures) {
    if (sig.sensitivity.rows() != n) throw std::invalid_argument("rank_effects: signature '" + sig.name + "' has the wrong number of rows");
    EffectScore s;
    s.name = sig.name;
    s.parameters = sig.parameter_count > 0 ? sig.parameter_count : static_cast<int>(sig.sensitivity.cols());
    Eigen::MatrixXd a = orthogonal_to(sig.sensitivity, base);
    std::vector<bool> active(static_cast<std::size_t>(a.cols()), true);
    // A parameter whose signature the declared parameters reproduce has nothing left to offer.
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!(a.col(j).norm() > 1e-9 * sig.sensitivity.col(j).norm())) active[static_cast<std::size_t>(j)] = false;
    Eigen::VectorXd step = Eigen::VectorXd::Zero(a.cols());
    // Active-set least squares: drop one-sided parameters that want a negative step, refit.
    for (int pass = 0; pass <= a.cols(); ++pass) {
      std::vector<Eigen::Index> cols;
      for (Eigen::Index j = 0; j < a.cols(); ++j)
        if (active[static_cast<std::size_t>(j)]) cols.push_back(j);
      step.setZero();
      if (cols.empty()) break;
      Eigen::MatrixXd sub(n, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t k = 0; k < cols.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = a.col(cols[k]);
      const Eigen::VectorXd x = sub.colPivHouseholderQr().solve(r);
      bool changed = false;
      for (std::size_t k = 0; k < cols.size(); ++k) {
        const auto j = static_cast<std::size_t>(cols[k]);
        const bool one_sided = j < sig.one_sided.size() && sig.one_sided[j];
        if (one_sided && x(static_cast<Eigen::Index>(k)) < 0.0) {
          active[j] = false;
          changed = true;
        } else {
          step(cols[k]) = x(static_cast<Eigen::Index>(k));
        }
      }
      if (!changed) break;
    }
    const Eigen::VectorXd fit = a * step;
    s.step = step;
    s.chi2_removed = chi2 - (r - fit).squaredNorm();
    s.fraction = chi2 > 0.0 ? s.chi2_removed / chi2 : 0.0;
    s.match = (chi2 > 0.0 && fit.norm() > 0.0) ? r.dot(fit) / (r.norm() * fit.norm()) : 0.0;
    s.bic_gain = s.chi2_removed - s.parameters * std::log(static_cast<double>(std::max<Eigen::Index>(n, 1)));
    scores.push_back(std::move(s));
  }
  std::stable_sort(scores.begin(), scores.end(),
                   [](const EffectScore& a, const EffectScore& b) { return a.bic_gain > b.bic_gain; });
  return scores;
}

}  // namespace ballast
