#include "engine/optimize/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ballast::optimize {

ParameterSpace::ParameterSpace(std::vector<Parameter> parameters) : parameters_(std::move(parameters)) {
  if (parameters_.empty()) throw std::invalid_argument("no parameters to search");
  for (const auto& p : parameters_) {
    if (!(p.upper > p.lower) || !std::isfinite(p.lower) || !std::isfinite(p.upper))
      throw std::invalid_argument("parameter '" + p.name + "': expected finite bounds with upper > lower");
    if (p.log && !(p.lower > 0.0))
      throw std::invalid_argument("parameter '" + p.name + "': a log-scaled parameter needs lower > 0");
    if (p.start && !(*p.start >= p.lower && *p.start <= p.upper))
      throw std::invalid_argument("parameter '" + p.name + "': the start lies outside the bounds");
  }
}

Eigen::VectorXd ParameterSpace::to_unit(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i) {
    const auto& p = parameters_[i];
    const auto k = static_cast<Eigen::Index>(i);
    u[k] = p.log ? std::log(x[k] / p.lower) / std::log(p.upper / p.lower) : (x[k] - p.lower) / (p.upper - p.lower);
  }
  return u;
}

Eigen::VectorXd ParameterSpace::to_physical(const Eigen::VectorXd& u) const {
  Eigen::VectorXd x(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i) {
    const auto& p = parameters_[i];
    const auto k = static_cast<Eigen::Index>(i);
    const double t = std::clamp(u[k], 0.0, 1.0);
    x[k] = p.log ? p.lower * std::pow(p.upper / p.lower, t) : p.lower + t * (p.upper - p.lower);
    // Round-off must not leave the bounds.
    x[k] = std::clamp(x[k], p.lower, p.upper);
  }
  return x;
}

Eigen::VectorXd ParameterSpace::scale_at(const Eigen::VectorXd& u) const {
  const Eigen::VectorXd x = to_physical(u);
  Eigen::VectorXd d(static_cast<Eigen::Index>(size()));
  for (std::size_t i = 0; i < size(); ++i) {
    const auto& p = parameters_[i];
    const auto k = static_cast<Eigen::Index>(i);
    d[k] = p.log ? x[k] * std::log(p.upper / p.lower) : p.upper - p.lower;
  }
  return d;
}

Eigen::VectorXd ParameterSpace::start_unit() const {
  Eigen::VectorXd u = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(size()), 0.5);
  for (std::size_t i = 0; i < size(); ++i) {
    const auto& p = parameters_[i];
    if (!p.start) continue;
    Eigen::VectorXd x = to_physical(u);
    x[static_cast<Eigen::Index>(i)] = *p.start;
    u[static_cast<Eigen::Index>(i)] = to_unit(x)[static_cast<Eigen::Index>(i)];
  }
  return u;
}

}  // namespace ballast::optimize
