// The `measure:` block end to end: parsed, recorded during its stage by SpecimenProbe, and
// analysed. A column of two spheres between two platens is a chain of three linear springs, so
// its force-displacement slope is known in closed form; bad blocks name their key.

#include "engine/scenario/builder.hpp"
#include "engine/scenario/measure.hpp"
#include "engine/scenario/runner.hpp"
#include "io/input_error.hpp"
#include "io/measure_output.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace ballast::io {
namespace {

constexpr double radius = 1.0e-3, emod = 1.0e8, area = 1.0e-6, travel = 2.0e-5;

const std::string column = R"(name: column
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.7
timestep: {safety: 0.5}
materials:
  - {name: rock, density: 2500}
  - {name: platen, density: 0}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5}
  - {materials: [rock, platen], emod: 1.0e8, friction: 0.5}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
      - {position: [0, 0, 0.003], radius: 0.001}
walls:
  - {name: bottom, material: platen, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 1.0e-6}
  - {name: top, material: platen, type: plane, point: [0, 0, 0.004], normal: [0, 0, -1], area: 1.0e-6}
stages:
  - name: squeeze
    travel: {wall: top, distance: 2.0e-5}
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -0.002]}
measure:
  test: compression
  stage: squeeze
  force: [top, bottom]
  gauge: [top, bottom]
  length: auto
  area: 1.0e-6
)";

TEST(MeasureProbe, ColumnOfSpheresHasTheSeriesSpringSlope) {
  const spec::Scenario sc = parse_scenario(column, "/cases/column.yaml", {});
  ASSERT_TRUE(sc.measure.has_value());
  System sys;
  build_system(sc, sys);
  SpecimenProbe probe(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  runner.run(probe);
  ASSERT_TRUE(probe.finished());
  const SpecimenResult& r = probe.result();
  // Deformability method: kn = pi rmin^2 E* / L, L = 2R between spheres and R against a wall.
  const double k_wall = pi * radius * radius * emod / radius;
  const double k_pair = pi * radius * radius * emod / (2.0 * radius);
  const double k = 1.0 / (2.0 / k_wall + 1.0 / k_pair);
  EXPECT_NEAR(r.gauge_length, 4.0e-3, 1e-15);
  const auto& last = probe.curve().back();
  EXPECT_NEAR(last.displacement, travel, 0.01 * travel);
  EXPECT_NEAR(last.strain, last.displacement / 4.0e-3, 1e-15);
  // Quasi-static: the force follows k * displacement up to the damped lag of a few percent.
  EXPECT_NEAR(last.force / (k * last.displacement), 1.0, 0.03);
  EXPECT_NEAR(r.modulus / (k * 4.0e-3 / area), 1.0, 0.05);
  EXPECT_NEAR(r.peak_stress, r.peak_force / area, 1e-9 * r.peak_stress);

  // Files: the metrics read back by name.
  const auto dir = std::filesystem::temp_directory_path() / "ballast_measure_probe_test";
  std::filesystem::create_directories(dir);
  write_measure(dir, sc, probe);
  const auto metrics = read_result_metrics(dir / "result.json");
  ASSERT_EQ(metrics.size(), r.metrics().size());
  EXPECT_EQ(metrics[2].first, "peak_stress");
  EXPECT_NEAR(metrics[2].second / r.peak_stress, 1.0, 1e-8);
  EXPECT_TRUE(std::filesystem::exists(dir / "measure.csv"));
  std::filesystem::remove_all(dir);
}

void expect_error(const std::string& from, const std::string& to, const std::string& key) {
  std::string text = column;
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  try {
    (void)parse_scenario(text, "/cases/column.yaml", {});
    ADD_FAILURE() << "no error for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("/cases/column.yaml"), std::string::npos) << e.what();
  }
}

TEST(MeasureProbe, BadBlocksNameTheKey) {
  expect_error("stage: squeeze\n  force", "stage: squash\n  force", "measure.stage");
  expect_error("force: [top, bottom]", "force: [top, lid]", "measure.force[1]");
  expect_error("gauge: [top, bottom]", "gauge: [top, top]", "measure.gauge");
  expect_error("  area: 1.0e-6\n", "", "measure.area");
  expect_error("test: compression", "test: shear", "measure.test");
  expect_error("test: compression", "test: point_load", "measure.diameter");
}

}  // namespace
}  // namespace ballast::io
