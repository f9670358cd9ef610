#include "io/report/report.hpp"

#include "io/report/breakage_tables.hpp"
#include "io/report/report_sink.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ballast::io::report {
namespace fs = std::filesystem;

std::string fmt(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void ReportSink::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  auto row = [&](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += " " + c + " |";
    line(s);
  };
  row(header);
  std::string sep = "|";
  for (std::size_t k = 0; k < header.size(); ++k) sep += " --- |";
  line(sep);
  for (const auto& r : rows) row(r);
  line();
}

void ReportSink::csv(const std::string& name, const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
  const fs::path file = dir_ / (name + ".csv");
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) throw std::runtime_error(file.string() + ": cannot open for writing");
  auto put = [&](const std::vector<std::string>& cells) {
    for (std::size_t k = 0; k < cells.size(); ++k) {
      std::string c = cells[k];
      std::replace(c.begin(), c.end(), ',', ';');  // the files are read without quoting
      std::fprintf(f, "%s%s", k ? "," : "", c.c_str());
    }
    std::fputc('\n', f);
  };
  put(header);
  for (const auto& r : rows) put(r);
  if (std::fclose(f) != 0) throw std::runtime_error(file.string() + ": write failed");
  summary_.files.push_back(file);
  line("Table: [" + name + ".csv](" + name + ".csv)");
  line();
}

void ReportSink::figure(const std::string& name, const Plot& plot) {
  const fs::path file = dir_ / (name + ".png");
  write_png(file, render_plot(plot));
  summary_.files.push_back(file);
  line("![" + plot.title + "](" + name + ".png)");
  line();
}

void ReportSink::file(const std::string& name, const std::string& what) {
  summary_.files.push_back(dir_ / name);
  line("- [" + name + "](" + name + "): " + what);
}

void ReportSink::finish() {
  const fs::path file = dir_ / "report.md";
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) throw std::runtime_error(file.string() + ": cannot open for writing");
  const bool ok = std::fputs(md_.c_str(), f) >= 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error(file.string() + ": write failed");
  summary_.files.push_back(file);
}

