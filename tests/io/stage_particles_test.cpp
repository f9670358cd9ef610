// The stage key `add_particles`: spheres generated when a stage starts, around the spheres in
// place, with new IDs and bodies; fixed-position sources refused on overlap or lifted clear;
// bonds of the new clusters only; inertial masses at once; a restart after the addition does not
// add again.
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "engine/scenario/stage_particles.hpp"
#include "io/input_error.hpp"
#include "io/run_output.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"
#include "tests/io/serial_run.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace ballast::io {
namespace {
namespace fs = std::filesystem;

const std::string templates = std::string(BALLAST_SOURCE_DIR) + "/scenarios/templates/";

/// A 0.2 m box with 6 clusters in its lower half (bonded by the first stage); `stages` follow.
std::string scenario(const std::string& stages, const std::string& top = "timestep: {safety: 0.5}\n") {
  return "name: staged\n"
         "seed: 5\n"
         "domain: {lo: [0, 0, 0], hi: [0.2, 0.2, 0.3]}\n"
         "gravity: [0, 0, -9.81]\n" + top +
         "materials: [{name: ballast, density: 2500}, {name: pebble, density: 2000}, {name: steel, density: 0}]\n"
         "contacts:\n"
         "  - {materials: [ballast, ballast], emod: 1.2e8, friction: 0.3, same_body: false}\n"
         "  - {materials: [ballast, pebble], emod: 1.2e8, friction: 0.3}\n"
         "  - {materials: [pebble, pebble], emod: 1.2e8, friction: 0.3}\n"
         "  - {materials: [ballast, steel], emod: 1.2e8, friction: 0.3}\n"
         "  - {materials: [pebble, steel], emod: 1.2e8, friction: 0.3}\n"
         "bonds: [{materials: [ballast, ballast], gap: 2.0e-8, emod: 1.2e8, tensile_strength: 1.7e7,\n"
         "         cohesion: 1.65e7, friction_angle_deg: 55}]\n"
         "particles:\n"
         "  - {type: clusters, material: ballast, templates: [" + templates + "template_1.csv, " + templates +
         "template_2.csv],\n"
         "     psd: [{size: 0.03, passing: 0}, {size: 0.04, passing: 100}], lo: [0, 0, 0], hi: [0.2, 0.2, 0.1],\n"
         "     count: 6}\n"
         "walls: [{name: floor, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
         "stages:\n"
         "  - {name: bond, steps: 1, install_bonds: true}\n" + stages;
}

/// The stage that adds 4 clusters and 150 pebbles to the whole box, around the 6 in place.
const std::string add_stage =
    "  - name: add\n"
    "    steps: 2\n"
    "    install_bonds: true\n"
    "    add_particles:\n"
    "      - {type: clusters, material: ballast, templates: [" + templates + "template_3.csv],\n"
    "         psd: [{size: 0.03, passing: 0}, {size: 0.04, passing: 100}], lo: [0, 0, 0], hi: [0.2, 0.2, 0.2],\n"
    "         count: 4}\n"
    "      - {type: random, material: pebble, lo: [0, 0, 0], hi: [0.2, 0.2, 0.2], radius_min: 0.004,\n"
    "         radius_max: 0.008, count: 150}\n";

struct Sphere {
  ParticleId id;
  Vec3 x;
  double r;
  BodyId body;
  MaterialIndex material;
};

std::vector<Sphere> spheres_of(const System& sys) {
  std::vector<Sphere> out;
  const Particles& p = sys.particles;
  for (std::size_t i = 0; i < p.n_owned; ++i) out.push_back({p.id[i], p.x[i], p.radius[i], p.body[i], p.material[i]});
  return out;
}

/// Keeps the spheres and bond count at the start of each stage (after its start actions).
class StageStarts : public RunObserver {
 public:
  void stage_started(const System& system, const StageProgress& progress) override {
    spheres[progress.index] = spheres_of(system);
    bonds[progress.index] = system.bonds.size();
  }
  std::map<std::size_t, std::vector<Sphere>> spheres;
  std::map<std::size_t, std::size_t> bonds;
};

StageStarts run(const spec::Scenario& sc, System& sys) {
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  StageStarts seen;
  runner.run(seen);
  return seen;
}

/// Pairs of spheres of different bodies (or no body) closer than their radius sum.
std::size_t overlapping_pairs(const std::vector<Sphere>& s) {
  std::size_t n = 0;
  for (std::size_t a = 0; a < s.size(); ++a)
    for (std::size_t b = a + 1; b < s.size(); ++b) {
      if (s[a].body >= 0 && s[a].body == s[b].body) continue;
      if ((s[a].x - s[b].x).norm() < s[a].r + s[b].r) ++n;
    }
  return n;
}

TEST(StageParticles, AddsAroundTheSpheresInPlaceWithNewIdsAndBodies) {
  const spec::Scenario sc = parse_scenario(scenario(add_stage), "staged.yaml");
  ASSERT_EQ(sc.stages[1].add_particles.size(), 2u);
  System sys;
  const StageStarts seen = run(sc, sys);
  const auto& before = seen.spheres.at(0);
  const auto& after = seen.spheres.at(1);
  ParticleId max_id = 0;
  BodyId max_body = -1;
  for (const auto& s : before) {
    max_id = std::max(max_id, s.id);
    max_body = std::max(max_body, s.body);
  }
  std::set<ParticleId> ids;
  std::set<BodyId> new_bodies;
  std::size_t pebbles = 0, new_cluster_spheres = 0, outside = 0;
  for (const auto& s : after) {
    ids.insert(s.id);
    if (s.id <= max_id) continue;
    for (int a = 0; a < 3; ++a)
      if (s.x[a] - s.r < 0.0 || s.x[a] + s.r > 0.2) ++outside;
    if (s.body >= 0) {
      EXPECT_GT(s.body, max_body) << "sphere " << s.id;
      new_bodies.insert(s.body);
      ++new_cluster_spheres;
    } else {
      ++pebbles;
    }
  }
  EXPECT_EQ(ids.size(), after.size()) << "IDs are unique";
  EXPECT_EQ(pebbles, 150u);
  EXPECT_EQ(new_bodies.size(), 4u);
  EXPECT_EQ(new_cluster_spheres, 4u * 41u) << "template 3 has 41 spheres";
  EXPECT_EQ(after.size(), before.size() + 150u + 4u * 41u);
  EXPECT_EQ(outside, 0u) << "new spheres reaching out of their box";
  // The old clusters were in the lower half of the new spheres' box: the new ones went around them.
  EXPECT_EQ(overlapping_pairs(after), 0u);
  EXPECT_EQ(sys.particles.n_owned, after.size());
}

TEST(StageParticles, BodiesTableListsTheClustersOfEveryStage) {
  const fs::path dir = fs::temp_directory_path() / "ballast_stage_particles_bodies";
  prepare_output_directory(dir, true);
  const spec::Scenario sc = parse_scenario(scenario(add_stage), "staged.yaml");
  System sys;
  test::run_with_output(sc, dir, sys);
  // 6 clusters from the start (templates 1 and 2), 4 from the stage (template 3); pebbles have no body.
  const std::vector<BodyRecord> bodies = read_body_table(dir / "bodies.csv");
  ASSERT_EQ(bodies.size(), 10u);
  std::set<BodyId> ids;
  int third = 0;
  for (const auto& b : bodies) {
    ids.insert(b.body);
    third += b.template_name == "template_3" ? 1 : 0;
    EXPECT_GE(b.graded_size, 0.03) << "body " << b.body;  // the psd's range
    EXPECT_LE(b.graded_size, 0.04) << "body " << b.body;
  }
  EXPECT_EQ(ids.size(), 10u);
  EXPECT_EQ(third, 4);
  std::set<BodyId> in_place(sys.particles.body.begin(), sys.particles.body.begin() + sys.particles.n_owned);
  for (const BodyId id : ids) EXPECT_EQ(in_place.count(id), 1u) << "body " << id;

  // A restart takes its source's records for the bodies it does not list; each body once.
  std::vector<BodyRecord> restarted(bodies.begin(), bodies.begin() + 6);
  restarted.push_back(bodies[7]);
  merge_body_records(restarted, bodies);
  ASSERT_EQ(restarted.size(), 10u);
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    EXPECT_EQ(restarted[k].body, bodies[k].body);
    EXPECT_EQ(restarted[k].template_name, bodies[k].template_name);
    EXPECT_EQ(restarted[k].graded_size, bodies[k].graded_size);  // %.10g round trip of the written table
  }
  restarted.push_back(bodies[0]);
  write_body_table(dir / "again.csv", restarted);
  EXPECT_EQ(read_body_table(dir / "again.csv").size(), 10u);
}

