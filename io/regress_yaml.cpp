// The regression suite and references files: YAML -> validated io::RegressSuite / io::References,
// every problem an InputError naming the file, the key and the line.
#include "io/geocell_log.hpp"
#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/regress.hpp"
#include "io/run_hash.hpp"
#include "io/run_output.hpp"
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

YAML::Node load_yaml(const std::string& text, const std::string& file_name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file_name, "", e.mark.is_null() ? 0 : e.mark.line + 1, e.mark.is_null() ? 0 : e.mark.column + 1,
                     "invalid YAML: " + e.msg);
  }
}

/// A case or metric name: it names a directory and a table row.
void check_name(const MapReader& m, const std::string& name) {
  const bool bad = name == "." || name == ".." ||
                   std::any_of(name.begin(), name.end(), [](char c) { return c == '/' || c == ',' || c == '|' || c == ' '; });
  if (bad) m.fail("name", "expected a name without '/', ',', '|' or spaces (it names a directory and a table row)");
}

/// The columns a metric's file will have for this scenario.
std::vector<std::string> file_columns(const spec::Scenario& sc, const std::string& file) {
  const std::size_t porosity = sc.output.porosity_spheres.size();
  if (file == "porosity.csv") {
    std::vector<std::string> out = {"step", "time"};
    for (std::size_t k = 0; k < porosity; ++k) out.push_back("porosity_" + std::to_string(k));
    out.push_back("porosity_mean");
    return out;
  }
  if (file == "geocell.csv") {
    std::vector<std::string> out = geocell_log_columns();
    out.erase(std::find(out.begin(), out.end(), "stage"));
    return out;
  }
  std::vector<std::string> walls;
  for (const auto& w : sc.walls) walls.push_back(w.name);
  std::vector<std::string> out = timeseries_columns(walls, porosity);
  out.erase(std::find(out.begin(), out.end(), "stage"));
  return out;
}

Tolerance read_tolerance(const MapReader& m) {
  m.allow({"relative", "absolute"}, "a tolerance");
  if (!m.has("relative") && !m.has("absolute")) m.fail("relative", "expected relative, absolute or both");
  Tolerance t;
  t.relative = m.number_or("relative", Range::non_negative, "", 0.0);
  t.absolute = m.number_or("absolute", Range::non_negative, "", 0.0);
  return t;
}

RegressMetric read_metric(const MapReader& m, const YAML::Node& node, const spec::Scenario& sc) {
  m.allow({"name", "file", "column", "stage", "at", "minus", "scale", "tolerance"}, "a metric");
  RegressMetric r;
  r.key = m.path();
  r.line = node.Mark().is_null() ? 0 : node.Mark().line + 1;
  r.name = m.string("name");
  check_name(m, r.name);
  const std::vector<std::string> files = {"timeseries.csv", "porosity.csv", "geocell.csv"};
  if (m.has("file")) r.file = files[m.choice("file", files)];
  if (r.file == "porosity.csv" && sc.output.porosity_spheres.empty())
    m.fail("file", "the scenario has no output.porosity_spheres, so its run writes no porosity.csv");
  if (r.file == "geocell.csv" && scenario_geocell_flags(sc).empty())
    m.fail("file", "the scenario has no material named geocell*, so its run writes no geocell.csv");
  r.column = m.string("column");
  const std::vector<std::string> columns = file_columns(sc, r.file);
  if (std::find(columns.begin(), columns.end(), r.column) == columns.end())
    m.fail("column", "no numeric column '" + r.column + "' in this scenario's " + r.file + yaml::suggest(r.column, columns));
  if (m.has("stage")) {
    r.stage = m.string("stage");
    std::vector<std::string> stages;
    for (const auto& st : sc.stages) stages.push_back(st.name);
    if (std::find(stages.begin(), stages.end(), r.stage) == stages.end())
      m.fail("stage", "the scenario has no stage '" + r.stage + "'" + yaml::suggest(r.stage, stages));
  }
  if (m.has("at")) r.at = static_cast<Reduction>(m.choice("at", reduction_names()));
  if (m.has("minus")) r.minus_stage_start = m.choice("minus", {"stage_start"}) == 0;
  r.scale = m.number_or("scale", Range::any, "", 1.0);
  if (r.scale == 0.0) m.fail("scale", "expected a nonzero scale");
  r.tolerance = read_tolerance(MapReader(m.ctx(), m.at("tolerance"), m.path("tolerance")));
  return r;
}

