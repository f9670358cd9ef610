#include "io/report/run_context.hpp"

#include "engine/scenario/builder.hpp"
#include "io/report/geocell_strain.hpp"
#include "io/scenario_yaml.hpp"

#include <algorithm>
#include <stdexcept>

namespace ballast::io::report {
namespace fs = std::filesystem;

const LinearContactLaw* RunContext::law(MaterialIndex a, MaterialIndex b) const {
  const auto n = scenario.materials.size();
  const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
  if (ua >= n || ub >= n || !laws[ua * n + ub]) return nullptr;
  return &*laws[ua * n + ub];
}

std::map<std::int64_t, std::string> RunContext::template_of() const {
  std::map<std::int64_t, std::string> out;
  if (!bodies) return out;
  for (std::size_t r = 0; r < bodies->rows(); ++r)
    out[static_cast<std::int64_t>(bodies->number(r, "body"))] =
        std::to_string(static_cast<int>(bodies->number(r, "template_index")) + 1) + " (" + bodies->text(r, "template") + ")";
  return out;
}

std::map<std::int64_t, double> RunContext::size_of() const {
  std::map<std::int64_t, double> out;
  if (!bodies) return out;
  for (std::size_t r = 0; r < bodies->rows(); ++r)
    out[static_cast<std::int64_t>(bodies->number(r, "body"))] = bodies->number(r, "size");
  return out;
}

namespace {

std::optional<CsvTable> optional_table(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return CsvTable::read(file);
}

const spec::WallMotion* sleeper_motion(const spec::Stage& st, const std::string& wall) {
  for (const auto& [name, m] : st.wall_motion)
    if (name == wall) return &m;
  return nullptr;
}

}  // namespace

RunContext read_run(const ReportOptions& o) {
  RunContext c;
  c.options = o;
  const fs::path dir = o.run_dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir.string() + ": not a run directory");
  c.timeseries = CsvTable::read(dir / "timeseries.csv");
  c.breaks = optional_table(dir / "breaks.csv");
  c.porosity = optional_table(dir / "porosity.csv");
  c.bodies = optional_table(dir / "bodies.csv");
  c.snapshots = list_snapshots(dir);

  if (!o.scenario_file.empty()) {
    c.scenario = load_scenario(o.scenario_file);
  } else if (!c.snapshots.empty()) {
    const ScenarioSource s = read_scenario_source(c.snapshots.front());
    const std::string name = s.file.empty() ? (dir / "scenario.yaml").string() : s.file;
    c.scenario = parse_scenario(s.text, name, s.overrides);
  } else {
    throw std::runtime_error(dir.string() + ": no snapshots hold the scenario; pass --scenario FILE (the run's scenario file)");
  }
  const spec::Scenario& sc = c.scenario;

  // The sleeper: its area and centre.
  const auto wall = std::find_if(sc.walls.begin(), sc.walls.end(), [&](const spec::Wall& w) { return w.name == o.sleeper; });
  if (wall == sc.walls.end())
    throw std::runtime_error(sc.source_file + ": no wall named '" + o.sleeper + "' (choose it with --sleeper NAME)");
  c.area = o.area.value_or(wall->area);
  if (!(c.area > 0.0))
    throw std::runtime_error(sc.source_file + ": key 'walls." + o.sleeper + ".area': the sleeper needs an area > 0 m^2 for its stress (or pass --area A)");
  if (!c.timeseries.has(o.sleeper + "_fz"))
    throw std::runtime_error((dir / "timeseries.csv").string() + ": no column '" + o.sleeper + "_fz'");
  if (o.section_y) {
    c.section_y = *o.section_y;
  } else if (const auto* box = std::get_if<spec::BoxGeometry>(&wall->geometry)) {
    c.section_y = 0.5 * (box->lo.y() + box->hi.y());
  } else {
    c.section_y = 0.5 * (sc.domain_lo.y() + sc.domain_hi.y());
    c.notes.push_back("The section is centred on the domain (the sleeper is not a box).");
  }
  // The floor.
  if (o.floor_z) {
    c.floor_z = *o.floor_z;
  } else {
    const auto floor = std::find_if(sc.walls.begin(), sc.walls.end(), [](const spec::Wall& w) { return w.name == "floor"; });
    const auto* plane = floor != sc.walls.end() ? std::get_if<spec::PlaneGeometry>(&floor->geometry) : nullptr;
    c.floor_z = plane != nullptr ? plane->point.z() : sc.domain_lo.z();
    if (plane == nullptr) c.notes.push_back("No plane wall named 'floor': layers are measured from the domain's bottom.");
  }
  // The loading stages.
  for (const auto& st : sc.stages) {
    const spec::WallMotion* m = sleeper_motion(st, o.sleeper);
    if (m == nullptr) continue;
    if (c.monotonic.empty() && o.monotonic_stage.empty() && m->kind == spec::WallMotion::Kind::velocity) c.monotonic = st.name;
    if (c.cyclic.empty() && o.cyclic_stage.empty() && (m->kind == spec::WallMotion::Kind::servo || m->kind == spec::WallMotion::Kind::cycle_servo) && m->cyclic_amplitude != 0.0) {
      c.cyclic = st.name;
      c.cyclic_frequency = m->cyclic_frequency;
    }
  }
  if (!o.monotonic_stage.empty()) c.monotonic = o.monotonic_stage;
  if (!o.cyclic_stage.empty()) {
    c.cyclic = o.cyclic_stage;
    const auto st = std::find_if(sc.stages.begin(), sc.stages.end(), [&](const spec::Stage& s) { return s.name == c.cyclic; });
    if (st == sc.stages.end()) throw std::runtime_error(sc.source_file + ": no stage named '" + c.cyclic + "' (--cyclic-stage)");
    const spec::WallMotion* m = sleeper_motion(*st, o.sleeper);
    if (m == nullptr || !(m->cyclic_frequency > 0.0))
      throw std::runtime_error(sc.source_file + ": key 'stages." + c.cyclic + ".wall_motion." + o.sleeper +
                               ".cyclic_frequency': the cyclic stage needs a frequency > 0 Hz");
    c.cyclic_frequency = m->cyclic_frequency;
  }
  // Geocell materials and contact laws.
  const std::size_t nm = sc.materials.size();
  c.geocell.assign(nm, false);
  bool any = false;
  for (std::size_t k = 0; k < nm; ++k) {
    const std::string& name = sc.materials[k].name;
    c.geocell[k] = o.geocell_material.empty() ? is_geocell_material(name) : name == o.geocell_material;
    any = any || c.geocell[k];
  }
  if (!o.geocell_material.empty() && !any)
    throw std::runtime_error(sc.source_file + ": no material named '" + o.geocell_material + "' (--geocell-material)");
  c.laws.assign(nm * nm, std::nullopt);
  auto index = [&](const std::string& name) {
    for (std::size_t k = 0; k < nm; ++k)
      if (sc.materials[k].name == name) return k;
    return nm;
  };
  for (std::size_t k = 0; k < sc.contacts.size(); ++k) {
    const spec::Contact& ct = sc.contacts[k];
    const std::size_t a = index(ct.material_a), b = index(ct.material_b);
    if (a >= nm || b >= nm) continue;
    const LinearContactLaw law = make_contact_law(ct, "contacts[" + std::to_string(k) + "]");
    c.laws[a * nm + b] = law;
    c.laws[b * nm + a] = law;
  }
  return c;
}

}  // namespace ballast::io::report