TEST(StageParticles, BodiesTableErrorsNameTheLine) {
  const fs::path file = fs::temp_directory_path() / "ballast_bad_bodies.csv";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fputs("body,template_index,template,size,graded_size\n3,0,template_1,0.05,0.04\n4,x,template_2,0.05\n", f);
    std::fclose(f);
  }
  try {
    (void)read_body_table(file);
    FAIL() << "a short row was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ballast_bad_bodies.csv:3"), std::string::npos) << e.what();
  }
}

TEST(StageParticles, BondsOnlyTheNewClustersAndKeepsTheOldBonds) {
  const spec::Scenario sc = parse_scenario(scenario(add_stage), "staged.yaml");
  System sys;
  const StageStarts seen = run(sc, sys);
  // Independent count: sphere pairs of one body within the bond gap, over all spheres.
  const auto count_pairs = [](const std::vector<Sphere>& s) {
    std::size_t n = 0;
    for (std::size_t a = 0; a < s.size(); ++a)
      for (std::size_t b = a + 1; b < s.size(); ++b)
        if (s[a].body >= 0 && s[a].body == s[b].body && (s[a].x - s[b].x).norm() - s[a].r - s[b].r <= 2.0e-8) ++n;
    return n;
  };
  EXPECT_EQ(seen.bonds.at(0), count_pairs(seen.spheres.at(0)));
  EXPECT_GT(seen.bonds.at(0), 0u);
  // The second install found the old pairs again and skipped them: no pair holds two bonds.
  EXPECT_EQ(seen.bonds.at(1), count_pairs(seen.spheres.at(1)));
  EXPECT_GT(seen.bonds.at(1), seen.bonds.at(0));
}

