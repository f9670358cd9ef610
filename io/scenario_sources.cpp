#include "io/scenario_sources.hpp"

#include "engine/core/particles.hpp"
#include "io/input_error.hpp"
#include "io/lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace ballast::io {

namespace {

/// Resolves the LAMMPS data sources of one source list; `list_key` names it in errors.
void resolve_list(const spec::Scenario& sc, std::vector<spec::ParticleSource>& sources, const std::string& list_key) {
  std::vector<spec::ParticleSource> resolved;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const auto* data_source = std::get_if<spec::LammpsDataSource>(&sources[k].kind);
    if (data_source == nullptr) {
      resolved.push_back(sources[k]);
      continue;
    }
    const std::string key = list_key + "[" + std::to_string(k) + "]";
    const LammpsData data = read_lammps_data(data_source->file);
    std::map<int, spec::ParticleSource> by_type;
    for (const auto& [type, material] : data_source->type_material) {
      auto it = std::find_if(sc.materials.begin(), sc.materials.end(),
                             [&](const spec::Material& m) { return m.name == material; });
      if (it == sc.materials.end())
        throw InputError(sc.source_file, key + ".types", 0, 0, "unknown material '" + material + "'");
      spec::ParticleSource src;
      src.material = material;
      src.state = sources[k].state;
      const bool frozen = std::find(data_source->frozen_types.begin(), data_source->frozen_types.end(), type) !=
                          data_source->frozen_types.end();
      if (frozen) src.state.fixity = fix_all;
      src.kind = spec::ExplicitSource{};
      by_type.emplace(type, std::move(src));
    }
    for (const auto& atom : data.atoms) {
      auto it = by_type.find(atom.type);
      if (it == by_type.end()) {
        throw InputError(sc.source_file, key + ".types", 0, 0,
                         "atom type " + std::to_string(atom.type) + " of " + data_source->file + " is not mapped to a material");
      }
      const auto& mat = *std::find_if(sc.materials.begin(), sc.materials.end(),
                                      [&](const spec::Material& m) { return m.name == it->second.material; });
      if (std::abs(mat.density - atom.density) > 1e-9 * std::max(1.0, mat.density)) {
        throw InputError(sc.source_file, key + ".types", 0, 0,
                         "atom " + std::to_string(atom.id) + " of " + data_source->file + " has density " +
                             std::to_string(atom.density) + " but material '" + mat.name + "' has " +
                             std::to_string(mat.density));
      }
      spec::ExplicitSphere s;
      s.position = atom.x;
      s.radius = 0.5 * atom.diameter;
      const bool frozen = it->second.state.fixity == fix_all;
      if (data_source->read_velocities && !frozen) {
        s.velocity = atom.v;
        s.angular_velocity = atom.w;
      }
      std::get<spec::ExplicitSource>(it->second.kind).spheres.push_back(s);
    }
    for (auto& [type, src] : by_type) resolved.push_back(std::move(src));
  }
  sources = std::move(resolved);
}

}  // namespace

void resolve_file_sources(spec::Scenario& sc) {
  resolve_list(sc, sc.particles, "particles");
  for (std::size_t s = 0; s < sc.stages.size(); ++s)
    resolve_list(sc, sc.stages[s].add_particles, "stages[" + std::to_string(s) + "].add_particles");
}

}  // namespace ballast::io
