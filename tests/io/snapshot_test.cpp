// Per-rank snapshots and their merge on one rank: file contents, the XDMF description checked
// against the HDF5 datasets, and the refusals (truncated, missing, existing files).

#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"
#include "io/snapshot_merge.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>

namespace ballast::io {
namespace {
namespace fs = std::filesystem;

const std::string tiny = std::string(BALLAST_SOURCE_DIR) + "/tests/io/data/tiny_bonded.yaml";

/// A fresh directory under the build's temp area, removed at the end of the test.
class SnapshotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ballast_snapshot_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs the tiny scenario for `steps` squeeze steps with snapshots every `every` steps.
  spec::Scenario run(std::int64_t steps, std::int64_t every, bool overwrite = false,
                     const std::vector<std::string>& extra = {}) {
    std::vector<std::string> overrides = {"stages.1.steps=" + std::to_string(steps),
                                          "output.snapshot_every=" + std::to_string(every)};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    spec::Scenario sc = load_scenario(tiny, overrides);
    System system;
    build_system(sc, system);
    ScenarioRunner runner(sc, system);
    runner.prepare();
    SnapshotWriter writer(sc, dir_, overwrite, true);
    ObserverFanOut fan;
    fan.add(writer);
    runner.run(fan);
    spheres_ = static_cast<std::int64_t>(system.particles.n_owned);
    bonds_ = static_cast<std::int64_t>(system.bonds.size());
    final_ = by_id(system.particles);
    final_step_ = system.step;
    final_walls_.clear();
    for (const Wall& w : system.walls) final_walls_.push_back(w.displacement());
    return sc;
  }

  /// Positions, velocities and angular velocities keyed by ID (exact doubles).
  static std::map<ParticleId, std::array<double, 9>> by_id(const Particles& p) {
    std::map<ParticleId, std::array<double, 9>> out;
    for (std::size_t i = 0; i < p.n_owned; ++i)
      out[p.id[i]] = {p.x[i].x(), p.x[i].y(), p.x[i].z(), p.v[i].x(), p.v[i].y(), p.v[i].z(),
                      p.w[i].x(), p.w[i].y(), p.w[i].z()};
    return out;
  }

  /// Continues `system` (restored from a snapshot at `at`) to the end of `sc`, writing snapshots
  /// as the original run did, and counts the spheres whose position or velocity differ in any
  /// bit from `reference`.
  std::size_t differences_after_resume(const spec::Scenario& sc, System& system, const ResumePoint& at,
                                       const std::map<ParticleId, std::array<double, 9>>& reference) {
    ScenarioRunner runner(sc, system);
    SnapshotWriter writer(sc, dir_ / "restart", true, true);
    ObserverFanOut fan;
    fan.add(writer);
    runner.resume(fan, at);
    EXPECT_EQ(system.step, final_step_);
    const auto restarted = by_id(system.particles);
    EXPECT_EQ(restarted.size(), reference.size());
    std::size_t differ = 0;
    for (const auto& [id, values] : reference) differ += restarted.count(id) == 0 || restarted.at(id) != values ? 1 : 0;
    return differ;
  }

  /// Builds `sc` into `system` and restores it from this run's snapshot at `step` (1 rank).
  void restore_from(const spec::Scenario& sc, std::int64_t step, System& system, RestoredState& state, ResumePoint& at) {
    build_system(sc, system);
    read_restart(snapshot_step_dir(dir_, step), 0, 1, sc, state, at);
    system.restore(state);
  }

