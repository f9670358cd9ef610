#include "io/geocell_log.hpp"

#include "io/run_output.hpp"

#include <algorithm>
#include <limits>
#include <span>

namespace ballast::io {

std::vector<bool> geocell_material_flags(const std::vector<std::string>& material_names) {
  std::vector<bool> out(material_names.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = report::is_geocell_material(material_names[k]);
  return out;
}

std::vector<bool> scenario_geocell_flags(const spec::Scenario& scenario) {
  std::vector<std::string> names;
  for (const auto& m : scenario.materials) names.push_back(m.name);
  std::vector<bool> flags = geocell_material_flags(names);
  if (std::none_of(flags.begin(), flags.end(), [](bool g) { return g; })) flags.clear();
  return flags;
}

report::GeocellStrain live_geocell_strain(const System& system, const std::vector<bool>& geocell) {
  const Particles& p = system.particles;
  const BondStore& bonds = system.bonds;
  const auto owned = static_cast<std::int64_t>(p.n_owned);
  auto is_geocell = [&](std::int64_t i) {
    const auto m = static_cast<std::size_t>(p.material[static_cast<std::size_t>(i)]);
    return m < geocell.size() && geocell[m];
  };
  // counts: spheres, intact, broken, in tension; sums: strain in tension, all strain.
  std::int64_t counts[4] = {0, 0, 0, 0};
  double sums[2] = {0.0, 0.0};
  double max_strain = -std::numeric_limits<double>::infinity();
  for (std::int64_t i = 0; i < owned; ++i) counts[0] += is_geocell(i) ? 1 : 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const std::int64_t i = bonds.ia[k], j = bonds.ib[k];
    if (i < 0 || i >= owned || !is_geocell(i)) continue;
    // A broken bond's second sphere may be on no list here any more: its first one decides.
    if (bonds.broken[k] != 0) {
      if (j < 0 || is_geocell(j)) ++counts[2];
      continue;
    }
    if (j < 0 || !is_geocell(j)) continue;
    ++counts[1];
    const double strain = report::bond_normal_strain(bonds.section[k], bonds.state[k], p.radius[static_cast<std::size_t>(i)],
                                                     p.radius[static_cast<std::size_t>(j)]);
    sums[1] += strain;
    if (strain > 0.0) {
      ++counts[3];
      sums[0] += strain;
    }
    max_strain = std::max(max_strain, strain);
  }
  const Reducer& world = system.reducer();
  world.sum(std::span<std::int64_t>(counts, 4));
  world.sum(std::span<double>(sums, 2));
  max_strain = world.max(max_strain);
  report::GeocellStrain g;
  g.spheres = counts[0];
  g.bonds_intact = counts[1];
  g.bonds_broken = counts[2];
  g.in_tension = counts[3];
  if (g.bonds_intact > 0) {
    g.mean_strain = sums[1] / static_cast<double>(g.bonds_intact);
    g.max_strain = max_strain;
  }
  if (g.in_tension > 0) g.mean_tensile_strain = sums[0] / static_cast<double>(g.in_tension);
  return g;
}

const std::vector<std::string>& geocell_log_columns() {
  static const std::vector<std::string> columns = {"stage",       "step",       "time",        "spheres",
                                                   "bonds_intact", "bonds_broken", "in_tension", "mean_tensile_strain",
                                                   "mean_strain", "max_strain"};
  return columns;
}

GeocellLog::GeocellLog(const std::filesystem::path& file) : out_(open_for_writing(file)) {
  const auto& columns = geocell_log_columns();
  for (std::size_t k = 0; k < columns.size(); ++k) std::fprintf(out_, "%s%s", k == 0 ? "" : ",", columns[k].c_str());
  std::fprintf(out_, "\n");
  std::fflush(out_);
}

GeocellLog::~GeocellLog() {
  if (out_ != nullptr) std::fclose(out_);
}

void GeocellLog::write(const std::string& stage, std::int64_t step, double time, const report::GeocellStrain& g) {
  std::fprintf(out_, "%s,%lld,%.10g,%lld,%lld,%lld,%lld,%.17g,%.17g,%.17g\n", stage.c_str(), static_cast<long long>(step), time,
               static_cast<long long>(g.spheres), static_cast<long long>(g.bonds_intact),
               static_cast<long long>(g.bonds_broken), static_cast<long long>(g.in_tension), g.mean_tensile_strain,
               g.mean_strain, g.max_strain);
  std::fflush(out_);
}

}  // namespace ballast::io