/// Parses the case's scenario, then with its overrides one at a time, so an error names its cause.
spec::Scenario check_scenario(const RegressCase& c, const MapReader& m, const std::vector<YAML::Node>& nodes,
                              const std::vector<std::string>& paths) {
  spec::Scenario sc;
  try {
    sc = parse_scenario(c.scenario_text, c.scenario_file, {});
  } catch (const InputError& e) {
    m.fail("scenario", std::string("the scenario does not parse: ") + e.what());
  }
  std::vector<std::string> applied;
  for (std::size_t i = 0; i < c.overrides.size(); ++i) {
    applied.push_back(c.overrides[i]);
    try {
      sc = parse_scenario(c.scenario_text, c.scenario_file, applied);
    } catch (const InputError& e) {
      m.ctx().fail(nodes[i], paths[i], std::string("the scenario rejects it: ") + e.what());
    }
  }
  return sc;
}

/// Over the scenario text, the content (not the path, which depends on where the suite is run
/// from) of every file it reads, and the overrides.
std::string scenario_hash(const RegressCase& c, const spec::Scenario& sc) {
  std::uint64_t h = fnv1a(c.scenario_text);
  for (const auto& f : referenced_files(sc)) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    h = fnv1a("\n@file\n" + content.str(), h);
  }
  for (const auto& o : c.overrides) h = fnv1a("\n--set " + o, h);
  for (const auto seed : c.seeds) h = fnv1a("\n--seed " + std::to_string(seed), h);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

RegressCase read_case(const MapReader& m) {
  m.allow({"name", "scenario", "set", "seeds", "metrics"}, "a regression case");
  RegressCase c;
  c.name = m.string("name");
  check_name(m, c.name);
  c.scenario_file = m.ctx().resolve_path(m.string("scenario"));
  try {
    c.scenario_text = read_input_text(c.scenario_file, "scenario file");
  } catch (const InputError& e) {
    m.fail("scenario", std::string("cannot read the scenario: ") + e.what());
  }
  std::vector<YAML::Node> nodes;
  std::vector<std::string> paths;
  if (m.has("set")) {
    const std::string path = m.path("set");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("set"), path, 0);
    for (std::size_t i = 0; i < list.size(); ++i) {
      c.overrides.push_back(yaml::read_string(m.ctx(), list[i], element_path(path, i)));
      nodes.push_back(list[i]);
      paths.push_back(element_path(path, i));
    }
  }
  if (m.has("seeds")) {
    const std::string path = m.path("seeds");
    const YAML::Node& list = yaml::require_list(m.ctx(), m.at("seeds"), path, 1);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::int64_t seed = yaml::read_integer(m.ctx(), list[i], element_path(path, i), 0);
      if (std::find(c.seeds.begin(), c.seeds.end(), seed) != c.seeds.end())
        m.ctx().fail(list[i], element_path(path, i), "seed " + std::to_string(seed) + " is listed twice");
      c.seeds.push_back(seed);
    }
  }
  const spec::Scenario sc = check_scenario(c, m, nodes, paths);
  c.scenario_hash = scenario_hash(c, sc);
  const std::string path = m.path("metrics");
  const YAML::Node& list = yaml::require_list(m.ctx(), m.at("metrics"), path, 1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader mm(m.ctx(), list[i], element_path(path, i));
    c.metrics.push_back(read_metric(mm, list[i], sc));
    for (std::size_t j = 0; j + 1 < c.metrics.size(); ++j)
      if (c.metrics[j].name == c.metrics.back().name) mm.fail("name", "duplicate metric name '" + c.metrics[j].name + "'");
  }
  return c;
}

}  // namespace

