#include "io/run_hash.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace ballast::io {

std::uint64_t fnv1a(const std::string& text, std::uint64_t h) {
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string run_hash(const std::string& tag, const std::string& scenario_text,
                     const std::vector<std::string>& overrides, int ranks) {
  std::uint64_t h = fnv1a(tag + "\n");
  h = fnv1a(scenario_text, h);
  for (const auto& o : overrides) h = fnv1a("\n--set " + o, h);
  h = fnv1a("\nranks " + std::to_string(ranks), h);
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> referenced_files(const spec::Scenario& sc) {
  std::vector<std::string> files;
  const auto add = [&](const std::string& f) {
    if (!f.empty() && std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  };
  std::vector<const spec::ParticleSource*> sources;
  for (const auto& p : sc.particles) sources.push_back(&p);
  for (const auto& st : sc.stages)
    for (const auto& p : st.add_particles) sources.push_back(&p);
  for (const spec::ParticleSource* p : sources) {
    std::visit(
        [&](const auto& src) {
          using T = std::decay_t<decltype(src)>;
          if constexpr (std::is_same_v<T, spec::LammpsDataSource>) add(src.file);
          if constexpr (std::is_same_v<T, spec::ClusterSource>) add(src.template_file);
          if constexpr (std::is_same_v<T, spec::ClusterAssemblySource>)
            for (const auto& t : src.template_files) add(t);
        },
        p->kind);
  }
  for (const auto& w : sc.walls)
    if (const auto* mesh = std::get_if<spec::MeshGeometry>(&w.geometry)) add(mesh->file);
  for (const auto& st : sc.stages)
    if (st.trim && st.trim->kind == spec::TrimRegion::Kind::mesh) add(st.trim->file);
  return files;
}

std::string scenario_inputs_text(const std::string& scenario_text, const spec::Scenario& sc) {
  std::string out = scenario_text;
  for (const auto& f : referenced_files(sc)) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream content;
    content << in.rdbuf();
    out += "\n@file " + f + "\n" + content.str();
  }
  return out;
}

}  // namespace ballast::io