namespace {

/// Breaks with step in (from, to].
std::vector<BreakRecord> breaks_between(const std::vector<BreakRecord>& all, std::int64_t from, std::int64_t to) {
  std::vector<BreakRecord> out;
  for (const auto& b : all)
    if (b.step > from && b.step <= to) out.push_back(b);
  return out;
}

std::vector<std::string> stats_row(const std::string& phase, const BreakStats& s) {
  return {phase, s.label, std::to_string(s.count), fixed(s.mean_sigma * 1e-3, 1), fixed(s.mean_tau * 1e-3, 1),
          fixed(s.mean_strength * 1e-3, 1), fixed(s.mean_diameter * 1e3, 3),
          s.indexed > 0 ? fixed(s.mean_point_load_index * 1e-3, 1) : std::string("n/a")};
}

const std::vector<std::string> stats_header = {"phase", "group", "breakages", "mean sigma (kPa)", "mean tau (kPa)",
                                               "mean failure strength max(sigma; tau) (kPa)", "mean breakage diameter (mm)",
                                               "mean point-load index P/D^2 at break (kPa)"};
const std::vector<std::string> stats_columns = {"phase", "group", "breakages", "mean_sigma_kPa", "mean_tau_kPa",
                                                "mean_strength_kPa", "mean_diameter_mm", "mean_point_load_index_kPa"};

void monotonic_section(const RunContext& run, const std::vector<BreakRecord>& breaks, ReportSink& out) {
  out.line("## 1. Sleeper stress vs settlement (monotonic)");
  out.line();
  const LoadCurve c = load_curve(run.timeseries, run.monotonic, run.options.sleeper, run.area);
  if (run.monotonic.empty() || c.size() == 0) {
    out.line("The run has no monotonic loading stage" + (run.monotonic.empty() ? std::string() : " rows ('" + run.monotonic + "')") + ": skipped.");
    out.line();
    return;
  }
  ReportSummary& sum = out.summary();
  sum.monotonic_rows = c.size();
  const Stiffness k = normal_stiffness(c.settlement, c.stress, run.options.last_fraction);
  sum.stiffness = k;
  std::vector<std::int64_t> steps;
  for (const auto& b : breaks) steps.push_back(b.step);
  std::vector<std::vector<std::string>> rows;
  std::vector<double> sx, sy, bx, by;
  for (std::size_t r = 0; r < c.size(); ++r) {
    const std::int64_t n = count_in(steps, c.step.front(), c.step[r]);
    rows.push_back({std::to_string(c.step[r]), fmt(c.time[r], 8), fixed(c.settlement[r] * 1e3, 4), fixed(c.stress[r] * 1e-3, 3), std::to_string(n)});
    sx.push_back(c.settlement[r] * 1e3);
    sy.push_back(c.stress[r] * 1e-3);
    bx.push_back(c.settlement[r] * 1e3);
    by.push_back(static_cast<double>(n));
  }
  sum.breaks_monotonic = count_in(steps, c.step.front(), c.step.back());
  out.line("Stage '" + run.monotonic + "', " + std::to_string(c.size()) + " rows; settlement = the sleeper's downward travel since the stage's first row; stress = its vertical contact force / " + fmt(run.area) + " m^2.");
  out.line();
  out.csv("monotonic", {"step", "time_s", "settlement_mm", "stress_kPa", "breakages"}, rows);
  // kPa/mm = 1e-6 Pa/m.
  std::vector<std::vector<std::string>> ks = {
      {"seed: stress / settlement at the end", fixed(k.seed * 1e-6, 3), "at " + fixed(k.settlement_end * 1e3, 3) + " mm; " + fixed(k.stress_end * 1e-3, 2) + " kPa"},
      {"secant over the last part", fixed(k.secant_last * 1e-6, 3), "from " + fixed(k.from_settlement * 1e3, 3) + " mm to the end"},
      {"tangent: least-squares slope over the last part", fixed(k.tangent_fit * 1e-6, 3), std::to_string(k.fit_points) + " rows"}};
  if (!k.valid) out.line("The sleeper did not settle (final settlement <= 0): no stiffness.");
  out.table({"normal stiffness", "kPa/mm", "over"}, ks);
  out.csv("stiffness", {"measure", "kPa_per_mm", "over"}, ks);
  out.line("Seed 002: 19.7 / 21.6 / 22.5 / 24.6 kPa/mm for Tests 1-4 (stress / settlement at 45 mm).");
  out.line();
  Plot p;
  p.title = "Sleeper stress vs settlement (" + run.monotonic + ")";
  p.x_label = "settlement (mm)";
  p.y_label = "stress (kPa)";
  Series s;
  s.label = "run";
  s.x = sx;
  s.y = sy;
  p.series.push_back(s);
  if (k.valid) {
    Series seed;
    seed.label = "normal stiffness (stress / settlement at the end)";
    seed.color = {214, 39, 40};
    seed.line_width = 1;
    seed.x = {0.0, k.settlement_end * 1e3};
    seed.y = {0.0, k.stress_end * 1e-3};
    p.series.push_back(seed);
  }
  out.figure("stress_settlement", p);

  out.line("## 2. Breakages vs settlement (monotonic)");
  out.line();
  Plot q;
  q.title = "Bond breakages vs settlement (" + run.monotonic + ")";
  q.x_label = "settlement (mm)";
  q.y_label = "breakages";
  Series b;
  b.x = bx;
  b.y = by;
  b.color = {44, 160, 44};
  q.series.push_back(b);
  out.figure("breakages_settlement", q);
}

void cyclic_section(const RunContext& run, const std::vector<BreakRecord>& breaks, ReportSink& out) {
  out.line("## 3. Settlement vs number of cycles (cyclic)");
  out.line();
  const LoadCurve c = load_curve(run.timeseries, run.cyclic, run.options.sleeper, run.area);
  if (run.cyclic.empty() || c.size() == 0) {
    out.line("The run has no cyclic loading stage" + (run.cyclic.empty() ? std::string() : " rows ('" + run.cyclic + "')") + ": skipped.");
    out.line();
    return;
  }
  const std::vector<CycleRow> cycles = cycle_minima(c, run.cyclic_frequency);
  std::vector<std::int64_t> steps;
  for (const auto& b : breaks) steps.push_back(b.step);
  out.summary().cycles = cycles.size();
  out.summary().breaks_cyclic = count_in(steps, c.step.front(), c.step.back());
  const double t0 = c.time.front(), period = 1.0 / run.cyclic_frequency;
  std::vector<std::vector<std::string>> rows;
  std::vector<double> nx, sy, by;
  for (const auto& r : cycles) {
    // Breaks up to the end of cycle N (by time, as the cycle is defined in time).
    const double end = t0 + r.cycle * period;
    std::int64_t n = 0;
    for (const auto& b : breaks) n += b.step > c.step.front() && b.time <= end * (1.0 + 1e-12) ? 1 : 0;
    rows.push_back({std::to_string(r.cycle), std::to_string(r.step), fmt(r.time, 8), fixed(r.settlement * 1e3, 4), fixed(r.stress_min * 1e-3, 3), std::to_string(n)});
    nx.push_back(r.cycle);
    sy.push_back(r.settlement * 1e3);
    by.push_back(static_cast<double>(n));
  }
  out.line("Stage '" + run.cyclic + "', cycle period 1 / " + fmt(run.cyclic_frequency) + " Hz = " + fmt(period) + " s from the stage's first row; " +
           std::to_string(cycles.size()) + " complete cycles. Permanent settlement = the settlement (from the stage start) at the row of lowest sleeper stress in each cycle.");
  out.line();
  if (cycles.empty()) out.line("No complete cycle in the rows.");
  out.csv("cyclic", {"cycle", "step", "time_s", "settlement_mm", "stress_min_kPa", "breakages"}, rows);
  Plot p;
  p.title = "Permanent settlement vs N (" + run.cyclic + ")";
  p.x_label = "number of cycles N";
  p.y_label = "settlement (mm)";
  p.log_x = true;
  Series s;
  s.x = nx;
  s.y = sy;
  s.markers = true;
  p.series.push_back(s);
  out.figure("settlement_cycles", p);
  out.line("## 4. Breakages vs number of cycles");
  out.line();
  Plot q;
  q.title = "Bond breakages vs N (" + run.cyclic + ")";
  q.x_label = "number of cycles N";
  q.y_label = "breakages";
  q.log_x = true;
  Series b;
  b.x = nx;
  b.y = by;
  b.markers = true;
  b.color = {44, 160, 44};
  q.series.push_back(b);
  out.figure("breakages_cycles", q);
}

/// First and last step of a stage's rows (or nothing).
bool stage_steps(const CsvTable& ts, const std::string& stage, std::int64_t& first, std::int64_t& last) {
  bool found = false;
  for (std::size_t r = 0; r < ts.rows(); ++r) {
    if (stage.empty() || ts.text(r, "stage") != stage) continue;
    const auto s = static_cast<std::int64_t>(ts.number(r, "step"));
    if (!found) first = s;
    last = s;
    found = true;
  }
  return found;
}

void breakage_section(const RunContext& run, const std::vector<BreakRecord>& breaks, ReportSink& out) {
  out.line("## 5. Breakages by layer and by shape");
  out.line();
  if (!run.breaks) {
    out.line("No breaks.csv in the run (output.breaks off): skipped.");
    out.line();
    return;
  }
  out.line("Layer = height of the broken bond's centre above the floor (z = " + fmt(run.floor_z) + " m). Failure strength = max(sigma, tau) of each break: the bond stress that reached its strength (sigma for tension, tau for shear failures); both means are given too. Breakage diameter = 2 x bond radius. Shape = the template of the broken bond's body (bodies.csv). Note: these are bond stresses (MPa scale); the seed's 'failure strength' (~1,000-1,400 kPa) is not defined the same way. Point-load index = P / D^2 with P the largest normal force another body or a wall pressed on the broken body with at the step of the break (breaks.csv body_load) and D its enclosing-sphere diameter (bodies.csv size): the reading of the point-load calibration (scenarios/calibration), taken inside the packing; 'n/a' for runs whose breaks.csv predates it.");
  out.line();
  std::vector<std::pair<std::string, std::vector<BreakRecord>>> phases = {{"whole run", breaks}};
  std::int64_t a = 0, b = 0;
  if (stage_steps(run.timeseries, run.monotonic, a, b)) phases.emplace_back(run.monotonic, breaks_between(breaks, a, b));
  if (stage_steps(run.timeseries, run.cyclic, a, b)) phases.emplace_back(run.cyclic, breaks_between(breaks, a, b));
  std::vector<std::vector<std::string>> layer_rows, shape_rows;
  const auto templates = run.template_of();
  for (const auto& [phase, list] : phases) {
    for (const auto& s : by_layer(list, run.floor_z, run.options.layers)) layer_rows.push_back(stats_row(phase, s));
    for (const auto& s : by_template(list, templates)) shape_rows.push_back(stats_row(phase, s));
  }
  if (templates.empty()) out.line("No bodies.csv in the run (written by runs since the report was added): every break's shape is 'unknown'.");
  out.line("By layer (mm above the floor):");
  out.line();
  out.table(stats_header, layer_rows);
  out.csv("breakages_by_layer", stats_columns, layer_rows);
  out.line("By shape (template):");
  out.line();
  out.table(stats_header, shape_rows);
  out.csv("breakages_by_shape", stats_columns, shape_rows);
}

void porosity_section(const RunContext& run, ReportSink& out) {
  out.line("## 6. Porosity per stage");
  out.line();
  if (!run.porosity) {
    out.line("No porosity.csv (the scenario has no output.porosity_spheres): skipped.");
    out.line();
    return;
  }
  const CsvTable& t = *run.porosity;
  std::vector<std::string> cols;
  for (const auto& h : t.header())
    if (h.rfind("porosity_", 0) == 0 && h != "porosity_mean") cols.push_back(h);
  const bool groups = cols.size() >= 12;
  std::vector<std::string> header = {"stage", "step"};
  header.insert(header.end(), cols.begin(), cols.end());
  header.push_back("mean");
  if (groups) header.insert(header.end(), {"mean of spheres 0-5", "mean of spheres 6-11"});
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::vector<std::string> row = {t.text(r, "stage"), t.text(r, "step")};
    double sum = 0, lo = 0, hi = 0;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const double v = t.number(r, cols[k]);
      row.push_back(fixed(v, 4));
      sum += v;
      (k < 6 ? lo : hi) += k < 12 ? v : 0.0;
    }
    row.push_back(fixed(cols.empty() ? 0.0 : sum / static_cast<double>(cols.size()), 4));
    if (groups) row.insert(row.end(), {fixed(lo / 6.0, 4), fixed(hi / 6.0, 4)});
    rows.push_back(row);
  }
  out.line("Porosity in each measurement sphere at the end of each stage (porosity.csv)." +
           std::string(groups ? " In the chamber scenarios spheres 0-5 are the seed's six 300 mm spheres and 6-11 the 100 mm spheres inside the layer." : ""));
  out.line();
  out.table(header, rows);
  out.csv("porosity", header, rows);
}

}  // namespace

