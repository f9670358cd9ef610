// The `clusters` particle source: parsed, generated and built with one body per cluster, the
// union mass rule, bonds only within clusters, and named errors for bad input.
#include "engine/generate/cluster_assembly.hpp"
#include "engine/scenario/builder.hpp"
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace ballast::io {
namespace {

std::string scenario(const std::string& extra) {
  const std::string dir = std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/";
  return "name: clusters\n"
         "domain: {lo: [0, 0, 0], hi: [0.3, 0.3, 0.3]}\n"
         "materials: [{name: ballast, density: 2500}]\n"
         "contacts: [{materials: [ballast, ballast], emod: 1.2e9, friction: 0.28}]\n"
         "bonds: [{materials: [ballast, ballast], gap: 2.0e-8, emod: 1.2e8, tensile_strength: 1.7e7,\n"
         "         cohesion: 1.65e7, friction_angle_deg: 55}]\n"
         "particles:\n"
         "  - type: clusters\n"
         "    material: ballast\n"
         "    templates: [" + dir + "template_1.csv, " + dir + "template_2.csv, " + dir + "template_3.csv, " +
         dir + "template_4.csv]\n"
         "    psd: [{size: 0.0265, passing: 0}, {size: 0.0375, passing: 25}, {size: 0.053, passing: 90},\n"
         "          {size: 0.058, passing: 100}]\n"
         "    lo: [0, 0, 0]\n"
         "    hi: [0.3, 0.3, 0.3]\n"
         "    count: 12\n" + extra +
         "stages: [{name: bond, steps: 1, install_bonds: true}]\n";
}

TEST(ClustersSource, BuildsOneBodyPerClusterWithUnionMass) {
  const spec::Scenario sc = parse_scenario(scenario(""), "clusters.yaml");
  const auto& src = std::get<spec::ClusterAssemblySource>(sc.particles[0].kind);
  EXPECT_EQ(src.template_files.size(), 4u);
  EXPECT_EQ(src.size_measure, spec::ClusterAssemblySource::SizeMeasure::sieve);
  System sys;
  build_system(sc, sys);
  EXPECT_EQ(sys.particles.n_owned, 3u * (44 + 41 + 41 + 41));
  std::map<BodyId, double> mass;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) mass[sys.particles.body[i]] += sys.particles.mass[i];
  EXPECT_EQ(mass.size(), 12u);
  // The same request, generated directly with the scenario's seed: the masses are density x union volume.
  ClusterAssemblyRequest req;
  for (const auto& f : src.template_files) req.templates.push_back(read_template_csv(f));
  for (const auto& p : src.psd) req.grading.push_back({p.size, p.percent_passing});
  req.lo = src.lo;
  req.hi = src.hi;
  req.count = 12;
  std::mt19937_64 rng(sc.seed);
  const ClusterAssembly a = generate_cluster_assembly(req, rng);
  double total = 0.0, built = 0.0;
  for (const auto& c : a.clusters) total += 2500.0 * c.volume;
  for (const auto& [body, m] : mass) built += m;
  EXPECT_NEAR(built, total, 1e-9 * total);
  sys.settings.skin = 1e-4;
  sys.settings.dt = 1e-7;
  const std::int64_t bonds = sys.install_bonds();
  EXPECT_GE(bonds, 3 * (43 + 40 + 40 + 40));
  for (std::size_t k = 0; k < sys.bonds.size(); ++k) EXPECT_GE(sys.bonds.body[k], 0);
}

TEST(ClustersSource, SphereMassOption) {
  const spec::Scenario sc = parse_scenario(scenario("    mass: spheres\n"), "clusters.yaml");
  System sys;
  build_system(sc, sys);
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    EXPECT_DOUBLE_EQ(sys.particles.mass[i], sphere_mass(2500.0, sys.particles.radius[i]));
}

TEST(ClustersSource, NamesBadKeys) {
  EXPECT_THROW((void)parse_scenario(scenario("    shares: [1, 2]\n"), "c.yaml"), InputError);
  EXPECT_THROW((void)parse_scenario(scenario("    size_measure: diagonal\n"), "c.yaml"), InputError);
  EXPECT_THROW((void)parse_scenario(scenario("    porosity: 0.5\n"), "c.yaml"), InputError);
  try {
    (void)parse_scenario(scenario("    shares: [1, 2]\n"), "c.yaml");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shares"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ballast::io
