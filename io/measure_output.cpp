#include "io/measure_output.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ballast::io {
namespace {

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

void write_measure(const std::filesystem::path& dir, const spec::Scenario& scenario, const SpecimenProbe& probe) {
  const auto& curve = probe.curve();
  {
    std::FILE* f = std::fopen((dir / "measure.csv").c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + (dir / "measure.csv").string());
    std::fprintf(f, "step,time,displacement,strain,force,stress,bonds_broken\n");
    for (const auto& p : curve)
      std::fprintf(f, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%lld\n", static_cast<long long>(p.step), p.time,
                   p.displacement, p.strain, p.force, p.stress, static_cast<long long>(p.bonds_broken));
    std::fclose(f);
  }
  const SpecimenResult& r = probe.result();
  const spec::Measure& m = *scenario.measure;
  std::ostringstream js;
  js.precision(9);
  js << "{\n  \"scenario\": \"" << json_escape(scenario.name) << "\",\n  \"test\": \"" << r.test
     << "\",\n  \"stage\": \"" << json_escape(m.stage) << "\",\n  \"complete\": "
     << (probe.finished() ? "true" : "false") << ",\n  \"metrics\": {\n";
  const auto metrics = r.metrics();
  for (std::size_t k = 0; k < metrics.size(); ++k)
    js << "    \"" << metrics[k].first << "\": " << metrics[k].second << (k + 1 < metrics.size() ? ",\n" : "\n");
  js << "  }\n}\n";
  std::ofstream out(dir / "result.json");
  out << js.str();
  if (!out) throw std::runtime_error("cannot write " + (dir / "result.json").string());
}

std::string measure_summary(const SpecimenResult& r) {
  char line[256];
  if (r.test == "point_load") {
    std::snprintf(line, sizeof line, "point load: peak force %.4g kN at %.4g mm, Is = %.4g kPa, %lld bonds broken",
                  r.peak_force * 1e-3, r.displacement_at_peak * 1e3, r.point_load_index * 1e-3,
                  static_cast<long long>(r.bonds_broken_total));
  } else {
    std::snprintf(line, sizeof line, "%s: peak %.4g MPa at %.4g %% strain, modulus %.4g GPa, %lld bonds broken (%lld at peak)",
                  r.test.c_str(), r.peak_stress * 1e-6, r.strain_at_peak * 100.0, r.modulus * 1e-9,
                  static_cast<long long>(r.bonds_broken_total), static_cast<long long>(r.bonds_broken_at_peak));
  }
  return line;
}

std::vector<std::pair<std::string, double>> read_result_metrics(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<std::pair<std::string, double>> out;
  std::string line;
  bool inside = false;
  // The file is the fixed layout write_measure produces: one "name": value per line in "metrics".
  while (std::getline(in, line)) {
    if (line.find("\"metrics\"") != std::string::npos) { inside = true; continue; }
    if (!inside) continue;
    if (line.find('}') != std::string::npos) break;
    const auto q1 = line.find('"'), q2 = line.find('"', q1 + 1), colon = line.find(':', q2);
    if (q1 == std::string::npos || q2 == std::string::npos || colon == std::string::npos) continue;
    out.emplace_back(line.substr(q1 + 1, q2 - q1 - 1), std::stod(line.substr(colon + 1)));
  }
  return out;
}

}  // namespace ballast::io
