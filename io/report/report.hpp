#pragma once
// `ballast report RUN_DIR`: the seed's outputs of a chamber run (002, spec ballast-chamber.md
// section 4) as CSV and Markdown tables, PNG figures and legacy VTK files in RUN_DIR/report/.

#include "io/report/chamber_metrics.hpp"
#include "io/report/run_context.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io::report {

/// The main numbers of a report (also in report.md), for the command line and the tests.
struct ReportSummary {
  std::filesystem::path directory;
  std::vector<std::filesystem::path> files;  ///< everything written, in order
  std::size_t monotonic_rows = 0;
  Stiffness stiffness;                  ///< of the monotonic stage (Pa/m)
  std::int64_t breaks_total = 0;        ///< rows of breaks.csv
  std::int64_t breaks_ballast = 0;      ///< of them, bonds of generated cluster bodies (all without bodies.csv)
  std::int64_t breaks_monotonic = 0, breaks_cyclic = 0;
  std::size_t cycles = 0;
  std::int64_t snapshot_step = -1;      ///< the final snapshot (-1: none)
  std::size_t fragments = 0;
  std::vector<double> psd_initial, psd_final;  ///< percent passing at options.sieves
  bool geocell = false;
  double geocell_mean_tensile_strain = 0.0;
  std::size_t section_spheres = 0, force_chain_lines = 0;
};

/// Writes the report; throws std::runtime_error naming the file or key at fault. An existing
/// report directory is refused unless `overwrite`.
ReportSummary write_report(const ReportOptions& options, bool overwrite = false);

}  // namespace ballast::io::report
