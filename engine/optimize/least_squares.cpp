// GCC 12 reports false -Wmaybe-uninitialized and -Wnull-dereference inside Eigen's AVX-512 kernels
// for dynamic-size matrices (the whole translation unit, as the warnings point into Eigen).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include "engine/optimize/least_squares.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace ballast::optimize {
namespace {

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;
using Index = Eigen::Index;

constexpr double infinity = std::numeric_limits<double>::infinity();

// Trust-region constants of DFO-GN (Cartis & Roberts 2019, Algorithm 1).
constexpr double eta_accept = 0.1, eta_expand = 0.7;
constexpr double shrink = 0.5, expand = 2.0;
constexpr double max_radius = 0.5;
// A model point farther than this many radii from the centre is replaced before shrinking.
constexpr double far_factor = 2.0;
// Smallest singular value of the scaled displacements below which the model points are degenerate.
constexpr double poised_threshold = 0.1;
// Radius (unit cube) of the neighbourhood whose points fit the covariance Jacobian.
constexpr double jacobian_radius = 0.05;

/// Points around a centre in [0, 1]^n along the columns of `directions`, at distance `radius`,
/// flipped (or clamped) to stay in the box.
std::vector<Vec> points_along(const Vec& centre, const Mat& directions, double radius) {
  std::vector<Vec> out;
  for (Index j = 0; j < directions.cols(); ++j) {
    Vec p = centre + radius * directions.col(j);
    if ((p.array() < 0.0).any() || (p.array() > 1.0).any()) p = centre - radius * directions.col(j);
    out.push_back(p.cwiseMax(0.0).cwiseMin(1.0));
  }
  return out;
}

/// The Gauss-Newton step s minimising |r + J s|^2 with |s| <= radius and centre + s in [0, 1]^n:
/// Levenberg-Marquardt on the free coordinates; a coordinate that would leave the box is fixed
/// at its bound and the rest solved again.
Vec box_trust_step(const Mat& jac, const Vec& r, const Vec& centre, double radius) {
  const Index n = jac.cols();
  std::vector<bool> fixed(static_cast<std::size_t>(n), false);
  Vec s = Vec::Zero(n);
  for (Index pass = 0; pass <= n; ++pass) {
    std::vector<Index> free;
    for (Index i = 0; i < n; ++i)
      if (!fixed[static_cast<std::size_t>(i)]) free.push_back(i);
    if (free.empty()) break;
    Mat jf(jac.rows(), static_cast<Index>(free.size()));
    for (std::size_t k = 0; k < free.size(); ++k) jf.col(static_cast<Index>(k)) = jac.col(free[k]);
    Vec rf = r;
    for (Index i = 0; i < n; ++i)
      if (fixed[static_cast<std::size_t>(i)]) rf += jac.col(i) * s[i];
    double left2 = radius * radius;
    for (Index i = 0; i < n; ++i)
      if (fixed[static_cast<std::size_t>(i)]) left2 -= s[i] * s[i];
    const double left = std::sqrt(std::max(0.0, left2));
    const Mat h = jf.transpose() * jf;
    const Vec g = jf.transpose() * rf;
    const double tiny = 1e-12 * std::max(1.0, h.trace());
    auto solve = [&](double lambda) {
      Mat a = h;
      a.diagonal().array() += lambda + tiny;
      return Vec(-a.ldlt().solve(g));
    };
    Vec sf = solve(0.0);
    if (sf.norm() > left && left > 0.0) {
      // |s(lambda)| decreases with lambda; |s| <= |g| / lambda bounds the bracket.
      double lo = 0.0, hi = g.norm() / left;
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (solve(mid).norm() > left) lo = mid;
        else hi = mid;
      }
      sf = solve(hi);
    } else if (left <= 0.0) {
      sf.setZero();
    }
    bool clamped = false;
    for (std::size_t k = 0; k < free.size(); ++k) {
      const Index i = free[k];
      s[i] = sf[static_cast<Index>(k)];
      const double target = centre[i] + s[i];
      if (target < 0.0 || target > 1.0) {
        s[i] = std::clamp(target, 0.0, 1.0) - centre[i];
        fixed[static_cast<std::size_t>(i)] = true;
        clamped = true;
      }
    }
    if (!clamped) break;
  }
  return s;
}

