// geocell.csv against strains set by construction: three bonded pairs pulled apart at known speeds
// (a geocell wall pair that holds, a geocell junction pair that breaks, a stone pair that is not
// geocell), run through RunOutput; the strain of the wall bond is v t / (R1 + R2).
#include "io/geocell_log.hpp"

#include "io/measured_data.hpp"
#include "io/scenario_yaml.hpp"
#include "tests/io/serial_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

namespace ballast::io {
namespace {
namespace fs = std::filesystem;

constexpr double radius = 1.0e-3, dt = 1.0e-6, speed = 0.01;
constexpr int pull_steps = 100;

// Each pair touches along x; its left sphere is held and its right one pulled along +x. The stone
// pair is pulled twice as fast, so counting it would move every mean.
const char* scenario_text = R"(name: geocell_log
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.03, 0.02, 0.01]}
gravity: [0, 0, 0]
timestep: {fixed: 1.0e-6}
materials:
  - {name: geocell_wall, density: 950}
  - {name: geocell_junction, density: 950}
  - {name: stone, density: 2500}
contacts:
  - {materials: [geocell_wall, geocell_wall], emod: 1.0e6, kratio: 1.0, friction: 0.2}
  - {materials: [geocell_junction, geocell_junction], emod: 1.0e6, kratio: 1.0, friction: 0.2}
  - {materials: [stone, stone], emod: 1.0e6, kratio: 1.0, friction: 0.2}
  - {materials: [geocell_wall, geocell_junction], emod: 1.0e6, kratio: 1.0, friction: 0.2}
  - {materials: [geocell_wall, stone], emod: 1.0e6, kratio: 1.0, friction: 0.2}
  - {materials: [geocell_junction, stone], emod: 1.0e6, kratio: 1.0, friction: 0.2}
bonds:
  - {materials: [geocell_wall, geocell_wall], gap: 1.0e-6, emod: 1.0e8, kratio: 1.0,
     tensile_strength: 1.0e9, cohesion: 1.0e9, friction_angle_deg: 0, same_body_only: false}
  - {materials: [geocell_junction, geocell_junction], gap: 1.0e-6, emod: 1.0e8, kratio: 1.0,
     tensile_strength: 1.0e4, cohesion: 1.0e9, friction_angle_deg: 0, same_body_only: false}
  - {materials: [stone, stone], gap: 1.0e-6, emod: 1.0e8, kratio: 1.0,
     tensile_strength: 1.0e9, cohesion: 1.0e9, friction_angle_deg: 0}
particles:
  - type: explicit
    material: geocell_wall
    spheres:
      - {position: [0.000, 0.0, 0.0], radius: 0.001}
      - {position: [0.002, 0.0, 0.0], radius: 0.001}
  - type: explicit
    material: geocell_junction
    spheres:
      - {position: [0.000, 0.005, 0.0], radius: 0.001}
      - {position: [0.002, 0.005, 0.0], radius: 0.001}
  - type: explicit
    material: stone
    spheres:
      - {position: [0.010, 0.0, 0.0], radius: 0.001, body: 0}
      - {position: [0.012, 0.0, 0.0], radius: 0.001, body: 0}
stages:
  - name: bond
    steps: 1
    install_bonds: true
    groups:
      - {name: held, lo: [-0.0005, -0.001, -0.001], hi: [0.0005, 0.006, 0.001]}
      - {name: pulled, lo: [0.0015, -0.001, -0.001], hi: [0.0025, 0.006, 0.001]}
      - {name: stone_held, lo: [0.0095, -0.001, -0.001], hi: [0.0105, 0.001, 0.001]}
      - {name: stone_pulled, lo: [0.0115, -0.001, -0.001], hi: [0.0125, 0.001, 0.001]}
    group_motion:
      held: {type: fixed}
      pulled: {type: fixed}
      stone_held: {type: fixed}
      stone_pulled: {type: fixed}
  - name: pull
    steps: 100
    group_motion:
      pulled: {type: velocity, velocity: [0.01, 0, 0]}
      stone_pulled: {type: velocity, velocity: [0.02, 0, 0]}
output: {directory: out/x, timeseries_every: 10}
)";