TEST(StageParticles, SameScenarioSameSpheres) {
  const spec::Scenario sc = parse_scenario(scenario(add_stage), "staged.yaml");
  System a, b;
  const auto first = run(sc, a).spheres.at(1);
  const auto second = run(sc, b).spheres.at(1);
  ASSERT_EQ(first.size(), second.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < first.size(); ++k)
    differ += first[k].id != second[k].id || first[k].x != second[k].x || first[k].r != second[k].r ? 1 : 0;
  EXPECT_EQ(differ, 0u);
}

TEST(StageParticles, FixedSourceOverlapIsRefusedOrLiftedClear) {
  // A pebble over the floor sphere at plan offset h = 3 mm: lifted to touch it,
  // z = z0 + sqrt((R + r)^2 - h^2).
  const std::string base =
      "name: lift\n"
      "domain: {lo: [-0.1, -0.1, -0.1], hi: [0.1, 0.1, 0.2]}\n"
      "materials: [{name: pebble, density: 2000}]\n"
      "contacts: [{materials: [pebble, pebble], kn: 1.0e5, friction: 0.3}]\n"
      "particles: [{type: explicit, material: pebble, spheres: [{position: [0, 0, 0], radius: 0.01}]}]\n"
      "stages:\n"
      "  - {name: settle, steps: 1}\n"
      "  - name: drop\n"
      "    steps: 1\n"
      "    add_particles: [{type: explicit, material: pebble, spheres: [{position: [0.003, 0, 0.004], radius: 0.005}]}]\n";
  {
    const spec::Scenario sc = parse_scenario(base, "lift.yaml");
    System sys;
    try {
      run(sc, sys);
      FAIL() << "an overlapping fixed source was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("lift.yaml"), std::string::npos) << what;
      EXPECT_NE(what.find("stages[1].add_particles[0]"), std::string::npos) << what;
      EXPECT_NE(what.find("add_lift"), std::string::npos) << what;
    }
  }
  const spec::Scenario sc = parse_scenario(base + "    add_lift: true\n", "lift.yaml");
  System sys;
  const auto after = run(sc, sys).spheres.at(1);
  ASSERT_EQ(after.size(), 2u);
  const double expected = std::sqrt(0.015 * 0.015 - 0.003 * 0.003);
  EXPECT_NEAR(after[1].x.z(), expected, 1e-12);
  EXPECT_EQ(after[1].x.x(), 0.003);
  EXPECT_EQ(after[1].id, 2);
}