/// The optimisation state: every evaluation, the model points, the centre and the radius.
class Solver {
 public:
  Solver(const ParameterSpace& space, const BatchResidualFunction& f, const LeastSquaresOptions& o,
         const EvaluationObserver& obs)
      : space_(space), f_(f), o_(o), obs_(obs), n_(static_cast<Index>(space.size())), rng_(o.seed) {}

  LeastSquaresResult run();

 private:
  std::vector<std::size_t> evaluate(const std::vector<Vec>& us);
  [[nodiscard]] bool ok(std::size_t k) const { return result_.history[k].ok; }
  [[nodiscard]] double f(std::size_t k) const { return result_.history[k].objective; }
  [[nodiscard]] int left() const { return o_.max_evaluations - static_cast<int>(result_.history.size()); }
  /// The linear model's Jacobian (unit coordinates) at the centre from the model points.
  [[nodiscard]] Mat model_jacobian() const;
  /// Drops the model points farthest from the centre until n + 1 remain.
  void trim_points();
  /// Index (into points_) of the point to replace for better geometry, or -1 if the set is good.
  [[nodiscard]] long bad_point() const;
  /// A point that completes the other model points' displacements to a well-poised set.
  [[nodiscard]] Vec geometry_point(long drop) const;
  void restart();
  void finish();

  const ParameterSpace& space_;
  const BatchResidualFunction& f_;
  const LeastSquaresOptions& o_;
  const EvaluationObserver& obs_;
  Index n_;
  Index m_ = -1;  ///< residual length, from the first successful evaluation
  std::mt19937_64 rng_;
  std::vector<Vec> unit_;             ///< unit coordinates of every evaluation
  std::vector<std::size_t> points_;   ///< model points (history indices), centre included
  std::size_t centre_ = 0;
  double radius_ = 0.1;
  LeastSquaresResult result_;
};

std::vector<std::size_t> Solver::evaluate(const std::vector<Vec>& us) {
  std::vector<Vec> xs;
  for (const auto& u : us) xs.push_back(space_.to_physical(u));
  const std::vector<Vec> rs = f_(xs);
  if (rs.size() != xs.size()) throw std::logic_error("the residual function returned a wrong number of results");
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    Evaluation e;
    e.x = xs[k];
    e.ok = rs[k].size() > 0 && rs[k].allFinite();
    if (e.ok && m_ < 0) m_ = rs[k].size();
    if (e.ok && rs[k].size() != m_)
      throw std::logic_error("the residual function returned vectors of different lengths");
    if (e.ok) e.residuals = rs[k];
    e.objective = e.ok ? rs[k].squaredNorm() : infinity;
    const std::size_t i = result_.history.size();
    result_.history.push_back(e);
    unit_.push_back(us[k]);
    const bool best = e.ok && (!ok(centre_) || e.objective < f(centre_) || i == 0);
    if (best) centre_ = i;
    if (obs_) obs_(i, e, best);
    idx.push_back(i);
  }
  return idx;
}

Mat Solver::model_jacobian() const {
  std::vector<std::size_t> others;
  for (const auto k : points_)
    if (k != centre_ && ok(k)) others.push_back(k);
  const auto p = static_cast<Index>(others.size());
  Mat d(n_, p), dr(m_, p);
  for (Index j = 0; j < p; ++j) {
    const auto k = others[static_cast<std::size_t>(j)];
    d.col(j) = unit_[k] - unit_[centre_];
    dr.col(j) = result_.history[k].residuals - result_.history[centre_].residuals;
  }
  if (p == 0) return Mat::Zero(m_, n_);
  // J d = dr in the least-squares / minimum-norm sense.
  const Mat jt = d.transpose().completeOrthogonalDecomposition().solve(dr.transpose());
  return jt.transpose();
}

void Solver::trim_points() {
  // Failed points carry no model information: drop them first.
  points_.erase(std::remove_if(points_.begin(), points_.end(), [&](std::size_t k) { return !ok(k); }),
                points_.end());
  if (std::find(points_.begin(), points_.end(), centre_) == points_.end()) points_.push_back(centre_);
  while (static_cast<Index>(points_.size()) > n_ + 1) {
    auto far = points_.end();
    double worst = -1.0;
    for (auto it = points_.begin(); it != points_.end(); ++it) {
      if (*it == centre_) continue;
      const double dist = (unit_[*it] - unit_[centre_]).norm();
      if (dist > worst) worst = dist, far = it;
    }
    points_.erase(far);
  }
}

