// The engine pieces the point-load scenarios (scenarios/calibration/pls_*.yaml) stand on: walls
// switched off and on by stages (the disc -> cone swap), the rest pose of a cluster, and the
// incremental contact that lets a template's overlapping spheres be bonded without bursting.
#include "engine/generate/cluster_template.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/input_error.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <string>

namespace ballast::io {
namespace {

const std::string templates = std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/";

// One 5 mm sphere resting on a disc under gravity; a second disc below it starts disabled.
std::string switch_scenario(const std::string& stage_keys) {
  return "name: switch\n"
         "domain: {lo: [-0.05, -0.05, -0.05], hi: [0.05, 0.05, 0.05]}\n"
         "gravity: [0, 0, -9.81]\n"
         "local_damping: 0.5\n"
         "materials: [{name: rock, density: 2500}, {name: steel, density: 0}]\n"
         "contacts:\n"
         "  - {materials: [rock, rock], kn: 1.0e6, friction: 0.3}\n"
         "  - {materials: [rock, steel], kn: 1.0e6, friction: 0.3}\n"
         "particles: [{type: explicit, material: rock, spheres: [{position: [0, 0, 0.005], radius: 0.005}]}]\n"
         "walls:\n"
         "  - {name: upper, material: steel, type: disc, center: [0, 0, 0], axis: [0, 0, 1], radius: 0.02}\n"
         "  - {name: lower, material: steel, type: disc, center: [0, 0, -0.002], axis: [0, 0, 1], radius: 0.02,\n"
         "     enabled: false}\n"
         "stages:\n"
         "  - {name: rest, duration: 0.05}\n"
         "  - {name: swap, duration: 0.3" + stage_keys + "}\n";
}

// Records the vertical wall forces at the end of each stage.
class EndOfStage final : public RunObserver {
 public:
  void stage_finished(const System& sys, const StageProgress&, bool) override {
    upper.push_back(sys.walls[0].force.z());
    lower.push_back(sys.walls[1].force.z());
    height.push_back(sys.particles.x[0].z());
  }
  std::vector<double> upper, lower, height;
};

EndOfStage run_text(const std::string& text) {
  const spec::Scenario sc = parse_scenario(text, "switch.yaml");
  System sys;
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  EndOfStage obs;
  runner.run(obs);
  return obs;
}

TEST(PlsSetup, StageSwitchesWallsOffAndOn) {
  const double weight = 2500.0 * 4.0 / 3.0 * pi * 0.005 * 0.005 * 0.005 * 9.81;
  // Without a switch the sphere rests on the upper disc; the disabled lower disc carries nothing.
  const EndOfStage kept = run_text(switch_scenario(""));
  EXPECT_NEAR(-kept.upper[1], weight, 0.01 * weight);
  EXPECT_EQ(kept.lower[1], 0.0);
  // The swap: the upper disc off, the lower one on. The sphere drops 2 mm onto the lower disc.
  const EndOfStage swapped = run_text(switch_scenario(", disable_walls: [upper], enable_walls: [lower]"));
  EXPECT_NEAR(-swapped.upper[0], weight, 0.01 * weight);
  EXPECT_EQ(swapped.upper[1], 0.0);
  EXPECT_NEAR(-swapped.lower[1], weight, 0.05 * weight);
  EXPECT_NEAR(swapped.height[1], 0.003, 1e-4);
}

TEST(PlsSetup, WallListsAreChecked) {
  try {
    (void)parse_scenario(switch_scenario(", disable_walls: [uper]"), "switch.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stages[1].disable_walls[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'upper'"), std::string::npos) << e.what();
  }
  try {
    (void)parse_scenario(switch_scenario(", disable_walls: [upper], enable_walls: [upper]"), "switch.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both enabled and disabled"), std::string::npos) << e.what();
  }
}

// Principal variances (ascending) and axes of the placed spheres' volumes about their centroid
// (overlaps counted twice: an estimate independent of the engine's surface quadrature).
Eigen::SelfAdjointEigenSolver<Mat3> sphere_moments(const std::vector<SphereSeed>& s) {
  double vol = 0.0;
  Vec3 c = Vec3::Zero();
  for (const auto& b : s) {
    const double v = b.radius * b.radius * b.radius;
    vol += v;
    c += v * b.x;
  }
  c /= vol;
  Mat3 m = Mat3::Zero();
  for (const auto& b : s) {
    const double v = b.radius * b.radius * b.radius;
    const Vec3 d = b.x - c;
    m += v * (d * d.transpose() + Mat3::Identity() * (0.2 * b.radius * b.radius));
  }
  return Eigen::SelfAdjointEigenSolver<Mat3>(m / vol);
}