  fs::path dir_;
  std::int64_t spheres_ = 0, bonds_ = 0;
  std::map<ParticleId, std::array<double, 9>> final_;
  std::int64_t final_step_ = 0;
  std::vector<Vec3> final_walls_;  ///< wall displacements at the end
};

TEST_F(SnapshotTest, WritesOneFilePerStepWithHeader) {
  const spec::Scenario sc = run(100, 50);
  for (const std::int64_t step : {50, 100}) {
    const fs::path file = snapshot_rank_file(snapshot_step_dir(dir_, step), 0);
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_FALSE(fs::exists(file.string() + ".tmp"));
    const SnapshotHeader h = read_snapshot_header(file);
    EXPECT_EQ(h.step, step);
    EXPECT_EQ(h.rank, 0);
    EXPECT_EQ(h.ranks, 1);
    EXPECT_EQ(h.cycle, 0);
    EXPECT_EQ(h.scenario_hash, scenario_hash(sc));
    EXPECT_EQ(h.spheres, spheres_);
    EXPECT_EQ(h.total_spheres, spheres_);
    EXPECT_EQ(h.bonds, bonds_);
    EXPECT_FALSE(h.git_revision.empty());
    EXPECT_EQ(h.engine_version, engine_version());
    EXPECT_GT(h.time, 0.0);
  }
  EXPECT_EQ(dataset_shape(snapshot_rank_file(snapshot_step_dir(dir_, 50), 0), "/spheres/position"),
            (std::vector<std::uint64_t>{static_cast<std::uint64_t>(spheres_), 3}));
}

TEST_F(SnapshotTest, TheRunsEndIsWrittenBetweenRegularSteps) {
  // The bond step and 100 squeeze steps end at step 101, past the regular snapshot at 100: the
  // end is written too, and a restart from it has nothing left to run.
  const spec::Scenario sc = run(100, 50);
  ASSERT_EQ(final_step_, 101);
  for (const std::int64_t step : {50, 100, 101})
    EXPECT_TRUE(fs::exists(snapshot_rank_file(snapshot_step_dir(dir_, step), 0))) << step;
  EXPECT_EQ(read_snapshot_header(snapshot_rank_file(snapshot_step_dir(dir_, 101), 0)).step, 101);
  const auto reference = final_;
  System system;
  RestoredState state;
  ResumePoint at;
  restore_from(sc, 101, system, state, at);
  EXPECT_EQ(at.progress.index, 1U);
  EXPECT_EQ(at.progress.steps, 100);
  EXPECT_EQ(differences_after_resume(sc, system, at, reference), 0U);
  // A run that ends on a regular step writes it once.
  run(99, 50, true);
  EXPECT_TRUE(fs::exists(snapshot_rank_file(snapshot_step_dir(dir_, 100), 0)));
  EXPECT_FALSE(fs::exists(snapshot_step_dir(dir_, 101)));
}

TEST_F(SnapshotTest, HashDependsOnOverrides) {
  spec::Scenario a = load_scenario(tiny);
  spec::Scenario b = load_scenario(tiny, {"stages.1.steps=10"});
  EXPECT_NE(scenario_hash(a), scenario_hash(b));
  EXPECT_EQ(scenario_hash(a), scenario_hash(load_scenario(tiny)));
}

TEST_F(SnapshotTest, RefusesEarlierSnapshotsWithoutOverwrite) {
  run(50, 50);
  EXPECT_THROW(run(50, 50), SnapshotError);
  EXPECT_NO_THROW(run(50, 50, true));  // --overwrite replaces them
  EXPECT_TRUE(fs::exists(snapshot_rank_file(snapshot_step_dir(dir_, 50), 0)));
}

TEST_F(SnapshotTest, MergedXdmfMatchesDatasets) {
  run(99, 100);  // the bond step and 99 more: the regular snapshot at step 100 is also the end
  const MergeReport report = merge_run(dir_, false);
  ASSERT_TRUE(report.problems.empty()) << report.problems.front();
  ASSERT_EQ(report.merged.size(), 1U);
  const MergedStep& m = report.merged.front();
  EXPECT_EQ(m.spheres, spheres_);
  EXPECT_EQ(m.bonds, bonds_);
  std::ifstream in(m.xdmf);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  // Every DataItem names a dataset of the merged file with exactly the stated dimensions.
  const std::regex item(R"re(<DataItem Dimensions="([0-9 ]+)"[^>]*>([^:<]+):([^<]+)</DataItem>)re");
  int items = 0;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), item); it != std::sregex_iterator(); ++it, ++items) {
    const std::string file = (*it)[2], path = (*it)[3];
    EXPECT_EQ(file, m.h5.filename().string());
    std::vector<std::uint64_t> dims;
    std::istringstream ds((*it)[1].str());
    for (std::uint64_t d = 0; ds >> d;) dims.push_back(d);
    EXPECT_EQ(dataset_shape(m.xdmf.parent_path() / file, path), dims) << path;
  }
  EXPECT_EQ(items, 12);  // 9 for the spheres grid, 3 for the bonds grid
  EXPECT_NE(xml.find("TopologyType=\"Polyline\" NumberOfElements=\"" + std::to_string(bonds_) + "\""), std::string::npos);
  EXPECT_NE(xml.find("TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(spheres_) + "\""),
            std::string::npos);
  // A second merge does not replace the first without being asked.
  const MergeReport again = merge_run(dir_, false);
  ASSERT_EQ(again.problems.size(), 1U);
  EXPECT_NE(again.problems[0].find("exists already"), std::string::npos) << again.problems[0];
  EXPECT_TRUE(merge_run(dir_, true).problems.empty());
}