long Solver::bad_point() const {
  long far = -1;
  double worst = far_factor * radius_;
  std::vector<std::size_t> others;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i] == centre_) continue;
    others.push_back(i);
    const double dist = (unit_[points_[i]] - unit_[centre_]).norm();
    if (dist > worst) worst = dist, far = static_cast<long>(i);
  }
  if (far >= 0) return far;
  if (static_cast<Index>(others.size()) < n_) return -2;  // too few points: add one
  Mat d(n_, static_cast<Index>(others.size()));
  for (std::size_t j = 0; j < others.size(); ++j)
    d.col(static_cast<Index>(j)) = (unit_[points_[others[j]]] - unit_[centre_]) / radius_;
  const Eigen::JacobiSVD<Mat> svd(d, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues().minCoeff() >= poised_threshold) return -1;
  // The point contributing most to the weakest direction.
  const Vec v = svd.matrixV().col(svd.matrixV().cols() - 1);
  Index j = 0;
  v.cwiseAbs().maxCoeff(&j);
  return static_cast<long>(others[static_cast<std::size_t>(j)]);
}

Vec Solver::geometry_point(long drop) const {
  std::vector<Vec> keep;
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (points_[i] != centre_ && static_cast<long>(i) != drop) keep.push_back(unit_[points_[i]] - unit_[centre_]);
  Vec q;
  if (keep.empty()) {
    q = Vec::Unit(n_, 0);
  } else {
    Mat d(n_, static_cast<Index>(keep.size()));
    for (std::size_t j = 0; j < keep.size(); ++j) d.col(static_cast<Index>(j)) = keep[j];
    const Eigen::JacobiSVD<Mat> svd(d, Eigen::ComputeFullU);
    // Left singular vector of the smallest (or missing) singular value: the direction the
    // kept displacements do not span.
    q = svd.matrixU().col(n_ - 1);
  }
  Mat dir(n_, 1);
  dir.col(0) = q;
  return points_along(unit_[centre_], dir, radius_).front();
}

void Solver::restart() {
  // A random rotation of the coordinate directions (seeded), so a restart samples new directions.
  std::normal_distribution<double> normal(0.0, 1.0);
  Mat a(n_, n_);
  for (Index i = 0; i < n_; ++i)
    for (Index j = 0; j < n_; ++j) a(i, j) = normal(rng_);
  const Mat q = a.householderQr().householderQ();
  radius_ = o_.initial_radius;
  const auto idx = evaluate(points_along(unit_[centre_], q, radius_));
  points_ = idx;
  if (std::find(points_.begin(), points_.end(), centre_) == points_.end()) points_.push_back(centre_);
  trim_points();
}

LeastSquaresResult Solver::run() {
  if (o_.max_evaluations < static_cast<int>(n_) + 1)
    throw std::invalid_argument("max_evaluations must be at least the number of parameters + 1");
  radius_ = std::min(o_.initial_radius, max_radius);
  const Vec u0 = space_.start_unit();
  std::vector<Vec> first{u0};
  const auto around = points_along(u0, Mat::Identity(n_, n_), radius_);
  first.insert(first.end(), around.begin(), around.end());
  points_ = evaluate(first);
  int restarts = 0;
  while (true) {
    if (!ok(centre_)) {
      result_.stop_reason = "no evaluation succeeded";
      break;
    }
    if (f(centre_) <= o_.stop_objective) {
      result_.stop_reason = "objective reached";
      break;
    }
    if (radius_ < o_.min_radius) {
      if (restarts < o_.max_restarts && left() >= static_cast<int>(n_) + 1) {
        ++restarts;
        restart();
        continue;
      }
      result_.stop_reason = "converged (trust radius below min_radius)";
      break;
    }
    if (left() <= 0) {
      result_.stop_reason = "max_evaluations reached";
      break;
    }
    trim_points();
    const std::size_t c = centre_;
    const Vec& r = result_.history[c].residuals;
    const Mat jac = model_jacobian();
    const Vec s = box_trust_step(jac, r, unit_[c], radius_);
    const double predicted = r.squaredNorm() - (r + jac * s).squaredNorm();
    if (!(predicted > 1e-14 * std::max(r.squaredNorm(), 1e-300)) || s.norm() < 1e-3 * radius_) {
      // No predicted progress: the model is poor (geometry) or the centre is optimal at this scale.
      const long bad = bad_point();
      if (bad == -1) {
        radius_ *= shrink;
      } else {
        const auto k = evaluate({geometry_point(bad)}).front();
        if (bad >= 0) points_.erase(points_.begin() + bad);
        points_.push_back(k);
      }
      continue;
    }
    const auto k = evaluate({Vec(unit_[c] + s)}).front();
    points_.push_back(k);
    const double rho = ok(k) ? (f(c) - f(k)) / predicted : -infinity;
    if (rho >= eta_expand) radius_ = std::min(max_radius, std::max(radius_, expand * s.norm()));
    else if (rho >= eta_accept) radius_ = std::max(shrink * radius_, s.norm());
    trim_points();
    if (rho < eta_accept && left() > 0) {
      const long bad = bad_point();
      if (bad == -1) {
        radius_ *= shrink;
      } else {
        const auto g = evaluate({geometry_point(bad)}).front();
        if (bad >= 0) points_.erase(points_.begin() + bad);
        points_.push_back(g);
      }
    }
  }
  finish();
  return result_;
}