const std::vector<std::string>& reduction_names() {
  static const std::vector<std::string> names = {"last", "first", "max", "min", "mean", "mean_last_half"};
  return names;
}

RegressSuite parse_regress_suite(const std::string& yaml_text, const std::string& file_name) {
  const YAML::Node root = load_yaml(yaml_text, file_name);
  const Context ctx(file_name, {});
  const MapReader top(ctx, root, "");
  top.allow({"cases", "references"}, "a regression suite");
  RegressSuite s;
  s.file = file_name;
  s.references_file = ctx.resolve_path(top.string("references"));
  const std::string path = top.path("cases");
  const YAML::Node& list = yaml::require_list(ctx, top.at("cases"), path, 1);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader m(ctx, list[i], element_path(path, i));
    s.cases.push_back(read_case(m));
    for (std::size_t j = 0; j + 1 < s.cases.size(); ++j)
      if (s.cases[j].name == s.cases.back().name) m.fail("name", "duplicate case name '" + s.cases[j].name + "'");
  }
  return s;
}

RegressSuite load_regress_suite(const std::string& path) {
  return parse_regress_suite(read_input_text(path, "regression suite"), path);
}

References parse_references(const std::string& yaml_text, const std::string& file_name) {
  const YAML::Node root = load_yaml(yaml_text, file_name);
  const Context ctx(file_name, {});
  const MapReader top(ctx, root, "");
  top.allow({"cases"}, "a references file");
  References refs;
  const std::string path = top.path("cases");
  const YAML::Node& list = yaml::require_list(ctx, top.at("cases"), path, 0);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader m(ctx, list[i], element_path(path, i));
    m.allow({"name", "commit", "date", "ranks", "scenario_hash", "metrics"}, "a case's references");
    CaseReference c;
    c.name = m.string("name");
    if (refs.find(c.name) != nullptr) m.fail("name", "duplicate case '" + c.name + "'");
    c.commit = m.string("commit");
    c.date = m.string("date");
    c.ranks = static_cast<int>(m.integer("ranks", 1));
    c.scenario_hash = m.string_or("scenario_hash", "");
    const std::string mpath = m.path("metrics");
    const YAML::Node& metrics = yaml::require_list(ctx, m.at("metrics"), mpath, 0);
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      const MapReader r(ctx, metrics[k], element_path(mpath, k));
      r.allow({"name", "value", "definition"}, "a metric reference");
      MetricReference mr{r.string("name"), r.number("value", Range::any, ""), r.string_or("definition", "")};
      if (c.find(mr.name) != nullptr) r.fail("name", "duplicate metric '" + mr.name + "'");
      c.metrics.push_back(mr);
    }
    refs.cases.push_back(std::move(c));
  }
  return refs;
}

std::string format_references(const References& refs) {
  std::ostringstream out;
  out << "# Regression references: written by `ballast regress SUITE.yaml --update-references`, not by hand.\n"
         "# Each value has 17 significant digits; commit, date and ranks say where it was made.\n"
         "cases:\n";
  for (const auto& c : refs.cases) {
    out << "  - name: " << c.name << "\n    commit: \"" << c.commit << "\"\n    date: \"" << c.date
        << "\"\n    ranks: " << c.ranks << "\n    scenario_hash: \"" << c.scenario_hash << "\"\n    metrics:\n";
    for (const auto& m : c.metrics) {
      out << "      - {name: " << m.name << ", value: " << exact_number_text(m.value) << ", definition: \"" << m.definition << "\"}\n";
    }
  }
  return out.str();
}

const CaseReference* References::find(const std::string& name) const {
  for (const auto& c : cases)
    if (c.name == name) return &c;
  return nullptr;
}

const MetricReference* CaseReference::find(const std::string& metric) const {
  for (const auto& m : metrics)
    if (m.name == metric) return &m;
  return nullptr;
}

}  // namespace ballast::io