TEST_F(SnapshotTest, TruncatedRankFileIsNamedAndNothingIsWritten) {
  run(50, 50);
  const fs::path step = snapshot_step_dir(dir_, 50);
  const fs::path file = snapshot_rank_file(step, 0);
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_THROW(read_snapshot_header(file), SnapshotError);
  try {
    merge_step(step, dir_ / "merged", false);
    FAIL() << "merge of a truncated file succeeded";
  } catch (const SnapshotError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated or corrupt"), std::string::npos) << msg;
  }
  EXPECT_FALSE(fs::exists(dir_ / "merged" / "step_000000050.h5"));
}

TEST_F(SnapshotTest, InterruptedWriteIsReportedAsMissing) {
  run(50, 50);
  const fs::path step = snapshot_step_dir(dir_, 50);
  const fs::path file = snapshot_rank_file(step, 0);
  fs::rename(file, file.string() + ".tmp");  // what a kill between write and rename leaves
  try {
    merge_step(step, dir_ / "merged", false);
    FAIL() << "merge of an interrupted step succeeded";
  } catch (const SnapshotError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("rank_0000.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("interrupted"), std::string::npos) << msg;
  }
}

TEST_F(SnapshotTest, GarbageFileIsNotASnapshot) {
  const fs::path file = dir_ / "rank_0000.h5";
  std::ofstream(file) << "not hdf5";
  try {
    (void)read_snapshot_header(file);
    FAIL();
  } catch (const SnapshotError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": not an HDF5 file"), std::string::npos) << e.what();
  }
}

TEST_F(SnapshotTest, RestartContinuesBitIdentically) {
  // N = 200 steps of squeezing (bonds breaking) with a snapshot halfway; the restart from it
  // must end exactly where the uninterrupted run ended.
  const spec::Scenario sc = run(200, 100);
  const auto reference = final_;
  System system;
  RestoredState state;
  ResumePoint at;
  restore_from(sc, 100, system, state, at);
  EXPECT_EQ(state.step, 100);
  EXPECT_EQ(at.progress.index, 1U);
  EXPECT_EQ(differences_after_resume(sc, system, at, reference), 0U) << "spheres whose position or velocity differ in any bit";
  EXPECT_GT(system.bonds.broken_total(), 0U);
}