TEST(PlsSetup, RestPoseTurnsTheShortestAxisVertical) {
  // Templates 1 (thin) and 3 (flat) have well separated principal axes.
  for (const char* name : {"template_1.csv", "template_3.csv"}) {
    const ClusterTemplate t = read_template_csv(templates + name);
    const auto placed = place_cluster(t, 0.05, Vec3::Zero(), rest_orientation(t));
    const auto eig = sphere_moments(placed);
    // Smallest variance along z, largest along x (within a few degrees).
    EXPECT_GT(std::abs(eig.eigenvectors().col(0).z()), std::cos(5.0 * pi / 180.0)) << name;
    EXPECT_GT(std::abs(eig.eigenvectors().col(2).x()), std::cos(5.0 * pi / 180.0)) << name;
    // The extents follow: thinnest vertically.
    Vec3 lo = Vec3::Constant(1e9), hi = -lo;
    for (const auto& b : placed) {
      lo = lo.cwiseMin(b.x - Vec3::Constant(b.radius));
      hi = hi.cwiseMax(b.x + Vec3::Constant(b.radius));
    }
    const Vec3 ext = hi - lo;
    EXPECT_LT(ext.z(), ext.y()) << name;
    EXPECT_LT(ext.y(), ext.x()) << name;
    EXPECT_NEAR(ext.z(), describe(t).shortest * 0.05 / (2.0 * enclosing_sphere(t.spheres).radius), 0.002) << name;
  }
  // The schema key reaches the builder: same spheres as placing by hand.
  const std::string text =
      "name: rest\ndomain: {lo: [-0.1, -0.1, -0.1], hi: [0.1, 0.1, 0.1]}\n"
      "materials: [{name: b, density: 2500}]\ncontacts: [{materials: [b, b], kn: 1e6, friction: 0.3}]\n"
      "particles: [{type: cluster, material: b, template: " + templates + "template_3.csv, size: 0.047,\n"
      "             orientation: rest, center: [0, 0, 0]}]\nstages: [{name: s, steps: 1}]\n";
  System sys;
  build_system(parse_scenario(text, "rest.yaml"), sys);
  const ClusterTemplate t3 = read_template_csv(templates + "template_3.csv");
  const auto by_hand = place_cluster(t3, 0.047, Vec3::Zero(), rest_orientation(t3));
  ASSERT_EQ(sys.particles.n_owned, by_hand.size());
  for (std::size_t i = 0; i < by_hand.size(); ++i) EXPECT_LT((sys.particles.x[i] - by_hand[i].x).norm(), 1e-12);
}

// Two spheres of 5 mm overlapping by 30 % of R1 + R2, bonded (E*_bar = 1.2e8, sigma_c = 17 MPa):
// with an absolute contact the overlap pushes them apart until the bond carries
// kbar A u = k_contact (delta - u), i.e. sigma = E*_bar/L * delta * E*/(E* + E*_bar) = 33 MPa,
// twice the strength; with the incremental contact the bonded overlap carries no force.
std::string overlap_scenario(bool incremental, bool same_body = true) {
  return "name: overlap\ndomain: {lo: [-0.05, -0.05, -0.05], hi: [0.05, 0.05, 0.05]}\n"
         "materials: [{name: b, density: 2500}]\n"
         "contacts: [{materials: [b, b], emod: 1.2e9, friction: 0.3, same_body: " +
         std::string(same_body ? "true" : "false") + "}]\n"
         "bonds: [{materials: [b, b], gap: 2.0e-8, emod: 1.2e8, tensile_strength: 1.7e7, cohesion: 1.65e7,\n"
         "         friction_angle_deg: 55, same_body_only: false, incremental_contact: " +
         std::string(incremental ? "true" : "false") +
         "}]\n"
         "particles: [{type: explicit, material: b, spheres: [{position: [0, 0, 0], radius: 0.005, body: 0},\n"
         "            {position: [0.007, 0, 0], radius: 0.005, body: 0}]}]\n"
         "stages: [{name: bond, steps: 1, install_bonds: true}, {name: run, steps: 20000}]\n";
}