void timeseries_sections(const RunContext& run, ReportSink& out) {
  const std::vector<BreakRecord> all = run.breaks ? break_records(*run.breaks) : std::vector<BreakRecord>{};
  out.summary().breaks_total = static_cast<std::int64_t>(all.size());
  // Ballast breakages: bonds of a generated cluster body (bodies.csv); a geocell's are apart.
  std::vector<BreakRecord> breaks;
  const auto templates = run.template_of();
  for (const auto& b : all)
    if (templates.empty() || templates.count(b.body) != 0) breaks.push_back(b);
  add_point_load_index(breaks, run.size_of());
  out.summary().breaks_ballast = static_cast<std::int64_t>(breaks.size());
  if (breaks.size() < all.size()) {
    out.line("Sections 1-5 count the breakages of ballast bonds (bodies listed in bodies.csv): " + std::to_string(breaks.size()) +
             " of the " + std::to_string(all.size()) + " in breaks.csv; the other " + std::to_string(all.size() - breaks.size()) +
             " (geocell or other bodies) are left out here.");
    out.line();
  }
  monotonic_section(run, breaks, out);
  cyclic_section(run, breaks, out);
  breakage_section(run, breaks, out);
  porosity_section(run, out);
}

ReportSummary write_report(const ReportOptions& options, bool overwrite) {
  const RunContext run = read_run(options);
  ReportSummary summary;
  summary.directory = options.output.empty() ? options.run_dir / "report" : options.output;
  std::error_code ec;
  if (fs::exists(summary.directory, ec) && !fs::is_empty(summary.directory, ec)) {
    if (!overwrite)
      throw std::runtime_error(summary.directory.string() + ": holds an earlier report; pass --overwrite to replace it");
    fs::remove_all(summary.directory, ec);
  }
  fs::create_directories(summary.directory, ec);
  if (ec) throw std::runtime_error(summary.directory.string() + ": cannot create: " + ec.message());
  ReportSink out(summary.directory, summary);
  out.line("# Chamber report: " + run.scenario.name);
  out.line();
  out.line("Run directory `" + options.run_dir.string() + "`; " + std::to_string(run.timeseries.rows()) + " time-series rows, " +
           std::to_string(run.breaks ? run.breaks->rows() : 0) + " break events, " + std::to_string(run.snapshots.size()) +
           " snapshot steps. Sleeper '" + options.sleeper + "', area " + fmt(run.area) + " m^2. Units in the tables as in their headers.");
  out.line();
  for (const auto& n : run.notes) out.line("- " + n);
  if (!run.notes.empty()) out.line();
  timeseries_sections(run, out);
  snapshot_sections(run, out);
  out.finish();
  return summary;
}

}  // namespace ballast::io::report
