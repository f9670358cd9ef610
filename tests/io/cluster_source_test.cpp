// Cluster sources: template files placed, scaled and rotated as breakable clusters with their own
// body IDs, bonded within a cluster only.
#include "engine/scenario/builder.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <set>

namespace ballast::io {
namespace {

std::string two_clusters() {
  const std::string templates = std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/";
  return "name: clusters\n"
         "domain: {lo: [-0.1, -0.1, -0.1], hi: [0.1, 0.1, 0.1]}\n"
         "materials: [{name: ballast, density: 2500}]\n"
         "contacts: [{materials: [ballast, ballast], emod: 1.2e9, friction: 0.28}]\n"
         "bonds: [{materials: [ballast, ballast], gap: 2.0e-8, emod: 1.2e8, tensile_strength: 1.7e7,\n"
         "         cohesion: 1.65e7, friction_angle_deg: 55}]\n"
         "particles:\n"
         "  - {type: cluster, material: ballast, template: " + templates + "template_1.csv, size: 0.051,\n"
         "     center: [-0.03, 0, 0]}\n"
         "  - {type: cluster, material: ballast, template: " + templates + "template_2.csv, size: 0.048,\n"
         "     center: [0.03, 0, 0], rotation_deg: [0, 90, 30]}\n"
         "stages: [{name: bond, steps: 1, install_bonds: true}]\n";
}

TEST(ClusterSource, PlacesTwoClustersWithTheirOwnBodies) {
  const spec::Scenario sc = parse_scenario(two_clusters(), "clusters.yaml");
  System sys;
  build_system(sc, sys);
  ASSERT_EQ(sys.particles.n_owned, 44u + 41u);
  std::set<BodyId> bodies(sys.particles.body.begin(), sys.particles.body.end());
  EXPECT_EQ(bodies.size(), 2u);
  // Each cluster fits its enclosing diameter around its centre.
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
    const bool first = i < 44;
    const Vec3 c = first ? Vec3(-0.03, 0, 0) : Vec3(0.03, 0, 0);
    const double half = first ? 0.0255 : 0.024;
    EXPECT_LE((sys.particles.x[i] - c).norm() + sys.particles.radius[i], half * 1.001);
  }
  sys.settings.skin = 1e-4;
  sys.settings.dt = 1e-7;
  const std::int64_t bonds = sys.install_bonds();
  // The templates are connected by overlaps, so each cluster needs at least n - 1 bonds; no bond
  // joins the two clusters.
  EXPECT_GE(bonds, 43 + 40);
  for (std::size_t k = 0; k < sys.bonds.size(); ++k) EXPECT_GE(sys.bonds.body[k], 0);
}

TEST(ClusterSource, NamesAMissingTemplateFile) {
  std::string text = two_clusters();
  text.replace(text.find("template_2.csv"), 14, "template_9.csv");
  const spec::Scenario sc = parse_scenario(text, "clusters.yaml");
  System sys;
  try {
    build_system(sc, sys);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particles[1].template"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("template_9.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ballast::io
