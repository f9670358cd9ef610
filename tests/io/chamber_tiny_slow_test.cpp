// The tiny ballast chamber (scenarios/chamber/ci_tiny.yaml) end to end: clusters generated, bonded,
// poured and settled, pushed by the sleeper and cycled once. Checks the chain, not the physics:
// a settled porosity in a plausible band, the sleeper carrying load during the monotonic push,
// and a breakage count that never decreases.
#include "engine/analysis/porosity.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/scenario_yaml.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace ballast::io {
namespace {

/// Records the sleeper's settlement and pressure, and the breakage count, every few steps.
class Recorder final : public RunObserver {
 public:
  struct Row {
    std::string stage;
    double settlement = 0.0;  ///< m, downwards
    double pressure = 0.0;    ///< Pa, contact force on the sleeper / its area
    std::size_t breaks = 0;
  };
  std::vector<Row> rows;
  std::vector<double> porosity_after_settle;
  std::vector<MeasureSphere> spheres;

  void step_done(const System& sys, const StageProgress& p) override {
    if (p.steps % 20 == 0) record(sys, p);
  }
  void stage_finished(const System& sys, const StageProgress& p, bool /*met*/) override {
    record(sys, p);
    if (p.stage->name == "settle") porosity_after_settle = measure_porosity(sys, spheres);
  }

 private:
  void record(const System& sys, const StageProgress& p) {
    for (const auto& w : sys.walls) {
      if (w.name() != "sleeper") continue;
      rows.push_back({p.stage->name, -w.displacement().z(), w.force.z() / w.area(), sys.bonds.breaks.size()});
    }
  }
};

TEST(ChamberTiny, SettlesPushesAndCycles) {
  const spec::Scenario sc = load_scenario(std::string(BALLAST_SOURCE_DIR) + "/scenarios/chamber/ci_tiny.yaml");
  System sys;
  build_system(sc, sys);
  ScenarioRunner runner(sc, sys);
  Recorder rec;
  for (const auto& s : sc.output.porosity_spheres) rec.spheres.push_back({s.center, s.radius});
  runner.run(rec);

  // A packing of angular stones measured inside the layer: between a dense random packing of
  // spheres (0.36) and the loosest stable stone packings (~0.7).
  ASSERT_EQ(rec.porosity_after_settle.size(), 2u);
  for (double p : rec.porosity_after_settle) {
    EXPECT_GT(p, 0.3);
    EXPECT_LT(p, 0.75);
  }
  // Monotonic push: the sleeper moves down into the pile and carries load. In a box two dozen
  // stones big, pushed fast, the pressure chatters about a level rather than rising with
  // settlement, and that level is chaotic: over seven partitions of one 2-rank run, where only
  // the order of the force sums differs, the push stress ran from 3.4 to 14.4 kPa and the peak
  // from 31 to 98 kPa (scenarios/chamber/README.md, "Regression suite"). So the bounds sit below
  // that spread: the second half of the push carries more than the 2 kPa seating servo (measured
  // 4.5 kPa on 1 rank in 2026-12), and the peak is several times it (57 kPa). A sleeper that
  // lost the stones reads ~0 on both.
  std::vector<Recorder::Row> mono;
  for (const auto& r : rec.rows)
    if (r.stage == "monotonic") mono.push_back(r);
  ASSERT_GE(mono.size(), 10u);
  EXPECT_GT(mono.back().settlement, mono.front().settlement + 1e-3);
  double late = 0.0;
  double peak = 0.0;
  const std::size_t half = mono.size() / 2;
  for (std::size_t k = half; k < mono.size(); ++k) late += mono[k].pressure / static_cast<double>(mono.size() - half);
  for (const auto& r : mono) peak = std::max(peak, r.pressure);
  const double seating = 2.0e3;  // ci_tiny.yaml, stage seat
  EXPECT_GT(late, seating);
  EXPECT_GT(peak, 5.0 * seating);
  // Cycles ran, and breakages only accumulate.
  bool cycled = false;
  for (std::size_t k = 1; k < rec.rows.size(); ++k) {
    EXPECT_GE(rec.rows[k].breaks, rec.rows[k - 1].breaks);
    cycled = cycled || rec.rows[k].stage == "cyclic";
  }
  EXPECT_TRUE(cycled);
}

}  // namespace
}  // namespace ballast::io
