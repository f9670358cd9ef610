// `ballast report` on a synthetic run directory written here: a time series with a straight
// stress-settlement line and two load cycles, a break log, a body table and two snapshots made
// by the project's writer (two bonded chains, a geocell strip, one overlapping pair). Every
// checked number follows from how the files were made.
#include "engine/scenario/builder.hpp"
#include "io/report/report.hpp"
#include "io/report/snapshot_frame.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"
#include "io/snapshot_merge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ballast::io::report {
namespace {
namespace fs = std::filesystem;

const char* scenario_text = R"(name: report_synthetic
domain: {lo: [-0.1, -0.1, -0.1], hi: [0.4, 0.3, 0.5]}
gravity: [0, 0, -9.81]
materials:
  - {name: ballast, density: 2500}
  - {name: chamber, density: 0}
  - {name: sleeper, density: 0}
  - {name: geocell_hdpe, density: 950}
contacts:
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.0, friction: 0.28, same_body: false}
  - {materials: [ballast, chamber], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [ballast, sleeper], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [geocell_hdpe, geocell_hdpe], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_hdpe, ballast], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_hdpe, chamber], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_hdpe, sleeper], emod: 1.5e6, kratio: 1.0, friction: 0.18}
particles:
  - type: explicit
    material: ballast
    spheres:
      - {position: [0.00, 0.1, 0.05], radius: 0.01, body: 0}
      - {position: [0.02, 0.1, 0.05], radius: 0.01, body: 0}
      - {position: [0.04, 0.1, 0.05], radius: 0.01, body: 0}
      - {position: [0.10, 0.1, 0.15], radius: 0.01, body: 1}
      - {position: [0.12, 0.1, 0.15], radius: 0.01, body: 1}
      - {position: [0.14, 0.1, 0.15], radius: 0.01, body: 1}
      - {position: [0.16, 0.1, 0.15], radius: 0.01, body: 1}
      - {position: [0.20, 0.1, 0.05], radius: 0.01, body: 2}
      - {position: [0.219, 0.1, 0.05], radius: 0.01, body: 3}
  - type: explicit
    material: geocell_hdpe
    spheres:
      - {position: [0.30, 0.0, 0.25], radius: 0.002}
      - {position: [0.304, 0.0, 0.25], radius: 0.002}
      - {position: [0.308, 0.0, 0.25], radius: 0.002}
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: sleeper, material: sleeper, type: box, lo: [0.0, 0.0, 0.4], hi: [0.25, 0.2, 0.45], area: 0.05}
stages:
  - {name: settle, steps: 100}
  - name: monotonic
    steps: 100
    wall_motion:
      sleeper: {type: velocity, velocity: [0, 0, -0.01]}
  - name: cyclic
    steps: 100
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4, cyclic_frequency: 10}
output: {directory: out/x, timeseries_every: 10}
)";

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ballast_report_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_run();
  }
  void TearDown() override {
    if (std::getenv("BALLAST_KEEP_REPORT") == nullptr) fs::remove_all(dir_);
  }

  void write_run() {
    // Time series: 10 rows of settle, monotonic 11 rows at 20 kPa/mm (0.1 mm per row),
    // cyclic 21 rows of 10 ms (two 10 Hz cycles), the settlement ratcheting 0.5 mm a cycle.
    std::ostringstream ts;
    ts << "step,time,stage,sleeper_fz,sleeper_dz\n";
    for (int k = 0; k < 10; ++k) ts << 10 * k << "," << 1e-3 * k << ",settle,0,0\n";
    const double area = 0.05;
    for (int k = 0; k <= 10; ++k) {
      const double s = 1e-4 * k;
      ts << 100 + 10 * k << "," << 0.1 + 1e-3 * k << ",monotonic," << 2e7 * s * area << "," << -0.002 - s << "\n";
    }
    for (int k = 0; k <= 20; ++k) {
      const double t = 0.01 * k;
      const double stress = 8e4 + 7e4 * std::sin(2.0 * pi * 10.0 * t);
      const double s = 5e-4 * std::floor(10.0 * t + 1e-9);
      ts << 200 + 5 * k << "," << 0.2 + t << ",cyclic," << stress * area << "," << -0.003 - s << "\n";
    }
    write_text(dir_ / "timeseries.csv", ts.str());
    // Breaks: three in the monotonic stage (heights 50, 150, 250 mm; the last a geocell bond's),
    // one in the cyclic.
    write_text(dir_ / "breaks.csv",
               "time,step,x,y,z,mode,sigma,tau,bond_radius,id_a,id_b,body\n"
               "0.105,150,0.13,0.1,0.15,tension,2e7,1e6,0.01,5,6,1\n"
               "0.106,160,0.01,0.1,0.05,shear,1e6,1.8e7,0.008,1,2,0\n"
               "0.107,170,0.306,0.0,0.25,tension,9e6,1e5,0.002,11,12,-1\n"
               "0.25,210,0.01,0.1,0.05,shear,1e6,1.6e7,0.008,2,3,0\n");
    write_text(dir_ / "bodies.csv",
               "body,template_index,template,size,graded_size\n"
               "0,0,template_1,0.06,0.03\n1,1,template_2,0.08,0.04\n2,0,template_1,0.02,0.02\n3,0,template_1,0.02,0.02\n");

    const spec::Scenario sc = parse_scenario(scenario_text, (dir_ / "synthetic.yaml").string());
    System sys;
    build_system(sc, sys);
    const BondSection chain = BondSection::make(0.01, 6e9, 6e9, 1.7e7, 1.65e7, 1.4, 1.0);
    for (ParticleId a : {1, 2}) sys.bonds.add(a, a + 1, chain, 0);
    for (ParticleId a : {4, 5, 6}) sys.bonds.add(a, a + 1, chain, 1);
    // Geocell bonds: kbar = 1e9 Pa/m, A = pi (2 mm)^2.
    const BondSection cell = BondSection::make(0.002, 1e9, 1e9, 8.7e6, 1.8e6, 0.0, 1.0);
    sys.bonds.add(10, 11, cell, -1);
    sys.bonds.add(11, 12, cell, -1);
    sys.settings.dt = 1e-7;
    sys.initialize();
    sys.step = 100;
    write_snapshot(sys, sc, snapshot_step_dir(dir_, 100));
    // By the last snapshot: body 0 moved 1 mm down, bonds 5-6 and 11-12 broken, bond 10-11
    // stretched: fn = kbar A un with un = 0.4 mm over R1 + R2 = 4 mm (10 % strain).
    for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
      if (sys.particles.body[i] == 0) sys.particles.x[i].z() -= 1e-3;
    for (std::size_t k = 0; k < sys.bonds.size(); ++k) {
      BreakEvent e;
      e.position = Vec3(0.306, 0.0, 0.25);
      e.a = sys.bonds.a[k];
      e.b = sys.bonds.b[k];
      if ((e.a == 5 && e.b == 6) || (e.a == 11 && e.b == 12)) sys.bonds.mark_broken(k, e);
      if (e.a == 10 && e.b == 11) sys.bonds.state[k].fn = 1e9 * cell.area() * 4e-4;
    }
    sys.step = 300;
    write_snapshot(sys, sc, snapshot_step_dir(dir_, 300));
  }

  fs::path dir_;
};

