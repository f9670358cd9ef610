// The report's sections read from snapshots: fragments and the PSD (5), the geocell (7), and
// the section beneath the sleeper (8).
#include "io/report/fragments.hpp"
#include "io/report/geocell_strain.hpp"
#include "io/report/report_sink.hpp"
#include "io/report/section_view.hpp"
#include "io/report/vtk_writer.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ballast::io::report {
namespace {

void psd_section(const RunContext& run, const SnapshotFrame& last, ReportSink& out) {
  out.line("## 7. Fragments and the final particle size distribution");
  out.line();
  std::vector<bool> ballast(run.geocell.size());
  for (std::size_t k = 0; k < ballast.size(); ++k) ballast[k] = !run.geocell[k];
  const std::vector<Fragment> frags = find_fragments(last.spheres, last.bonds, ballast);
  out.summary().fragments = frags.size();
  const auto templates = run.template_of();
  std::vector<std::vector<std::string>> rows;
  std::vector<double> size, mass;
  std::map<std::int64_t, double> body_mass;
  for (const Fragment& f : frags) {
    const auto t = templates.find(f.body);
    rows.push_back({std::to_string(f.body), t == templates.end() ? "unknown" : t->second, std::to_string(f.spheres),
                    fmt(f.mass, 6), fixed(f.size * 1e3, 3)});
    size.push_back(f.size);
    mass.push_back(f.mass);
    body_mass[f.body] += f.mass;
  }
  // Initial grading: each body whole, at the size the generator drew for it (bodies.csv).
  std::vector<double> size0, mass0;
  if (run.bodies) {
    for (std::size_t r = 0; r < run.bodies->rows(); ++r) {
      const auto body = static_cast<std::int64_t>(run.bodies->number(r, "body"));
      const auto m = body_mass.find(body);
      if (m == body_mass.end()) continue;
      size0.push_back(run.bodies->number(r, "graded_size"));
      mass0.push_back(m->second);
    }
  }
  const std::vector<double>& sieves = run.options.sieves;
  const std::vector<double> initial = percent_passing(size0, mass0, sieves), final_psd = percent_passing(size, mass, sieves);
  out.summary().psd_initial = initial;
  out.summary().psd_final = final_psd;
  std::int64_t broken_bodies = 0;
  std::map<std::int64_t, int> pieces;
  for (const Fragment& f : frags) ++pieces[f.body];
  for (const auto& [body, n] : pieces) broken_bodies += n > 1 ? 1 : 0;
  out.line("Final snapshot step " + std::to_string(last.step) + ": " + std::to_string(frags.size()) + " fragments of " +
           std::to_string(pieces.size()) + " bodies (" + std::to_string(broken_bodies) +
           " in more than one piece). A fragment = the spheres of one body joined by intact bonds; its size = the intermediate principal extent of its spheres' union (the generator's `sieve` measure; one sphere: its diameter). Percent passing by mass, sizes below the aperture pass. Initial = every body whole at its generated size (bodies.csv).");
  out.line();
  out.csv("fragments", {"body", "template", "spheres", "mass_kg", "size_mm"}, rows);
  std::vector<std::vector<std::string>> psd;
  for (std::size_t k = 0; k < sieves.size(); ++k)
    psd.push_back({fixed(sieves[k] * 1e3, 2), run.bodies ? fixed(initial[k], 1) : "-", fixed(final_psd[k], 1)});
  if (!run.bodies) out.line("No bodies.csv: the initial column is left empty.");
  out.table({"sieve (mm)", "initial % passing", "final % passing"}, psd);
  out.csv("psd", {"sieve_mm", "initial_percent_passing", "final_percent_passing"}, psd);
  out.line("Seed 002 Table 8, Test 1 final: 58: 100, 53: 93, 37.5: 39, 26.5: 12, 19: 6, 13.2: 4, 9.5: 4, 4.75: 2, 1.18: 0.");
  out.line();
  Plot p;
  p.title = "Particle size distribution";
  p.x_label = "sieve size (mm)";
  p.y_label = "percent passing by mass";
  p.log_x = true;
  Series a, b;
  for (const double d : sieves) a.x.push_back(d * 1e3);
  b.x = a.x;
  b.y = final_psd;
  b.label = "final";
  b.markers = true;
  b.color = {214, 39, 40};
  if (run.bodies) {
    a.y = initial;
    a.label = "initial";
    a.markers = true;
    p.series.push_back(a);
  }
  p.series.push_back(b);
  out.figure("psd", p);
}

void geocell_section(const RunContext& run, const SnapshotFrame& last, ReportSink& out) {
  out.line("## 8. Geocell tensile strain and rupture locations");
  out.line();
  const bool any = std::any_of(run.geocell.begin(), run.geocell.end(), [](bool g) { return g; });
  const GeocellStrain g = geocell_strain(last.spheres, last.bonds, run.geocell);
  if (!any || g.spheres == 0) {
    out.line("The run has no geocell (no spheres of a material named geocell*, or of --geocell-material): skipped.");
    out.line();
    return;
  }
  out.summary().geocell = true;
  out.summary().geocell_mean_tensile_strain = g.mean_tensile_strain;
  out.line("Final snapshot step " + std::to_string(last.step) + ". Strain of an intact bond = its normal extension (from the bond state: fn / (kbar A), or un) / (R1 + R2). Seed 002: 9.7 / 8.8 / 12.6 % (monotonic, Tests 2-4).");
  out.line();
  const std::vector<std::vector<std::string>> rows = {
      {"geocell spheres", std::to_string(g.spheres)},
      {"intact / broken geocell bonds", std::to_string(g.bonds_intact) + " / " + std::to_string(g.bonds_broken)},
      {"mean tensile strain (intact bonds in tension, " + std::to_string(g.in_tension) + ")", fixed(100.0 * g.mean_tensile_strain, 3) + " %"},
      {"mean strain (all intact bonds)", fixed(100.0 * g.mean_strain, 3) + " %"},
      {"max strain", fixed(100.0 * g.max_strain, 3) + " %"}};
  out.table({"geocell", "value"}, rows);
  std::vector<std::vector<std::string>> rupt;
  Series s;
  s.line_width = 0;
  s.markers = true;
  s.color = {214, 39, 40};
  for (const Vec3& x : g.ruptures) {
    rupt.push_back({fmt(x.x(), 6), fmt(x.y(), 6), fmt(x.z(), 6)});
    s.x.push_back(x.x() * 1e3);
    s.y.push_back(x.y() * 1e3);
  }
  out.csv("geocell_ruptures", {"x_m", "y_m", "z_m"}, rupt);
  Plot p;
  p.title = "Geocell ruptures (plan view)";
  p.x_label = "x (mm)";
  p.y_label = "y (mm)";
  p.equal_aspect = true;
  p.series.push_back(s);
  out.figure("geocell_ruptures", p);
}

/// The snapshot that starts the loading: the last at or before its first row (the state the
/// loading starts from), else the first after it.
std::size_t loading_snapshot(const RunContext& run) {
  std::int64_t start = -1;
  for (const std::string& stage : {run.monotonic, run.cyclic}) {
    if (stage.empty() || start >= 0) continue;
    for (std::size_t r = 0; r < run.timeseries.rows(); ++r)
      if (run.timeseries.text(r, "stage") == stage) {
        start = static_cast<std::int64_t>(run.timeseries.number(r, "step"));
        break;
      }
  }
  const auto& s = run.snapshots;
  std::size_t pick = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s[k].step <= start) pick = k;
  return pick;
}

