// LOOP.yaml: the measured data, the scenario template and its bindings, the declared parameters
// and the candidate effects of `ballast loop`.

#include "io/input_error.hpp"
#include "io/loop.hpp"
#include "io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace ballast::io {
namespace {

using yaml::Context;
using yaml::MapReader;
using yaml::Range;

std::string element(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::vector<std::string> read_strings(const MapReader& m, std::string_view key) {
  std::vector<std::string> out;
  if (!m.has(key)) return out;
  const std::string path = m.path(key);
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at(key), path, 0);
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(yaml::read_string(m.ctx(), list[i], element(path, i)));
  return out;
}

LoopParameter read_parameter(const MapReader& m, bool effect, bool switched = false) {
  if (effect) m.allow({"key", "lower", "upper", "log", "start", "off", "tied"}, "an effect parameter");
  else m.allow({"key", "lower", "upper", "log", "start", "tied"}, "a parameter");
  LoopParameter p;
  p.key = m.string("key");
  p.lower = m.number("lower", Range::any, "");
  p.upper = m.number("upper", Range::any, "");
  if (!(p.lower < p.upper)) m.fail("upper", "expected upper > lower");
  p.log = m.boolean_or("log", false);
  if (p.log && p.lower <= 0.0) m.fail("lower", "a log-scaled parameter needs lower > 0");
  if (m.has("start")) {
    p.start = m.number("start", Range::any, "");
    if (*p.start < p.lower || *p.start > p.upper) m.fail("start", "expected a start inside [lower, upper]");
  }
  if (effect && !switched) {
    // A parameter effect is absent at 'off'; a switched-in law (set:) is absent when not switched.
    p.off = m.number("off", Range::any, "");
    if (p.off < p.lower || p.off > p.upper) m.fail("off", "expected the 'off' value inside [lower, upper]");
  }
  if (m.has("tied")) {
    const std::string path = m.path("tied");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("tied"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const MapReader t(m.ctx(), list[i], element(path, i));
      t.allow({"key", "ratio"}, "a tied key");
      p.tied.emplace_back(t.string("key"), t.number("ratio", Range::any, ""));
    }
  }
  return p;
}

template <class Read>
void each(const MapReader& top, std::string_view key, std::size_t min_size, Read read) {
  if (!top.has(key)) {
    if (min_size > 0) (void)top.at(key);
    return;
  }
  const std::string path = top.path(key);
  const YAML::Node& list = yaml::require_list(top.ctx(), top.at(key), path, min_size);
  for (std::size_t i = 0; i < list.size(); ++i) read(MapReader(top.ctx(), list[i], element(path, i)), list[i]);
}

void read_data(const MapReader& top, LoopConfig& c) {
  const MapReader m(top.ctx(), top.at("data"), top.path("data"));
  m.allow({"file", "x", "y", "conditions", "where", "sigma", "x_range"}, "the data block");
  c.data = m.ctx().resolve_path(m.string("file"));
  auto& s = c.selection;
  s.key = "data";
  s.x = m.string("x");
  s.y = m.string("y");
  s.conditions = read_strings(m, "conditions");
  if (m.has("where")) {
    const MapReader w(m.ctx(), m.at("where"), m.path("where"));
    // One value or a list of them per column.
    for (const auto& e : w.entries()) {
      auto& values = s.where[e.key];
      if (e.value.IsSequence()) {
        const YAML::Node& list = yaml::require_list(m.ctx(), e.value, w.path(e.key), 1);
        for (std::size_t i = 0; i < list.size(); ++i)
          values.push_back(yaml::read_string(m.ctx(), list[i], element(w.path(e.key), i)));
      } else {
        values.push_back(yaml::read_string(m.ctx(), e.value, w.path(e.key)));
      }
    }
  }
  const MapReader sig(m.ctx(), m.at("sigma"), m.path("sigma"));
  sig.allow({"column", "absolute", "relative"}, "the uncertainty");
  s.sigma_column = sig.string_or("column", "");
  s.sigma_absolute = sig.number_or("absolute", Range::non_negative, "", 0.0);
  s.sigma_relative = sig.number_or("relative", Range::non_negative, "", 0.0);
  if (s.sigma_column.empty() && s.sigma_absolute <= 0.0 && s.sigma_relative <= 0.0)
    sig.fail("", "give a sigma column, an absolute or a relative uncertainty");
  if (m.has("x_range")) {
    const std::string path = m.path("x_range");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("x_range"), path, 2);
    if (list.size() != 2) m.fail("x_range", "expected [lo, hi]");
    s.x_min = yaml::read_number(m.ctx(), list[0], element(path, 0), Range::any, "");
    s.x_max = yaml::read_number(m.ctx(), list[1], element(path, 1), Range::any, "");
    if (!(s.x_min < s.x_max)) m.fail("x_range", "expected lo < hi");
  }
}