TEST_F(SnapshotTest, RestartKeepsTheNonlinearBondState) {
  // The plastic displacement (elasto-plastic bond) and the normal displacement (crack closure)
  // of every bond go into the snapshot: without them the restarted bonds would answer with the
  // virgin law and the run would part from the uninterrupted one.
  for (const std::vector<std::string>& law : {std::vector<std::string>{"bonds.0.yield_stress=2.0e5", "bonds.0.hardening_ratio=0.3"},
                                              std::vector<std::string>{"bonds.0.crack_density=0.6", "bonds.0.closure_strain=1.0e-3"}}) {
    SCOPED_TRACE(law.front());
    const spec::Scenario sc = run(200, 100, true, law);
    const auto reference = final_;
    System system;
    RestoredState state;
    ResumePoint at;
    restore_from(sc, 100, system, state, at);
    double plastic = 0.0, normal = 0.0;
    for (const BondState& st : state.bonds.state) {
      plastic = std::max(plastic, std::abs(st.up));
      normal = std::max(normal, std::abs(st.un));
    }
    EXPECT_GT(normal, 0.0);  // the snapshot carries the state (else the check below is empty)
    if (law.front().find("yield") != std::string::npos) {
      EXPECT_GT(plastic, 0.0);
    }
    EXPECT_EQ(differences_after_resume(sc, system, at, reference), 0U) << "spheres whose position or velocity differ in any bit";
  }
}

TEST_F(SnapshotTest, RestartKeepsTheCycleServoState) {
  // The top platen, lowered onto the block (whose top is at 0.0753197 m), cycles its force at
  // 10 kHz (83 steps a cycle) while the bottom one stays; the snapshot at step 100 falls inside
  // the second cycle, so the servo's path and its half-summed fit must travel with it.
  const spec::Scenario sc = run(200, 100, true,
                                {"walls.1.point=[0, 0, 0.0753195]", "stages.1.wall_motion.bottom={type: fixed}",
                                 "stages.1.wall_motion.top={type: cycle_servo, direction: [0, 0, -1], target_force: 200, "
                                 "cyclic_amplitude: 150, cyclic_frequency: 1.0e4, travel_amplitude: 1.0e-7}"});
  const auto reference = final_;
  System system;
  RestoredState state;
  ResumePoint at;
  restore_from(sc, 100, system, state, at);
  ASSERT_EQ(state.walls.size(), 2u);
  EXPECT_EQ(state.walls[1].drive.kind, WallDrive::Kind::cycle_servo);
  EXPECT_DOUBLE_EQ(state.walls[1].drive.travel_amplitude, 1e-7);
  EXPECT_EQ(state.walls[1].cycle_servo.cycle, 1);
  EXPECT_TRUE(state.walls[1].cycle_servo.has_met);
  EXPECT_GT(state.walls[1].cycle_servo.normal[0], 0.0);  // samples of the cycle under way
  EXPECT_GT(state.walls[1].force.z(), 1.0) << "the platen must press the block for the comparison to mean anything";
  EXPECT_EQ(differences_after_resume(sc, system, at, reference), 0U) << "spheres whose position or velocity differ in any bit";
  EXPECT_EQ(system.walls[1].displacement(), final_walls_[1]);
}