void section_section(const RunContext& run, const SnapshotFrame& last, ReportSink& out) {
  out.line("## 9. Displacements and contact force chains beneath the sleeper");
  out.line();
  const double yc = run.section_y, half = run.options.section_half_width;
  const std::size_t k0 = loading_snapshot(run);
  out.line("Section: spheres with |y - " + fmt(yc) + " m| <= " + fmt(half) + " m, drawn in the x-z plane.");
  out.line();
  if (k0 + 1 < run.snapshots.size()) {
    const SnapshotFrame first = read_frame(run.snapshots[k0]);
    const SectionDisplacement d = section_displacement(first, last, yc, half);
    out.summary().section_spheres = d.id.size();
    out.line("Displacements from snapshot step " + std::to_string(first.step) + " (the last at or before the loading start) to step " +
             std::to_string(last.step) + ", " + std::to_string(d.id.size()) + " spheres.");
    out.line();
    write_vtk_points(out.dir() / "displacement_section.vtk", "ballast displacement, section y = " + fmt(yc), d.from,
                     "displacement", d.displacement);
    out.file("displacement_section.vtk", "points at their first position, vector `displacement` (m) and its magnitude");
    out.line();
    double dmax = 0.0;
    for (const Vec3& v : d.displacement) dmax = std::max(dmax, v.norm());
    // Arrows to scale when they are visible, else stretched so the longest is 40 mm.
    const double gain = dmax > 0.0 ? std::max(1.0, 0.04 / dmax) : 1.0;
    Plot p;
    p.title = "Displacement vectors (x" + fmt(gain, 3) + "), max " + fixed(dmax * 1e3, 3) + " mm";
    p.x_label = "x (mm)";
    p.y_label = "z (mm)";
    p.equal_aspect = true;
    for (std::size_t i = 0; i < d.id.size(); ++i) {
      Segment g;
      g.x0 = d.from[i].x() * 1e3;
      g.y0 = d.from[i].z() * 1e3;
      g.x1 = g.x0 + gain * d.displacement[i].x() * 1e3;
      g.y1 = g.y0 + gain * d.displacement[i].z() * 1e3;
      g.color = ramp_color(dmax > 0.0 ? d.displacement[i].norm() / dmax : 0.0);
      g.arrow = true;
      p.segments.push_back(g);
    }
    out.figure("displacement_section", p);
  } else {
    out.line("Displacements need a snapshot at or before the loading start and a later one: skipped.");
    out.line();
  }
  const PairStiffness kn = [&](std::size_t i, std::size_t j) {
    const Particles& s = last.spheres;
    const LinearContactLaw* law = run.law(s.material[i], s.material[j]);
    if (law == nullptr) return 0.0;
    if (!law->acts_between(s.body[i], s.body[j])) return 0.0;
    return law->normal_stiffness(s.radius[i], s.radius[j]);
  };
  const ForceChains c = force_chains(last, yc, half, kn);
  out.summary().force_chain_lines = c.lines.size();
  double fmax = 0.0, fsum = 0.0;
  for (const double f : c.normal_force) {
    fmax = std::max(fmax, f);
    fsum += f;
  }
  out.line("Force chains at step " + std::to_string(last.step) + ": " + std::to_string(c.lines.size()) +
           " sphere-sphere contacts in the section, normal force = kn x elastic overlap (the linear law of the pair; dashpots left out), max " +
           fmt(fmax) + " N, mean " + fmt(c.lines.empty() ? 0.0 : fsum / static_cast<double>(c.lines.size())) + " N.");
  out.line();
  write_vtk_lines(out.dir() / "force_chains.vtk", "ballast contact normal forces, section y = " + fmt(yc), c.points, c.lines,
                  "normal_force", c.normal_force);
  out.file("force_chains.vtk", "lines between touching sphere centres, cell scalar `normal_force` (N)");
  out.line();
  Plot p;
  p.title = "Contact force chains, max " + fmt(fmax, 3) + " N";
  p.x_label = "x (mm)";
  p.y_label = "z (mm)";
  p.equal_aspect = true;
  std::vector<std::size_t> order(c.lines.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return c.normal_force[x] < c.normal_force[y]; });
  for (const std::size_t k : order) {  // strongest last, on top
    const double t = fmax > 0.0 ? c.normal_force[k] / fmax : 0.0;
    Segment g;
    const Vec3& a = c.points[static_cast<std::size_t>(c.lines[k][0])];
    const Vec3& b = c.points[static_cast<std::size_t>(c.lines[k][1])];
    g.x0 = a.x() * 1e3;
    g.y0 = a.z() * 1e3;
    g.x1 = b.x() * 1e3;
    g.y1 = b.z() * 1e3;
    g.color = ramp_color(t);
    g.width = 1 + static_cast<int>(std::lround(5.0 * t));
    p.segments.push_back(g);
  }
  out.figure("force_chains", p);
}

}  // namespace

void snapshot_sections(const RunContext& run, ReportSink& out) {
  if (run.snapshots.empty()) {
    out.line("## 7-9. Fragments, PSD, geocell, section");
    out.line();
    out.line("The run has no snapshots (output.snapshot_every): fragments, the final PSD, the geocell strain and the section views are skipped.");
    out.line();
    return;
  }
  const SnapshotFrame last = read_frame(run.snapshots.back());
  out.summary().snapshot_step = last.step;
  const std::size_t rows = run.timeseries.rows();
  const auto end = rows > 0 ? static_cast<std::int64_t>(run.timeseries.number(rows - 1, "step")) : 0;
  if (last.step < end)
    out.line("Note: the last snapshot is at step " + std::to_string(last.step) + ", the run ended at step " + std::to_string(end) +
             " (the run was cut short after its last snapshot).");
  out.line();
  psd_section(run, last, out);
  geocell_section(run, last, out);
  section_section(run, last, out);
}

}  // namespace ballast::io::report