double cell(const CsvTable& t, std::size_t row, const std::string& column) {
  const auto it = std::find(t.columns.begin(), t.columns.end(), column);
  EXPECT_NE(it, t.columns.end()) << column;
  return std::stod(t.rows.at(row).at(static_cast<std::size_t>(it - t.columns.begin())));
}

/// An empty directory for one test's run files, named after the test and this process.
fs::path empty_run_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ballast_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(GeocellMaterialFlags, NamesThatStartWithGeocell) {
  EXPECT_EQ(geocell_material_flags({"geocell_wall", "ballast", "geocell", "my_geocell"}),
            (std::vector<bool>{true, false, true, false}));
}

TEST(GeocellLog, StrainOfThePulledWallBondAndTheBrokenJunction) {
  const fs::path dir = empty_run_dir("geocell_log");
  const spec::Scenario sc = parse_scenario(scenario_text, "geocell_log.yaml", {});
  System sys;
  test::run_with_output(sc, dir, sys);
  const CsvTable t = read_csv((dir / "geocell.csv").string());
  EXPECT_EQ(t.columns, geocell_log_columns());
  ASSERT_EQ(t.rows.size(), 2u);  // one row per stage end
  EXPECT_EQ(t.rows[0][0], "bond");
  EXPECT_EQ(t.rows[1][0], "pull");

  // After bonding: two geocell bonds, unstrained; the stone's is not counted.
  EXPECT_EQ(cell(t, 0, "spheres"), 4.0);
  EXPECT_EQ(cell(t, 0, "bonds_intact"), 2.0);
  EXPECT_EQ(cell(t, 0, "bonds_broken"), 0.0);
  EXPECT_EQ(cell(t, 0, "in_tension"), 0.0);
  EXPECT_EQ(cell(t, 0, "mean_tensile_strain"), 0.0);

  // After the pull: the wall bond holds at v t / (R1 + R2) = 5e-4 (within one step's travel, as
  // the bond's normal displacement follows the velocity of the step before); the junction broke.
  const double expected = speed * pull_steps * dt / (2.0 * radius);
  const double one_step = speed * dt / (2.0 * radius);
  EXPECT_EQ(cell(t, 1, "step"), 101.0);
  EXPECT_EQ(cell(t, 1, "bonds_intact"), 1.0);
  EXPECT_EQ(cell(t, 1, "bonds_broken"), 1.0);
  EXPECT_EQ(cell(t, 1, "in_tension"), 1.0);
  EXPECT_NEAR(cell(t, 1, "mean_tensile_strain"), expected, 1.01 * one_step);
  EXPECT_NEAR(cell(t, 1, "mean_strain"), expected, 1.01 * one_step);
  EXPECT_NEAR(cell(t, 1, "max_strain"), expected, 1.01 * one_step);

  // The live reduction is what the file holds (strains written with 17 digits).
  const report::GeocellStrain live = live_geocell_strain(sys, geocell_material_flags({"geocell_wall", "geocell_junction", "stone"}));
  EXPECT_DOUBLE_EQ(live.mean_tensile_strain, cell(t, 1, "mean_tensile_strain"));
  EXPECT_TRUE(live.ruptures.empty());
  fs::remove_all(dir);
}

TEST(GeocellLog, ARunWithoutAGeocellWritesNoFile) {
  const fs::path dir = empty_run_dir("geocell_none");
  std::string text = scenario_text;
  for (const std::string from : {"geocell_wall", "geocell_junction"}) {
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at))
      text.replace(at, from.size(), "hdpe" + from.substr(7));
  }
  const spec::Scenario sc = parse_scenario(text, "no_geocell.yaml", {});
  System sys;
  test::run_with_output(sc, dir, sys);
  EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(dir / "geocell.csv"));
  fs::remove_all(dir);
}

// The regression suite runs its cases quietly: a quiet RunOutput (here with a geocell, whose
// stage lines a loud run prints) writes its files and prints nothing.
TEST(RunOutputQuiet, WritesItsFilesAndPrintsNothing) {
  const fs::path dir = empty_run_dir("quiet_run");
  const spec::Scenario sc = parse_scenario(scenario_text, "quiet.yaml", {});
  System sys;
  testing::internal::CaptureStdout();
  test::run_with_output(sc, dir, sys);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, "");
  EXPECT_TRUE(fs::exists(dir / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(dir / "geocell.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io
