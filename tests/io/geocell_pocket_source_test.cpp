// The `geocell_pocket` particle source: the chamber scenario parses with the seed's dimensions,
// the defaults are the seed's junction, and bad input names the file, key and expectation.
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ballast::io {
namespace {

std::string scenario(const std::string& keys, const std::string& junction = "seam") {
  return "name: pocket\n"
         "domain: {lo: [0, 0, -0.01], hi: [0.45, 0.35, 0.12]}\n"
         "materials: [{name: wall, density: 950}, {name: seam, density: 950}]\n"
         "contacts: [{materials: [wall, wall], emod: 1.5e6, friction: 0.18}]\n"
         "particles:\n"
         "  - type: geocell_pocket\n"
         "    material: wall\n"
         "    junction_material: " + junction + "\n"
         "    center: [0.225, 0.175, 0.0]\n"
         "    length: 0.375\n"
         "    width: 0.255\n"
         "    height: 0.100\n"
         "    sphere_radius: 1.0e-3\n" +
         keys + "stages: [{name: s, steps: 1}]\n";
}

TEST(GeocellPocketSource, ChamberScenarioParsesWithTheSeedDimensions) {
  const spec::Scenario sc = load_scenario(std::string(BALLAST_SOURCE_DIR) + "/scenarios/chamber/geocell_pocket.yaml");
  ASSERT_EQ(sc.particles.size(), 1u);
  const auto& g = std::get<spec::GeocellPocketSource>(sc.particles[0].kind);
  EXPECT_EQ(sc.particles[0].material, "geocell_wall");
  EXPECT_EQ(g.junction_material, "geocell_junction");
  EXPECT_DOUBLE_EQ(g.length, 0.375);
  EXPECT_DOUBLE_EQ(g.width, 0.255);
  EXPECT_DOUBLE_EQ(g.height, 0.100);
  EXPECT_DOUBLE_EQ(g.wall_thickness, 2.1e-3);
  EXPECT_DOUBLE_EQ(g.junction_thickness, 4.0e-3);
  EXPECT_EQ(g.body, -1);
}

TEST(GeocellPocketSource, DefaultsAreTheSeedJunctionAndSpacing) {
  const spec::Scenario sc = parse_scenario(scenario("    wall_thickness: 2.1e-3\n"), "p.yaml");
  const auto& g = std::get<spec::GeocellPocketSource>(sc.particles[0].kind);
  EXPECT_DOUBLE_EQ(g.junction_length, 10.5e-3);  // the seed's seam specimen, 25 x 10.5 x 4 mm
  EXPECT_DOUBLE_EQ(g.junction_thickness, 4.0e-3);
  EXPECT_DOUBLE_EQ(g.shape_exponent, 1.5);
  EXPECT_DOUBLE_EQ(g.spacing, 1.9e-3);
}

// The error names the file and the key and says what was expected.
void expect_error(const std::string& keys, const std::string& key, const std::string& expected,
                  const std::string& junction = "seam") {
  try {
    (void)parse_scenario(scenario(keys, junction), "p.yaml");
    ADD_FAILURE() << "accepted: " << keys;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("p.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_NE(what.find(expected), std::string::npos) << what;
  }
}

TEST(GeocellPocketSource, NamesBadKeys) {
  expect_error("", "wall_thickness", "missing");
  expect_error("    wall_thickness: 1.5e-3\n", "particles[0].wall_thickness", "at least 2 * sphere_radius");
  expect_error("    wall_thickness: 2.1e-3\n    junction_thickness: 2.0e-3\n", "particles[0].junction_thickness",
               "at least wall_thickness");
  expect_error("    wall_thickness: 2.1e-3\n    shape_exponent: 0.5\n", "particles[0].shape_exponent", "p >= 1");
  expect_error("    wall_thickness: 2.1e-3\n    spacing: 2.0e-3\n", "particles[0].spacing", "centre distance");
  expect_error("    wall_thickness: 2.1e-3\n    junction_length: 0.25\n", "particles[0].junction_length", "chord");
  expect_error("    wall_thickness: 2.1e-3\n", "particles[0].junction_material", "unknown material 'glue'", "glue");
  expect_error("    wall_thickness: 2.1e-3\n    junction_lenght: 0.01\n", "junction_lenght", "junction_length");
}

}  // namespace
}  // namespace ballast::io
