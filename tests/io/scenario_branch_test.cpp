// branch_difference: what may differ between the scenario a snapshot was written under and the
// one that continues it with --branch.
#include "io/scenario_branch.hpp"

#include <gtest/gtest.h>

namespace ballast::io {
namespace {

const std::string base = R"(name: a
seed: 3
materials: [{name: rock, density: 2500}]
contacts: [{materials: [rock, rock], kn: 1.0e5, friction: 0.5}]
stages:
  - {name: pour, steps: 100}
  - {name: settle, steps: 200}
  - name: load
    steps: 300
output: {directory: out/a}
)";

ScenarioText text(const std::string& t, std::vector<std::string> overrides = {}) { return {t, std::move(overrides), "a.yaml"}; }

std::string edited(std::string t, const std::string& from, const std::string& to) {
  const auto pos = t.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return t.replace(pos, from.size(), to);
}

TEST(ScenarioBranch, LayoutNameOutputDecompositionAndLaterStagesMayDiffer) {
  // Block instead of flow style and another key order read the same.
  const std::string relaid = edited(edited(base, "contacts: [{materials: [rock, rock], kn: 1.0e5, friction: 0.5}]",
                                           "contacts:\n  - friction: 0.5\n    materials: [rock, rock]\n    kn: 1.0e5"),
                                    "name: a\n", "name: b\n");
  EXPECT_EQ(branch_difference(text(base), text(relaid), 2), "");
  EXPECT_EQ(branch_difference(text(base), text(base, {"output.directory=out/b", "stages.2.steps=900"}), 1), "");
  // The decomposition shares the work out differently; the model is the same.
  EXPECT_EQ(branch_difference(text(base), text(base + "decomposition: {cells_per_cutoff: 1}\n"), 2), "");
  EXPECT_EQ(branch_difference(text(base), text(edited(base, "    steps: 300\n", "    steps: 300\n  - {name: more, steps: 5}\n")), 2), "");
}

TEST(ScenarioBranch, TheSnapshotsStageAndEverythingBeforeItMustAgree) {
  EXPECT_EQ(branch_difference(text(base), text(base, {"stages.2.steps=900"}), 2), "'stages[2]' ('load')");
  EXPECT_EQ(branch_difference(text(base), text(base, {"stages.0.steps=101"}), 1), "'stages[0]' ('pour')");
  EXPECT_EQ(branch_difference(text(base), text(base, {"contacts.0.friction=0.4"}), 0), "'contacts'");
  EXPECT_EQ(branch_difference(text(base), text(base, {"seed=4"}), 0), "'seed'");
  const std::string shorter = edited(base, "  - name: load\n    steps: 300\n", "");
  EXPECT_NE(branch_difference(text(base), text(shorter), 2).find("stage count"), std::string::npos);
}

}  // namespace
}  // namespace ballast::io