TEST(StageParticles, ClearanceLiftFindsTheGapBetweenObstacles) {
  // Obstacles at z = 0 and z = 0.05 (radius 0.01) over the sphere (radius 0.01, z = 0): the
  // forbidden shifts are (-0.02, 0.02) and (0.03, 0.07); 0.02 is free.
  const std::vector<SphereSeed> obstacles{{Vec3(0, 0, 0), 0.01}, {Vec3(0, 0, 0.05), 0.01}};
  std::vector<SourceSphere> s(1);
  s[0].x = Vec3(0, 0, 0);
  s[0].radius = 0.01;
  EXPECT_NEAR(clearance_lift(s, obstacles), 0.02, 1e-15);
  // Radius 0.015 fits the 30 mm gap exactly: (-0.025, 0.025) and (0.025, 0.075) leave 0.025
  // (touching both). Radius 0.016: (-0.026, 0.026) and (0.024, 0.076) overlap; 0.076 is the first.
  s[0].radius = 0.015;
  EXPECT_NEAR(clearance_lift(s, obstacles), 0.025, 1e-15);
  s[0].radius = 0.016;
  EXPECT_NEAR(clearance_lift(s, obstacles), 0.076, 1e-15);
  // Far away in plan: no shift.
  s[0].x = Vec3(0.5, 0, 0);
  EXPECT_EQ(clearance_lift(s, obstacles), 0.0);
}

// The target step, safety factor and pebble-floor modulus of the density-scaling check below.
constexpr double dt = 2.0e-4, safety = 0.5, emod = 1.2e8;

TEST(StageParticles, NewSpheresGetInertialMassesAtOnce) {
  // Density scaling to a target step: a new sphere with no contact yet is given its stiffest
  // possible single contact, here the floor's, kn = pi r^2 E* / r (deformability method, L = r
  // against a wall), so its inertial mass is at least kn (dt / safety)^2 from the stage's first
  // step on (its physical mass is 100-450 times less).
  const spec::Scenario sc =
      parse_scenario(scenario(add_stage, "timestep: {safety: 0.5}\nmass_scaling: {target_step: 2.0e-4}\n"), "m.yaml");
  System sys;
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  runner.prepare();
  class AtAdd : public RunObserver {
   public:
    void stage_started(const System& s, const StageProgress& p) override {
      if (p.index != 1) return;
      const Particles& q = s.particles;
      for (std::size_t i = 0; i < q.n_owned; ++i) {
        if (q.material[i] != 1) continue;  // pebbles
        const double kn = pi * q.radius[i] * emod;
        worst = std::min(worst, (1.0 / q.inv_mass[i]) / (kn * (dt / safety) * (dt / safety)));
        ++pebbles;
      }
    }
    double worst = 1e300;
    std::size_t pebbles = 0;
  } seen;
  runner.run(seen);
  EXPECT_EQ(seen.pebbles, 150u);
  EXPECT_GE(seen.worst, 1.0 - 1e-12);
}