TEST_F(SnapshotTest, ACyclicTestsSnapshotsRecordTheCyclesCompleted) {
  // The squeeze stage starts at step 1 (dt = 1.1507e-6 s), so step n is (n - 1) f dt periods into
  // it. A cycle ends at its load minimum, a quarter period before the whole period is over:
  // at 1e4 Hz steps 100 and 200 are 1.14 and 2.29 periods in (cycles 1 and 2 done); at 1.6e4 Hz
  // they are 1.82 periods in, past 1.75 (2 done), and 3.66 (3).
  for (const auto& [frequency, at100, at200] : {std::tuple{"1.0e4", 1, 2}, std::tuple{"1.6e4", 2, 3}}) {
    run(200, 100, true,
        {"walls.1.point=[0, 0, 0.0753195]", "stages.1.wall_motion.bottom={type: fixed}",
         std::string("stages.1.wall_motion.top={type: cycle_servo, direction: [0, 0, -1], target_force: 200, "
                     "cyclic_amplitude: 150, cyclic_frequency: ") + frequency + ", travel_amplitude: 1.0e-7}",
         std::string("measure={test: cyclic, stage: squeeze, force: [top], gauge: [bottom, top], area: 0.0064, "
                     "frequency: ") + frequency + "}"});
    const SnapshotHeader h100 = read_snapshot_header(snapshot_rank_file(snapshot_step_dir(dir_, 100), 0));
    const SnapshotHeader h200 = read_snapshot_header(snapshot_rank_file(snapshot_step_dir(dir_, 200), 0));
    EXPECT_NEAR(h100.time, 100 * 1.1507e-6, 1e-9) << "the step the comment's numbers assume";
    EXPECT_EQ(h100.cycle, at100) << frequency << " Hz";
    EXPECT_EQ(h200.cycle, at200) << frequency << " Hz";
  }
}

TEST_F(SnapshotTest, BranchContinuesUnderAScenarioThatAgreesUpToTheSnapshotsStage) {
  run(200, 100);
  const auto reference = final_;
  RestoredState state;
  ResumePoint at;
  // Another output directory: a different scenario (hash), but nothing that has happened differs.
  const spec::Scenario moved = load_scenario(tiny, {"stages.1.steps=200", "output.snapshot_every=100", "output.directory=elsewhere"});
  EXPECT_THROW(read_restart(snapshot_step_dir(dir_, 100), 0, 1, moved, state, at), SnapshotError);
  System system;
  build_system(moved, system);
  read_restart(snapshot_step_dir(dir_, 100), 0, 1, moved, state, at, true);
  system.restore(state);
  EXPECT_EQ(differences_after_resume(moved, system, at, reference), 0U);
  // The squeeze the snapshot is in may not change.
  const spec::Scenario longer = load_scenario(tiny, {"stages.1.steps=300", "output.snapshot_every=100"});
  try {
    read_restart(snapshot_step_dir(dir_, 100), 0, 1, longer, state, at, true);
    ADD_FAILURE() << "a branch that changes the snapshot's own stage was accepted";
  } catch (const SnapshotError& e) {
    EXPECT_NE(std::string(e.what()).find("'stages[1]' ('squeeze')"), std::string::npos) << e.what();
  }
}

TEST_F(SnapshotTest, RestartOnAnotherRankCountTakesTheWholeModelAndRefusesOtherScenarios) {
  const spec::Scenario sc = run(50, 50);
  RestoredState state;
  ResumePoint at;
  read_restart(snapshot_step_dir(dir_, 50), 0, 1, sc, state, at);
  // Rank 1 of a 2-rank restart of this 1-rank snapshot: every sphere and bond (the halo keeps
  // its own part later), but neither the break log nor the energy ledger of old rank 0.
  RestoredState second;
  ResumePoint at2;
  read_restart(snapshot_step_dir(dir_, 50), 1, 2, sc, second, at2);
  EXPECT_EQ(second.particles.n_owned, state.particles.n_owned);
  EXPECT_EQ(second.bonds.size(), state.bonds.size());
  EXPECT_TRUE(second.bonds.breaks.empty());
  EXPECT_EQ(second.energy.dashpot, 0.0);
  EXPECT_EQ(at2.progress.index, at.progress.index);
  EXPECT_EQ(at2.progress.steps, at.progress.steps);
  const spec::Scenario other = load_scenario(tiny, {"stages.1.steps=7"});
  try {
    read_restart(snapshot_step_dir(dir_, 50), 0, 1, other, state, at);
    FAIL();
  } catch (const SnapshotError& e) {
    EXPECT_NE(std::string(e.what()).find("another scenario"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_restart(snapshot_step_dir(dir_, 60), 0, 1, sc, state, at), SnapshotError);
}

}  // namespace
}  // namespace ballast::io
