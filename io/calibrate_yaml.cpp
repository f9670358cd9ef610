// The calibration file reader: YAML -> validated io::Calibration, every override checked against
// the scenario before anything runs.
#include "io/calibrate.hpp"

#include "engine/scenario/measure.hpp"
#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/scenario_yaml.hpp"
#include "io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ballast::io {
namespace {

using yaml::Context;
using yaml::MapReader;
using yaml::Range;

std::string element_path(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/// Where a calibration value came from, to report a scenario error against the calibration file.
struct Origin {
  YAML::Node node;
  std::string path;
};

CalibrationParameter read_parameter(const MapReader& m, std::vector<Origin>& tied_origins) {
  m.allow({"name", "key", "lower", "upper", "scale", "start", "tied"}, "a parameter");
  CalibrationParameter p;
  p.name = m.string("name");
  p.key = m.string("key");
  p.lower = m.number("lower", Range::any, "");
  p.upper = m.number("upper", Range::any, "");
  if (!(p.upper > p.lower)) m.fail("upper", "expected upper > lower");
  if (m.has("scale")) p.log = m.choice("scale", {"linear", "log"}) == 1;
  if (p.log && !(p.lower > 0.0)) m.fail("lower", "a log-scaled parameter needs lower > 0");
  if (m.has("start")) {
    p.start = m.number("start", Range::any, "");
    if (!(*p.start >= p.lower && *p.start <= p.upper)) m.fail("start", "expected a start inside [lower, upper]");
  }
  if (m.has("tied")) {
    const std::string path = m.path("tied");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("tied"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader t(m.ctx(), list[i], element_path(path, i));
      t.allow({"key", "ratio"}, "a tied key");
      p.tied.push_back({t.string("key"), t.number("ratio", Range::positive, "")});
      tied_origins.push_back({*t.find("key"), t.path("key")});
    }
  }
  return p;
}

CalibrationTarget read_target(const MapReader& m, const std::vector<std::string>& metrics) {
  m.allow({"metric", "value", "tolerance", "absolute_tolerance", "weight"}, "a target");
  CalibrationTarget t;
  t.metric = metrics[m.choice("metric", metrics)];
  t.value = m.number("value", Range::any, "");
  if (m.has("tolerance") && m.has("absolute_tolerance"))
    m.fail("absolute_tolerance", "give either tolerance (relative) or absolute_tolerance, not both");
  t.tolerance = m.number_or("tolerance", Range::positive, "", t.tolerance);
  t.absolute_tolerance = m.opt_number("absolute_tolerance", Range::positive, "");
  if (!t.absolute_tolerance && t.value == 0.0)
    m.fail("value", "a target of 0 needs an absolute_tolerance (a relative one is 0)");
  t.weight = m.number_or("weight", Range::positive, "", 1.0);
  return t;
}

void read_optimizer(const MapReader& top, Calibration& c) {
  auto& o = c.optimizer;
  o.max_evaluations = 30;
  o.initial_radius = 0.1;
  o.min_radius = 0.01;  // below this the noise of a DEM response dominates its model
  o.max_restarts = 0;
  if (!top.has("optimizer")) return;
  const MapReader m(top.ctx(), top.at("optimizer"), top.path("optimizer"));
  m.allow({"max_evaluations", "seed", "initial_radius", "min_radius", "restarts", "stop_within", "jacobian_radius"},
          "the optimizer");
  const auto n = static_cast<std::int64_t>(c.parameters.size());
  o.max_evaluations = static_cast<int>(m.integer_or("max_evaluations", n + 1, o.max_evaluations));
  o.seed = static_cast<std::uint64_t>(m.integer_or("seed", 0, 1));
  o.initial_radius = m.number_or("initial_radius", Range::positive, "", o.initial_radius);
  if (o.initial_radius > 0.5) m.fail("initial_radius", "expected at most 0.5 (a fraction of each parameter's range)");
  o.min_radius = m.number_or("min_radius", Range::positive, "", o.min_radius);
  if (o.min_radius >= o.initial_radius) m.fail("min_radius", "expected min_radius < initial_radius");
  o.max_restarts = static_cast<int>(m.integer_or("restarts", 0, o.max_restarts));
  o.jacobian_radius = m.number_or("jacobian_radius", Range::positive, "", o.jacobian_radius);
  // Every target within stop_within tolerances: |r|^2 <= stop_within^2 is sufficient.
  const double within = m.number_or("stop_within", Range::non_negative, "", 0.0);
  o.stop_objective = within * within;
}

// Parses the scenario with `overrides`; a scenario error is rethrown at the calibration's `origin`.
spec::Scenario check_scenario(const Calibration& c, const std::vector<std::string>& overrides, const Context& ctx,
                              const Origin& origin) {
  try {
    return parse_scenario(c.scenario_text, c.scenario_file, overrides);
  } catch (const InputError& e) {
    ctx.fail(origin.node, origin.path, std::string("the scenario rejects it: ") + e.what());
  }
}

Calibration read_calibration(const Context& ctx, const YAML::Node& root) {
  const MapReader top(ctx, root, "");
  top.allow({"name", "scenario", "set", "parameters", "targets", "optimizer", "output"}, "a calibration");
  Calibration c;
  c.file = ctx.file();
  c.name = top.string("name");
  c.scenario_file = ctx.resolve_path(top.string("scenario"));
  try {
    c.scenario_text = read_input_text(c.scenario_file, "scenario file");
  } catch (const InputError& e) {
    top.fail("scenario", std::string("cannot read the scenario: ") + e.what());
  }
  std::vector<Origin> fixed_origins;
  if (top.has("set")) {
    const std::string path = top.path("set");
    const YAML::Node& list = yaml::require_list(ctx, top.at("set"), path, 0);
    for (std::size_t i = 0; i < list.size(); ++i) {
      c.fixed.push_back(yaml::read_string(ctx, list[i], element_path(path, i)));
      fixed_origins.push_back({list[i], element_path(path, i)});
    }
  }
  std::vector<Origin> key_origins;
  std::vector<std::vector<Origin>> tied_origins;
  {
    const std::string path = top.path("parameters");
    const YAML::Node& list = yaml::require_list(ctx, top.at("parameters"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader m(ctx, list[i], element_path(path, i));
      tied_origins.emplace_back();
      c.parameters.push_back(read_parameter(m, tied_origins.back()));
      key_origins.push_back({*m.find("key"), m.path("key")});
      for (std::size_t j = 0; j + 1 < c.parameters.size(); ++j) {
        if (c.parameters[j].name == c.parameters.back().name)
          m.fail("name", "duplicate parameter name '" + c.parameters.back().name + "'");
      }
    }
  }
  // Every key is set by one parameter only.
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    auto claim = [&](const std::string& key, const Origin& at) {
      if (std::find(keys.begin(), keys.end(), key) != keys.end())
        ctx.fail(at.node, at.path, "the key '" + key + "' is already set by another parameter or tie");
      keys.push_back(key);
    };
    claim(c.parameters[i].key, key_origins[i]);
    for (std::size_t j = 0; j < c.parameters[i].tied.size(); ++j) claim(c.parameters[i].tied[j].key, tied_origins[i][j]);
  }
  const std::vector<std::string> metrics = metric_names();
  {
    const std::string path = top.path("targets");
    const YAML::Node& list = yaml::require_list(ctx, top.at("targets"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i)
      c.targets.push_back(read_target(MapReader(ctx, list[i], element_path(path, i)), metrics));
  }
  read_optimizer(top, c);
  c.output = top.string_or("output", "out/" + c.name);

  // Each override against the scenario, in the order an evaluation applies them, so an error
  // names the calibration key that caused it.
  std::vector<std::string> applied;
  for (std::size_t i = 0; i < c.fixed.size(); ++i) {
    applied.push_back(c.fixed[i]);
    check_scenario(c, applied, ctx, fixed_origins[i]);
  }
  const optimize::ParameterSpace space = parameter_space(c);
  const Eigen::VectorXd x0 = space.to_physical(space.start_unit());
  spec::Scenario last;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const auto& p = c.parameters[i];
    const double v = x0[static_cast<Eigen::Index>(i)];
    applied.push_back(p.key + "=" + exact_number_text(v));
    last = check_scenario(c, applied, ctx, key_origins[i]);
    for (std::size_t j = 0; j < p.tied.size(); ++j) {
      applied.push_back(p.tied[j].key + "=" + exact_number_text(p.tied[j].ratio * v));
      last = check_scenario(c, applied, ctx, tied_origins[i][j]);
    }
  }
  if (!last.measure)
    top.fail("scenario", "the scenario " + c.scenario_file +
                             " has no measure block, so its runs report no metrics to calibrate against");
  return c;
}

}  // namespace

optimize::ParameterSpace parameter_space(const Calibration& c) {
  std::vector<optimize::Parameter> ps;
  for (const auto& p : c.parameters) ps.push_back({p.name, p.lower, p.upper, p.log, p.start});
  return optimize::ParameterSpace(ps);
}

std::vector<std::string> metric_names() {
  std::vector<std::string> out;
  for (const auto& [name, value] : SpecimenResult{}.metrics()) out.push_back(name);
  return out;
}

double CalibrationTarget::residual(double achieved) const {
  const double unit = absolute_tolerance ? *absolute_tolerance : tolerance * std::abs(value);
  return weight * (achieved - value) / unit;
}

Calibration parse_calibration(const std::string& yaml_text, const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, "", e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     "invalid YAML: " + e.msg);
  }
  const Context ctx(file_name, {});
  return read_calibration(ctx, root);
}

Calibration load_calibration(const std::string& path) {
  return parse_calibration(read_input_text(path, "calibration file"), path);
}

std::vector<std::string> evaluation_overrides(const Calibration& c, const Eigen::VectorXd& x) {
  std::vector<std::string> out = c.fixed;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const auto& p = c.parameters[i];
    const double v = x[static_cast<Eigen::Index>(i)];
    out.push_back(p.key + "=" + exact_number_text(v));
    for (const auto& t : p.tied) out.push_back(t.key + "=" + exact_number_text(t.ratio * v));
  }
  return out;
}

}  // namespace ballast::io
