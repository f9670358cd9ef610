// The run cache key: it follows the scenario text, the overrides, the rank count, and the content
// of the files the scenario reads (an edited cluster template must not be answered from a cache).

#include "io/run_hash.hpp"

#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace ballast::io {
namespace {

namespace fs = std::filesystem;

const std::string scenario_text = R"(name: one_cluster
domain: {lo: [-1, -1, -1], hi: [1, 1, 1]}
materials:
  - {name: rock, density: 2500}
contacts:
  - {materials: [rock, rock], kn: 1.0e6, ks: 1.0e6, friction: 0.5}
particles:
  - {type: cluster, material: rock, template: t.csv, size: 0.05, center: [0, 0, 0]}
stages:
  - {name: settle, steps: 1}
)";

void write_template(const fs::path& file, double r) {
  std::ofstream(file) << "x,y,z,r\n-0.25,0,0," << r << "\n0.25,0,0," << r << "\n";
}

std::string key_for(const fs::path& scenario, const std::vector<std::string>& overrides, int ranks) {
  std::ifstream in(scenario);
  std::stringstream text;
  text << in.rdbuf();
  return run_hash("test", scenario_inputs_text(text.str(), load_scenario(scenario.string(), overrides)), overrides, ranks);
}

TEST(RunHash, FollowsTextOverridesRanksAndReferencedFiles) {
  const fs::path dir = fs::temp_directory_path() / ("ballast_run_hash_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path scenario = dir / "s.yaml";
  std::ofstream(scenario) << scenario_text;
  write_template(dir / "t.csv", 0.25);

  const std::string base = key_for(scenario, {}, 1);
  EXPECT_EQ(base, key_for(scenario, {}, 1)) << "the key must be stable";
  EXPECT_NE(base, key_for(scenario, {}, 2));
  EXPECT_NE(base, key_for(scenario, {"particles.0.size=0.06"}, 1));

  const auto files = referenced_files(load_scenario(scenario.string(), {}));
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(fs::path(files[0]).filename(), "t.csv");

  // Same scenario text, a different template: another run.
  write_template(dir / "t.csv", 0.2);
  EXPECT_NE(base, key_for(scenario, {}, 1));
  write_template(dir / "t.csv", 0.25);
  EXPECT_EQ(base, key_for(scenario, {}, 1));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io
