#pragma once
// Bounded parameters and their map to the unit cube the optimiser works in: linear, or
// logarithmic for parameters that span orders of magnitude (moduli, strengths).

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace ballast::optimize {

/// One searched parameter: name, bounds, scale and an optional start.
struct Parameter {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
  bool log = false;             ///< search log(x) (needs lower > 0)
  std::optional<double> start;  ///< default: the middle of the (log-)range
};

/// The map between physical values x and unit-cube coordinates u in [0, 1]^n.
class ParameterSpace {
 public:
  /// Throws std::invalid_argument for empty or inverted bounds, or log bounds <= 0.
  explicit ParameterSpace(std::vector<Parameter> parameters);

  [[nodiscard]] std::size_t size() const { return parameters_.size(); }
  [[nodiscard]] const std::vector<Parameter>& parameters() const { return parameters_; }
  [[nodiscard]] Eigen::VectorXd to_unit(const Eigen::VectorXd& x) const;
  [[nodiscard]] Eigen::VectorXd to_physical(const Eigen::VectorXd& u) const;
  /// dx_i/du_i at u (the map is separable, so the Jacobian is diagonal).
  [[nodiscard]] Eigen::VectorXd scale_at(const Eigen::VectorXd& u) const;
  /// The start point in unit coordinates.
  [[nodiscard]] Eigen::VectorXd start_unit() const;

 private:
  std::vector<Parameter> parameters_;
};

}  // namespace ballast::optimize
