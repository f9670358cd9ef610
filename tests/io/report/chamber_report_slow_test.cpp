// `ballast report` on a real run: scenarios/chamber/ci_tiny.yaml run in-process with its CSV
// outputs and snapshots, then the report. Checks that every file is there and that the report's
// numbers agree with the run's own files (breakage totals with breaks.csv, the stiffness with
// the curve, one fragment or more per body, a PSD that never rises towards finer sieves).
#include "engine/scenario/builder.hpp"
#include "engine/scenario/runner.hpp"
#include "io/report/csv_table.hpp"
#include "io/report/report.hpp"
#include "io/run_output.hpp"
#include "io/scenario_yaml.hpp"
#include "io/snapshot.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace ballast::io::report {
namespace {
namespace fs = std::filesystem;

TEST(ChamberReport, CiTinyRunReportsConsistently) {
  const fs::path dir = fs::temp_directory_path() / "ballast_chamber_report_slow";
  fs::remove_all(dir);
  const spec::Scenario sc = load_scenario(std::string(BALLAST_SOURCE_DIR) + "/scenarios/chamber/ci_tiny.yaml",
                                          {"output.snapshot_every=3000"});
  {
    System sys;
    build_system(sc, sys);
    prepare_output_directory(dir, true);
    ScenarioRunner runner(sc, sys);
    RunOutput output(sc, dir, true);
    SnapshotWriter snapshots(sc, dir, true, true);
    ObserverFanOut fan;
    fan.add(output);
    fan.add(snapshots);
    runner.prepare();
    runner.run(fan);
  }
  ReportOptions o;
  o.run_dir = dir;
  const ReportSummary r = write_report(o);
  for (const char* name : {"report.md", "monotonic.csv", "stiffness.csv", "cyclic.csv", "breakages_by_layer.csv",
                           "breakages_by_shape.csv", "fragments.csv", "psd.csv", "porosity.csv", "stress_settlement.png",
                           "settlement_cycles.png", "breakages_settlement.png", "breakages_cycles.png", "psd.png",
                           "displacement_section.png", "force_chains.png", "displacement_section.vtk", "force_chains.vtk"})
    EXPECT_TRUE(fs::is_regular_file(r.directory / name)) << name;
  EXPECT_FALSE(r.geocell);  // ci_tiny has no geocell
  EXPECT_FALSE(fs::exists(r.directory / "geocell_ruptures.png"));

  const CsvTable breaks = CsvTable::read(dir / "breaks.csv");
  EXPECT_EQ(r.breaks_total, static_cast<std::int64_t>(breaks.rows()));
  EXPECT_EQ(r.breaks_ballast, r.breaks_total);  // every body of ci_tiny is a generated cluster
  EXPECT_LE(r.breaks_monotonic + r.breaks_cyclic, r.breaks_total);
  const CsvTable layers = CsvTable::read(r.directory / "breakages_by_layer.csv");
  for (std::size_t k = 0; k < layers.rows(); ++k) {
    if (layers.text(k, "phase") == "whole run" && layers.text(k, "group") == "all") {
      EXPECT_EQ(layers.number(k, "breakages"), static_cast<double>(breaks.rows()));
    }
  }
  const CsvTable shapes = CsvTable::read(r.directory / "breakages_by_shape.csv");
  double by_shape = 0.0;
  for (std::size_t k = 0; k < shapes.rows(); ++k)
    if (shapes.text(k, "phase") == "whole run" && shapes.text(k, "group") != "all") by_shape += shapes.number(k, "breakages");
  EXPECT_EQ(by_shape, static_cast<double>(breaks.rows()));

  // The monotonic curve: the seed's stiffness is its last row's stress over settlement.
  const CsvTable mono = CsvTable::read(r.directory / "monotonic.csv");
  ASSERT_GE(mono.rows(), 10u);
  ASSERT_TRUE(r.stiffness.valid);
  const std::size_t last = mono.rows() - 1;
  EXPECT_NEAR(r.stiffness.seed * 1e-6, mono.number(last, "stress_kPa") / mono.number(last, "settlement_mm"),
              1e-3 * std::abs(r.stiffness.seed * 1e-6));
  EXPECT_EQ(mono.number(last, "breakages"), static_cast<double>(r.breaks_monotonic));
  EXPECT_EQ(r.cycles, 1u);  // ci_tiny: one cycle

  // Fragments: every one of the 24 bodies is at least one fragment; bodies.csv names them all.
  const CsvTable bodies = CsvTable::read(dir / "bodies.csv");
  EXPECT_EQ(bodies.rows(), 24u);
  EXPECT_GE(r.fragments, 24u);
  ASSERT_EQ(r.psd_final.size(), seed_sieves.size());
  EXPECT_NEAR(r.psd_final.front(), 100.0, 1e-9);  // the grading x 0.6 stays below 58 mm
  EXPECT_NEAR(r.psd_initial.front(), 100.0, 1e-9);
  for (std::size_t k = 1; k < r.psd_final.size(); ++k) EXPECT_LE(r.psd_final[k], r.psd_final[k - 1] + 1e-9);
  EXPECT_GT(r.section_spheres, 0u);
  EXPECT_GT(r.force_chain_lines, 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ballast::io::report