// Runs the two-sphere scenario to its end; returns the pair's surface gap (negative: overlap).
double run_overlap(bool incremental, bool same_body, System& sys) {
  const spec::Scenario sc = parse_scenario(overlap_scenario(incremental, same_body), "overlap.yaml");
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  RunObserver quiet;
  runner.run(quiet);
  return (sys.particles.x[1] - sys.particles.x[0]).norm() - 0.01;
}

TEST(PlsSetup, IncrementalContactHoldsABondedOverlap) {
  for (const bool incremental : {false, true}) {
    System sys;
    const double gap = run_overlap(incremental, true, sys);
    ASSERT_EQ(sys.bonds.size(), 1u);
    if (incremental) {
      EXPECT_EQ(sys.bonds.broken_total(), 0u);
      EXPECT_NEAR(gap, -0.003, 1e-9) << "the overlap stays: no force acts on the pair";
    } else {
      EXPECT_EQ(sys.bonds.broken_total(), 1u);
      EXPECT_GT(gap, -0.003 + 1e-4) << "the absolute contact pushed the pair apart";
    }
  }
}

// Under same_body: false the two mates never touch, so there is no overlap force to cancel: the
// incremental option must leave the pair alone instead of pulling the bond apart (it burst every
// bond of the point-load lumps before).
TEST(PlsSetup, IncrementalContactIsIdleWhereMatesDoNotTouch) {
  System sys;
  const double gap = run_overlap(true, false, sys);
  ASSERT_EQ(sys.bonds.size(), 1u);
  EXPECT_EQ(sys.bonds.section[0].overlap0, 0.0);
  EXPECT_EQ(sys.bonds.broken_total(), 0u);
  EXPECT_NEAR(gap, -0.003, 1e-9) << "nothing acts on the bonded pair at rest";
}


// The point-load scenario restarted inside its loading stage, after the disc -> cone swap: the
// snapshot keeps which walls are switched on and the bonds' install overlaps, so the continued
// run ends bit-identically where the uninterrupted one ended.
TEST(PlsSetup, RestartAfterTheSwapIsBitIdentical) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "ballast_pls_restart";
  fs::remove_all(dir);
  const std::string file = std::string(BALLAST_SOURCE_DIR) + "/scenarios/calibration/pls_template1.yaml";
  // A short, fast load: the swap ends at step 23,650 and the load at 26,804; the snapshot falls
  // in the load stage.
  const spec::Scenario sc = load_scenario(
      file, {"stages.load.travel.distance=0.0002", "stages.load.wall_motion.top.velocity=[0,0,-0.05]",
             "output.snapshot_every=25000", "output.progress_seconds=0"});
  const auto positions = [](const System& sys) {
    std::vector<std::array<double, 3>> out(sys.particles.n_owned);
    for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
      const auto id = static_cast<std::size_t>(sys.particles.id[i] - 1);
      out[id] = {sys.particles.x[i].x(), sys.particles.x[i].y(), sys.particles.x[i].z()};
    }
    return out;
  };
  System whole;
  build_system(sc, whole);
  {
    ScenarioRunner runner(sc, whole);
    runner.prepare();
    SnapshotWriter writer(sc, dir / "whole", false, true);
    ObserverFanOut fan;
    fan.add(writer);
    runner.run(fan);
  }
  ASSERT_GT(whole.step, 25000);
  System resumed;
  build_system(sc, resumed);
  RestoredState state;
  ResumePoint at;
  read_restart(snapshot_step_dir(dir / "whole", 25000), 0, 1, sc, state, at);
  ASSERT_EQ(sc.stages[at.progress.index].name, "load");
  ASSERT_EQ(state.walls.size(), 3u);
  EXPECT_FALSE(state.walls[0].enabled);  // disc
  EXPECT_TRUE(state.walls[2].enabled);   // bottom cone
  std::size_t relaxed = 0;
  for (const auto& s : state.bonds.section) relaxed += s.overlap0 > 0.0 ? 1 : 0;
  EXPECT_EQ(relaxed, state.bonds.size());
  resumed.restore(state);
  {
    ScenarioRunner runner(sc, resumed);
    RunObserver quiet;
    runner.resume(quiet, at);
  }
  EXPECT_EQ(resumed.step, whole.step);
  EXPECT_TRUE(positions(resumed) == positions(whole)) << "positions differ in some bit";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io
