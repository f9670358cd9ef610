#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

spec::Wall plane_wall(const std::string& name, const Vec3& point, const Vec3& normal, double area = 0.0) {
  spec::Wall w;
  w.name = name;
  w.material = "steel";
  w.geometry = spec::PlaneGeometry{point, normal};
  w.area = area;
  return w;
}

// A box of rock spheres on a lattice, 6 cm wide, with a platen above them.
spec::Scenario box_scenario() {
  spec::Scenario s;
  s.name = "box";
  s.domain_lo = Vec3(-0.01, -0.01, -0.01);
  s.domain_hi = Vec3(0.07, 0.07, 0.1);
  s.gravity = Vec3(0, 0, -9.81);
  s.local_damping = 0.7;
  s.skin = 5e-4;
  s.timestep.safety = 0.5;
  s.materials = {{"rock", 2500.0}, {"steel", 0.0}};
  spec::Contact rr;
  rr.material_a = rr.material_b = "rock";
  rr.emod = 1e8;
  rr.friction = 0.5;
  spec::Contact rs = rr;
  rs.material_b = "steel";
  rs.friction = 0.0;
  s.contacts = {rr, rs};
  spec::LatticeSource lattice;
  lattice.lo = Vec3(0, 0, 0);
  lattice.hi = Vec3(0.06, 0.06, 0.06);
  lattice.radius = 0.0029;
  lattice.spacing = 0.006;
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = lattice;
  s.particles = {src};
  s.walls = {plane_wall("floor", Vec3(0, 0, 0), Vec3(0, 0, 1)), plane_wall("west", Vec3(0, 0, 0), Vec3(1, 0, 0)),
             plane_wall("east", Vec3(0.06, 0, 0), Vec3(-1, 0, 0)), plane_wall("south", Vec3(0, 0, 0), Vec3(0, 1, 0)),
             plane_wall("north", Vec3(0, 0.06, 0), Vec3(0, -1, 0)),
             plane_wall("platen", Vec3(0, 0, 0.0605), Vec3(0, 0, -1), 0.0036)};
  return s;
}

const Wall& wall(const System& sys, const std::string& name) {
  for (const auto& w : sys.walls)
    if (w.name() == name) return w;
  throw std::runtime_error("no wall " + name);
}

// Samples the platen stress during the last steps of the run.
class StressProbe final : public RunObserver {
 public:
  explicit StressProbe(std::int64_t from) : from_(from) {}
  void step_done(const System& sys, const StageProgress&) override {
    if (sys.step < from_) return;
    const double s = wall(sys, "platen").stress();
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  double lo = 1e300, hi = -1e300;

 private:
  std::int64_t from_;
};

TEST(ScenarioRunner, ServoPlatenHoldsTargetStressWithinOnePercent) {
  spec::Scenario s = box_scenario();
  spec::WallMotion servo;
  servo.kind = spec::WallMotion::Kind::servo;
  servo.direction = Vec3(0, 0, -1);
  servo.target_stress = 20e3;
  servo.max_speed = 0.2;
  spec::Stage settle;
  settle.name = "settle";
  settle.steps = 3000;
  spec::Stage load;
  load.name = "load";
  load.steps = 12000;
  load.wall_motion = {{"platen", servo}};
  s.stages = {settle, load};
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  StressProbe probe(14000);
  runner.run(probe);
  EXPECT_GT(sys.stats().wall_contacts, 0);
  EXPECT_NEAR(probe.lo, 20e3, 200.0);
  EXPECT_NEAR(probe.hi, 20e3, 200.0);
}

TEST(ScenarioRunner, TravelStageStopsAtTheDistance) {
  spec::Scenario s = box_scenario();
  spec::WallMotion move;
  move.kind = spec::WallMotion::Kind::velocity;
  move.velocity = Vec3(0, 0, -0.1);
  spec::Stage press;
  press.name = "press";
  press.travel = spec::WallTravel{"platen", 1e-3};
  press.wall_motion = {{"platen", move}};
  s.stages = {press};
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  RunObserver none;
  runner.run(none);
  const double moved = -wall(sys, "platen").displacement().z();
  EXPECT_GE(moved, 1e-3);
  EXPECT_LT(moved, 1e-3 + 0.1 * sys.settings.dt * 1.0001);
}

TEST(ScenarioRunner, RefusesATimeStepAboveCritical) {
  spec::Scenario s = box_scenario();
  spec::Stage run;
  run.name = "run";
  run.steps = 10;
  s.stages = {run};
  s.timestep.fixed = 1e-3;  // far above sqrt(m / k) ~ 1e-5 s for these spheres
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  EXPECT_THROW(runner.prepare(), UnsafeTimestep);
  s.timestep.allow_above_critical = true;
  System sys2;
  build_system(s, sys2);
  ScenarioRunner runner2(s, sys2);
  EXPECT_NO_THROW(runner2.prepare());
}

TEST(ScenarioRunner, SettlingStageEndsOnSolveRatio) {
  spec::Scenario s = box_scenario();
  spec::Stage settle;
  settle.name = "settle";
  settle.solve_ratio = 1e-3;
  settle.max_steps = 200000;
  s.stages = {settle};
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  RunObserver none;
  runner.run(none);
  EXPECT_LT(sys.step, 200000);
  EXPECT_LE(sys.solve_ratio(), 1e-3);
  // Settled under gravity: the floor carries the weight of the spheres.
  double weight = 0.0;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) weight += sys.particles.mass[i] * 9.81;
  EXPECT_NEAR(wall(sys, "floor").force.z(), -weight, 0.02 * weight);
}