LoopConfig parse(const Context& ctx, const YAML::Node& root) {
  const MapReader top(ctx, root, "");
  top.allow({"name", "scenario", "set", "data", "bind", "observable", "parameters", "effects", "holdout",
             "optimizer", "recalibrate", "alpha", "step_fraction"},
            "a loop file");
  LoopConfig c;
  c.file = ctx.file();
  (void)top.string_or("name", "");
  c.scenario = ctx.resolve_path(top.string("scenario"));
  c.overrides = read_strings(top, "set");
  read_data(top, c);
  try {
    (void)scenario_for(c.scenario, c.selection.conditions, std::vector<double>(c.selection.conditions.size(), 0.0));
  } catch (const std::invalid_argument& e) {
    top.fail("scenario", e.what());
  }
  each(top, "bind", 0, [&](const MapReader& m, const YAML::Node&) {
    m.allow({"condition", "key", "scale", "offset", "power"}, "a binding");
    LoopBinding b;
    b.condition = m.string("condition");
    if (std::find(c.selection.conditions.begin(), c.selection.conditions.end(), b.condition) == c.selection.conditions.end())
      m.fail("condition", "'" + b.condition + "' is not one of data.conditions");
    b.key = m.string("key");
    b.scale = m.number_or("scale", Range::any, "", 1.0);
    b.offset = m.number_or("offset", Range::any, "", 0.0);
    b.power = m.number_or("power", Range::any, "", 1.0);
    c.bindings.push_back(b);
  });
  if (top.has("observable")) {
    const MapReader m(ctx, top.at("observable"), top.path("observable"));
    m.allow({"x", "y", "metric", "x_scale", "y_scale"}, "the observable");
    auto& o = c.observable;
    o.metric = m.string_or("metric", "");
    if (!o.metric.empty() && (m.has("x") || m.has("y"))) m.fail("metric", "give either a metric or x and y columns, not both");
    const std::vector<std::string> columns{"step", "time", "displacement", "strain", "force", "stress", "bonds_broken", "cycle"};
    if (m.has("x")) o.x = columns[m.choice("x", columns)];
    if (m.has("y")) o.y = columns[m.choice("y", columns)];
    if (!o.metric.empty()) {
      SpecimenResult names;
      bool known = false;
      for (const auto& [name, v] : names.metrics()) known = known || name == o.metric;
      if (!known) m.fail("metric", "unknown metric '" + o.metric + "' (see the measure block's result.json)");
    }
    o.x_scale = m.number_or("x_scale", Range::any, "", 1.0);
    o.y_scale = m.number_or("y_scale", Range::any, "", 1.0);
  }
  each(top, "parameters", 1, [&](const MapReader& m, const YAML::Node&) { c.parameters.push_back(read_parameter(m, false)); });
  each(top, "effects", 0, [&](const MapReader& m, const YAML::Node&) {
    m.allow({"name", "description", "signature", "set", "parameters"}, "an effect");
    LoopEffect e;
    e.name = m.string("name");
    e.description = m.string_or("description", "");
    e.signature = m.string_or("signature", "");
    e.overrides = read_strings(m, "set");
    each(m, "parameters", 1, [&](const MapReader& pm, const YAML::Node&) {
      e.parameters.push_back(read_parameter(pm, true, !e.overrides.empty()));
    });
    for (const auto& other : c.effects)
      if (other.name == e.name) m.fail("name", "duplicate effect name '" + e.name + "'");
    c.effects.push_back(e);
  });
  each(top, "holdout", 0, [&](const MapReader& m, const YAML::Node&) {
    std::map<std::string, double> match;
    for (const auto& e : m.entries()) {
      if (std::find(c.selection.conditions.begin(), c.selection.conditions.end(), e.key) == c.selection.conditions.end())
        m.fail(e.key, "'" + e.key + "' is not one of data.conditions");
      match[e.key] = yaml::read_number(ctx, e.value, m.path(e.key), Range::any, "");
    }
    c.holdout.push_back(match);
  });
  if (top.has("optimizer")) {
    const MapReader m(ctx, top.at("optimizer"), top.path("optimizer"));
    m.allow({"max_evaluations", "seed"}, "the optimizer");
    c.max_evaluations = static_cast<int>(m.integer_or("max_evaluations", 2, c.max_evaluations));
    c.seed = static_cast<std::uint64_t>(m.integer_or("seed", 0, static_cast<std::int64_t>(c.seed)));
  }
  c.recalibrate = static_cast<int>(top.integer_or("recalibrate", 0, c.recalibrate));
  c.alpha = top.number_or("alpha", Range::open_fraction, "", c.alpha);
  c.step_fraction = top.number_or("step_fraction", Range::open_fraction, "", c.step_fraction);
  return c;
}

}  // namespace

LoopConfig read_loop_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", 0, 0, "cannot open the loop file");
  std::stringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     "invalid YAML: " + e.msg);
  }
  const Context ctx(path, {});
  return parse(ctx, root);
}

}  // namespace ballast::io