TEST_F(ReportTest, NumbersFollowFromTheFiles) {
  ReportOptions o;
  o.run_dir = dir_;
  o.sieves = {0.05, 0.035, 0.025, 0.015};
  const ReportSummary r = write_report(o);
  // 1. A straight line through the origin: all three stiffnesses are 20 kPa/mm = 2e7 Pa/m.
  ASSERT_TRUE(r.stiffness.valid);
  EXPECT_NEAR(r.stiffness.seed, 2e7, 1e-2);
  EXPECT_NEAR(r.stiffness.secant_last, 2e7, 1e-2);
  EXPECT_NEAR(r.stiffness.tangent_fit, 2e7, 1e-2);
  EXPECT_NEAR(r.stiffness.settlement_end, 1e-3, 1e-12);
  EXPECT_EQ(r.monotonic_rows, 11u);
  // 2-3. Two cycles; breaks by stage.
  EXPECT_EQ(r.cycles, 2u);
  EXPECT_EQ(r.breaks_total, 4);
  EXPECT_EQ(r.breaks_ballast, 3);  // the geocell bond's break (body -1) is left out of sections 1-5
  EXPECT_EQ(r.breaks_monotonic, 2);
  EXPECT_EQ(r.breaks_cyclic, 1);
  // 5. Fragments: body 0 whole, body 1 in two, bodies 2 and 3 single spheres (geocell left out).
  EXPECT_EQ(r.snapshot_step, 300);
  EXPECT_EQ(r.fragments, 5u);
  // Masses: body 0 three spheres, body 1 two pairs, bodies 2, 3 one sphere each: 9 equal spheres.
  // Sizes: body 0 (generated 30 mm) a 3-sphere chain, I = 20 mm; body 1 halves I = 20 mm;
  // singles 20 mm. Initial sizes (bodies.csv) 30, 40, 20, 20 mm with masses 3, 4, 1, 1.
  ASSERT_EQ(r.psd_final.size(), 4u);
  EXPECT_NEAR(r.psd_final[0], 100.0, 1e-9);
  EXPECT_NEAR(r.psd_final[3], 0.0, 1e-9);
  EXPECT_NEAR(r.psd_final[2], 100.0, 0.1);  // every fragment is ~20 mm
  EXPECT_NEAR(r.psd_initial[0], 100.0, 1e-9);
  EXPECT_NEAR(r.psd_initial[1], 500.0 / 9.0, 1e-9);  // 30 and 20 mm bodies: 3 + 1 + 1 of 9
  EXPECT_NEAR(r.psd_initial[2], 200.0 / 9.0, 1e-9);
  // 7. One intact geocell bond at 10 % strain.
  EXPECT_TRUE(r.geocell);
  EXPECT_NEAR(r.geocell_mean_tensile_strain, 0.1, 1e-12);
  // 8. The slab y = 0.1 +- 0.025 holds the nine ballast spheres; one overlapping pair.
  EXPECT_EQ(r.section_spheres, 9u);
  EXPECT_EQ(r.force_chain_lines, 1u);

  for (const char* name : {"report.md", "monotonic.csv", "stiffness.csv", "cyclic.csv", "breakages_by_layer.csv",
                           "breakages_by_shape.csv", "fragments.csv", "psd.csv", "geocell_ruptures.csv",
                           "stress_settlement.png", "settlement_cycles.png", "breakages_settlement.png",
                           "breakages_cycles.png", "psd.png", "geocell_ruptures.png", "displacement_section.png",
                           "force_chains.png", "displacement_section.vtk", "force_chains.vtk"})
    EXPECT_TRUE(fs::is_regular_file(r.directory / name)) << name;
  // The force chain: Fn = kn x overlap, kn = pi r^2 E* / (2 r) (PFC deformability), overlap 1 mm.
  std::ifstream vtk(r.directory / "force_chains.vtk");
  std::string line, last;
  while (std::getline(vtk, line))
    if (!line.empty()) last = line;
  const double kn = pi * 0.01 * 0.01 * 1.2e9 / 0.02;
  EXPECT_NEAR(std::stod(last), kn * 1e-3, 1e-6 * kn * 1e-3);
  // A PNG with the plot's size in its header.
  std::ifstream png(r.directory / "psd.png", std::ios::binary);
  std::vector<unsigned char> head(24);
  png.read(reinterpret_cast<char*>(head.data()), 24);
  EXPECT_EQ(head[1], 'P');
  EXPECT_EQ((head[16] << 24) | (head[17] << 16) | (head[18] << 8) | head[19], 800);
  EXPECT_EQ((head[20] << 24) | (head[21] << 16) | (head[22] << 8) | head[23], 560);
  // Layers: the Markdown has the layer rows of the monotonic stage (one break each).
  std::ifstream md(r.directory / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("| monotonic | 0-100 | 1 |"), std::string::npos);
  EXPECT_NE(text.str().find("| monotonic | 100-200 | 1 |"), std::string::npos);
  EXPECT_NE(text.str().find("| monotonic | 200-300 | 0 |"), std::string::npos);
  EXPECT_EQ(text.str().find("| unknown |"), std::string::npos);
  EXPECT_NE(text.str().find("| whole run | 1 (template_1) | 2 |"), std::string::npos);
  // A second report into the same directory needs --overwrite.
  EXPECT_THROW(write_report(o), std::runtime_error);
  EXPECT_NO_THROW(write_report(o, true));
}

TEST_F(ReportTest, MergedAndRankFilesReadAlike) {
  const std::vector<SnapshotRef> ranks = list_snapshots(dir_);
  ASSERT_EQ(ranks.size(), 2u);
  EXPECT_FALSE(ranks[1].merged);
  const SnapshotFrame a = read_frame(ranks[1]);
  merge_run(dir_, false);
  const std::vector<SnapshotRef> merged = list_snapshots(dir_);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_TRUE(merged[1].merged);
  const SnapshotFrame b = read_frame(merged[1]);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.spheres.id, b.spheres.id);
  EXPECT_EQ(a.bonds.size(), b.bonds.size());
  EXPECT_EQ(a.bonds.broken, b.bonds.broken);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.bonds.breaks.size(), 2u);
  EXPECT_EQ(b.bonds.breaks.size(), 2u);
}

}  // namespace
}  // namespace ballast::io::report