// A sphere that cannot roll on a floor, with gravity tilted so that tan(theta) = 3 / 9.81 = 0.31.
// The top-level friction 0.1 lets it slide at a = 3 - 0.1 g; the first stage raises the friction
// to 0.5, which holds it. The second stage runs with the top-level law again.
spec::Scenario tilted_floor_scenario() {
  spec::Scenario s;
  s.name = "tilted";
  s.domain_lo = Vec3(-0.05, -0.05, -0.01);
  s.domain_hi = Vec3(0.05, 0.05, 0.05);
  s.gravity = Vec3(3.0, 0, -9.81);
  s.skin = 5e-4;
  s.timestep.safety = 0.5;
  s.materials = {{"rock", 2500.0}, {"steel", 0.0}};
  spec::Contact rs;
  rs.material_a = "rock";
  rs.material_b = "steel";
  rs.emod = 1e8;
  rs.friction = 0.1;
  spec::Contact rr = rs;  // the builder wants a law for every pair of sphere materials
  rr.material_b = "rock";
  s.contacts = {rs, rr};
  spec::ExplicitSphere sphere;
  sphere.position = Vec3(0, 0, 0.005);
  sphere.radius = 0.005;
  sphere.fixity = fix_rotation;  // it slides, it cannot roll
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = spec::ExplicitSource{{sphere}};
  s.particles = {src};
  s.walls = {plane_wall("floor", Vec3(0, 0, 0), Vec3(0, 0, 1))};
  spec::Stage held;
  held.name = "held";
  held.duration = 0.05;
  held.contacts = {spec::ContactChange{"rock", "steel", 0.5, std::nullopt}};
  spec::Stage slide;
  slide.name = "slide";
  slide.duration = 0.05;
  s.stages = {held, slide};
  return s;
}

// Records the friction of the rock-steel law and the sphere's x at each stage's start and end.
class FrictionProbe final : public RunObserver {
 public:
  void stage_started(const System& sys, const StageProgress&) override {
    mu_at_start.push_back(sys.laws.contact(0, 1)->mu);
    x_at_start.push_back(sys.particles.x[0].x());
  }
  void stage_finished(const System& sys, const StageProgress&, bool) override { x_at_end.push_back(sys.particles.x[0].x()); }
  std::vector<double> mu_at_start, x_at_start, x_at_end;
};

TEST(ScenarioRunner, StageContactChangeLastsItsStage) {
  const spec::Scenario s = tilted_floor_scenario();
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  FrictionProbe probe;
  runner.run(probe);
  ASSERT_EQ(probe.mu_at_start.size(), 2u);
  EXPECT_EQ(probe.mu_at_start[0], 0.5);
  EXPECT_EQ(probe.mu_at_start[1], 0.1);
  EXPECT_EQ(sys.laws.contact(0, 1)->mu, 0.1);
  // Held: only the shear spring's give, m g sin / ks ~ 1e-7 m.
  EXPECT_LT(std::abs(probe.x_at_end[0] - probe.x_at_start[0]), 1e-6);
  // Sliding from rest: x = (3 - 0.1 g) t^2 / 2 = 2.52 mm in 0.05 s (the spring's release is ~1e-7).
  const double slid = probe.x_at_end[1] - probe.x_at_start[1];
  EXPECT_NEAR(slid, 0.5 * (3.0 - 0.1 * 9.81) * 0.05 * 0.05, 0.02 * 2.52e-3);
}

// Resuming inside the stage that changes the law applies the change again.
TEST(ScenarioRunner, ResumeInsideAStageAppliesItsContactChange) {
  const spec::Scenario s = tilted_floor_scenario();
  System sys;
  build_system(s, sys);
  ScenarioRunner runner(s, sys);
  runner.prepare();
  ResumePoint at;
  at.progress.index = 0;
  at.progress.steps = 0;
  FrictionProbe probe;
  runner.resume(probe, at);
  ASSERT_EQ(probe.mu_at_start.size(), 2u);
  EXPECT_EQ(probe.mu_at_start[0], 0.5);
  EXPECT_LT(std::abs(probe.x_at_end[0] - probe.x_at_start[0]), 1e-6);
}

TEST(Builder, NamesTheMissingContactLaw) {
  spec::Scenario s = box_scenario();
  s.contacts.pop_back();  // no rock-steel law
  spec::Stage run;
  run.name = "run";
  run.steps = 1;
  s.stages = {run};
  System sys;
  try {
    build_system(s, sys);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no contact law between wall 'floor'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ballast
