#include "io/report/breakage_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ballast::io::report {
namespace {

BreakStats named(const std::string& label) {
  BreakStats s;
  s.label = label;
  return s;
}

}  // namespace

std::vector<BreakRecord> break_records(const CsvTable& t) {
  std::vector<BreakRecord> out(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    BreakRecord& b = out[r];
    b.step = static_cast<std::int64_t>(t.number(r, "step"));
    b.time = t.number(r, "time");
    b.x = t.number(r, "x");
    b.y = t.number(r, "y");
    b.z = t.number(r, "z");
    b.tension = t.text(r, "mode") == "tension";
    b.sigma = t.number(r, "sigma");
    b.tau = t.number(r, "tau");
    b.radius = t.number(r, "bond_radius");
    b.a = static_cast<std::int64_t>(t.number(r, "id_a"));
    b.b = static_cast<std::int64_t>(t.number(r, "id_b"));
    b.body = static_cast<std::int64_t>(t.number(r, "body"));
    if (t.has("body_load")) b.body_load = t.number(r, "body_load");
  }
  return out;
}

void add_point_load_index(std::vector<BreakRecord>& breaks, const std::map<std::int64_t, double>& size_of) {
  for (BreakRecord& b : breaks) {
    const auto it = size_of.find(b.body);
    if (b.body_load < 0.0 || it == size_of.end() || it->second <= 0.0) continue;
    b.point_load_index = b.body_load / (it->second * it->second);
  }
}

void BreakStats::add(const BreakRecord& b) {
  ++count;
  mean_sigma += b.sigma;
  mean_tau += b.tau;
  mean_strength += std::max(b.sigma, b.tau);
  mean_diameter += 2.0 * b.radius;
  if (b.point_load_index >= 0.0) {
    ++indexed;
    mean_point_load_index += b.point_load_index;
  }
}

void BreakStats::finish() {
  if (count == 0) return;
  const double n = static_cast<double>(count);
  mean_sigma /= n;
  mean_tau /= n;
  mean_strength /= n;
  mean_diameter /= n;
  if (indexed > 0) mean_point_load_index /= static_cast<double>(indexed);
}

std::vector<BreakStats> by_layer(const std::vector<BreakRecord>& breaks, double floor_z, const std::vector<double>& edges) {
  std::vector<BreakStats> rows;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    char label[64];
    std::snprintf(label, sizeof label, "%g-%g", edges[k] * 1e3, edges[k + 1] * 1e3);
    rows.push_back(named(label));
  }
  BreakStats outside = named("outside"), all = named("all");
  for (const BreakRecord& b : breaks) {
    const double h = b.z - floor_z;
    all.add(b);
    bool placed = false;
    for (std::size_t k = 0; k + 1 < edges.size() && !placed; ++k)
      if (h >= edges[k] && h < edges[k + 1]) {
        rows[k].add(b);
        placed = true;
      }
    if (!placed) outside.add(b);
  }
  if (outside.count > 0) rows.push_back(outside);
  rows.push_back(all);
  for (auto& r : rows) r.finish();
  return rows;
}

std::vector<BreakStats> by_template(const std::vector<BreakRecord>& breaks, const std::map<std::int64_t, std::string>& template_of) {
  std::map<std::string, BreakStats> groups;
  for (const auto& [body, label] : template_of) groups.try_emplace(label, named(label));
  BreakStats unknown = named("unknown"), all = named("all");
  for (const BreakRecord& b : breaks) {
    all.add(b);
    const auto it = template_of.find(b.body);
    if (it == template_of.end()) unknown.add(b);
    else groups[it->second].add(b);
  }
  std::vector<BreakStats> rows;
  for (auto& [label, s] : groups) rows.push_back(s);
  if (unknown.count > 0) rows.push_back(unknown);
  rows.push_back(all);
  for (auto& r : rows) r.finish();
  return rows;
}

}  // namespace ballast::io::report