void Solver::finish() {
  result_.best_index = centre_;
  const Evaluation& best = result_.history[centre_];
  result_.best = best.x;
  result_.objective = best.objective;
  result_.residuals = best.residuals;
  if (!best.ok) return;
  // Jacobian for the covariance: a linear regression (with intercept, to average noise) over the
  // points near the best one; at least the n + 1 nearest.
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t k = 0; k < result_.history.size(); ++k)
    if (ok(k)) near.emplace_back((unit_[k] - unit_[centre_]).norm(), k);
  std::sort(near.begin(), near.end());
  std::size_t count = 0;
  while (count < near.size() && (count < static_cast<std::size_t>(n_) + 1 || near[count].first <= jacobian_radius))
    ++count;
  Mat a(static_cast<Index>(count), n_ + 1);
  Mat y(static_cast<Index>(count), m_);
  for (std::size_t i = 0; i < count; ++i) {
    const auto k = near[i].second;
    a(static_cast<Index>(i), 0) = 1.0;
    a.row(static_cast<Index>(i)).tail(n_) = (unit_[k] - unit_[centre_]).transpose();
    y.row(static_cast<Index>(i)) = result_.history[k].residuals.transpose();
  }
  const Mat coef = a.completeOrthogonalDecomposition().solve(y);  // (n + 1) x m
  const Mat jac_unit = coef.bottomRows(n_).transpose();
  const Vec dxdu = space_.scale_at(unit_[centre_]);
  result_.jacobian = jac_unit * dxdu.cwiseInverse().asDiagonal();
  const Index dof = m_ - n_;
  result_.residual_variance =
      o_.scale == ResidualScale::estimated && dof > 0 ? best.objective / static_cast<double>(dof) : 1.0;
  result_.covariance = linearised_covariance(result_.jacobian, result_.residual_variance);
  result_.standard_error = result_.covariance.diagonal().cwiseSqrt();
}

}  // namespace

Eigen::MatrixXd linearised_covariance(const Eigen::MatrixXd& jacobian, double residual_variance) {
  const Mat h = jacobian.transpose() * jacobian;
  const Eigen::SelfAdjointEigenSolver<Mat> eig(h);
  const Vec lambda = eig.eigenvalues();
  const Mat& v = eig.eigenvectors();
  const double cut = 1e-12 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  Mat cov = Mat::Zero(h.rows(), h.cols());
  std::vector<Index> null;
  for (Index j = 0; j < lambda.size(); ++j) {
    if (lambda[j] > cut) cov += residual_variance / lambda[j] * v.col(j) * v.col(j).transpose();
    else null.push_back(j);
  }
  // A direction the residuals do not see: every parameter with a component along it is unknown.
  for (const Index j : null)
    for (Index i = 0; i < h.rows(); ++i)
      if (std::abs(v(i, j)) > 1e-8) cov(i, i) = infinity;
  return cov;
}

LeastSquaresResult minimize_least_squares(const ParameterSpace& space, const BatchResidualFunction& residuals,
                                          const LeastSquaresOptions& options, const EvaluationObserver& observer) {
  Solver solver(space, residuals, options, observer);
  return solver.run();
}

LeastSquaresResult minimize_least_squares(const ParameterSpace& space, const ResidualFunction& residuals,
                                          const LeastSquaresOptions& options, const EvaluationObserver& observer) {
  const BatchResidualFunction batch = [&](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Eigen::VectorXd> out;
    for (const auto& x : xs) out.push_back(residuals(x));
    return out;
  };
  return minimize_least_squares(space, batch, options, observer);
}

}  // namespace ballast::optimize