TEST(StageParticles, ConstantMassFactorCoversNewSpheres) {
  const spec::Scenario sc = parse_scenario(scenario(add_stage, "timestep: {safety: 0.5}\nmass_scaling: {factor: 7}\n"), "f.yaml");
  System sys;
  run(sc, sys);
  const Particles& p = sys.particles;
  std::size_t off = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (std::abs(p.inv_mass[i] * 7.0 * p.mass[i] - 1.0) > 1e-12) ++off;
  EXPECT_EQ(off, 0u);
}

TEST(StageParticles, SchemaErrorsNameTheKey) {
  const auto message = [](const std::string& text) {
    try {
      parse_scenario(text, "bad.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string m = message(scenario("  - {name: a, steps: 1, add_lift: true}\n"));
  EXPECT_NE(m.find("stages[1].add_lift"), std::string::npos) << m;
  m = message(scenario("  - {name: a, steps: 1, add_particles: [{type: random, material: pebble, lo: [0, 0, 0],\n"
                       "     hi: [0.1, 0.1, 0.1], radius_min: 0.004, radius_max: 0.008, count: 5, colour: red}]}\n"));
  EXPECT_NE(m.find("stages[1].add_particles[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("colour"), std::string::npos) << m;
  m = message(scenario("  - {name: a, steps: 1, add_particles: [{type: random, material: gravel, lo: [0, 0, 0],\n"
                       "     hi: [0.1, 0.1, 0.1], radius_min: 0.004, radius_max: 0.008, count: 5}]}\n"));
  EXPECT_NE(m.find("gravel"), std::string::npos) << m;
}

/// Positions and velocities by ID (exact doubles).
std::map<ParticleId, std::array<double, 6>> state_by_id(const Particles& p) {
  std::map<ParticleId, std::array<double, 6>> out;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    out[p.id[i]] = {p.x[i].x(), p.x[i].y(), p.x[i].z(), p.v[i].x(), p.v[i].y(), p.v[i].z()};
  return out;
}

TEST(StageParticles, RestartAfterTheAddingStageDoesNotAddAgain) {
  const fs::path dir = fs::temp_directory_path() / "ballast_stage_particles_restart";
  fs::remove_all(dir);
  // Snapshots every 5 steps: step 5 lies inside the adding stage (steps 2-11), step 15 after it.
  const spec::Scenario sc =
      parse_scenario(scenario("  - name: add\n    steps: 10\n    install_bonds: true\n" +
                              add_stage.substr(add_stage.find("    add_particles:")) +
                              "  - {name: after, steps: 10}\n"
                              "output: {snapshot_every: 5}\n"),
                     "restart.yaml");
  System whole;
  build_system(sc, whole);
  {
    ScenarioRunner runner(sc, whole);
    runner.prepare();
    SnapshotWriter writer(sc, dir, false, true);
    ObserverFanOut fan;
    fan.add(writer);
    runner.run(fan);
  }
  const auto reference = state_by_id(whole.particles);
  for (const std::int64_t step : {5, 15}) {
    System sys;
    build_system(sc, sys);
    RestoredState state;
    ResumePoint at;
    read_restart(snapshot_step_dir(dir, step), 0, 1, sc, state, at);
    EXPECT_EQ(at.progress.index, step == 5 ? 1u : 2u);
    sys.restore(state);
    ScenarioRunner runner(sc, sys);
    SnapshotWriter writer(sc, dir / ("restart_" + std::to_string(step)), false, true);
    ObserverFanOut fan;
    fan.add(writer);
    runner.resume(fan, at);
    const auto restarted = state_by_id(sys.particles);
    ASSERT_EQ(restarted.size(), reference.size()) << "restart from step " << step;
    EXPECT_EQ(sys.bonds.size(), whole.bonds.size());
    std::size_t differ = 0;
    for (const auto& [id, values] : reference) differ += restarted.count(id) == 0 || restarted.at(id) != values ? 1 : 0;
    EXPECT_EQ(differ, 0u) << "restart from step " << step << ": spheres that differ in any bit";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io
