#pragma once
// What `ballast report` knows about a chamber run directory before it computes anything: its
// CSV files, its snapshots, the scenario it ran (from a snapshot, or --scenario), and what the
// report reads from that scenario (the sleeper and its area, the floor, the loading stages, the
// geocell materials, the contact laws).

#include "engine/contact/linear_contact.hpp"
#include "engine/scenario/spec.hpp"
#include "io/report/csv_table.hpp"
#include "io/report/snapshot_frame.hpp"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ballast::io::report {

/// 002 Table 8 sieve sizes, m.
inline const std::vector<double> seed_sieves = {0.058, 0.053, 0.0375, 0.0265, 0.019, 0.0132, 0.0095, 0.00475, 0.00118};

/// The command's options (defaults: the chamber scenarios' names and the seed's numbers).
struct ReportOptions {
  std::filesystem::path run_dir;
  std::filesystem::path output;   ///< empty: RUN_DIR/report
  std::string scenario_file;      ///< empty: the scenario stored in the snapshots
  std::string sleeper = "sleeper";
  std::optional<double> area;     ///< m^2; default the sleeper wall's `area`
  std::string monotonic_stage;    ///< empty: the first stage driving the sleeper at a velocity
  std::string cyclic_stage;       ///< empty: the first stage with a cyclic servo on the sleeper
  std::string geocell_material;   ///< empty: every material whose name starts with "geocell"
  std::vector<double> sieves = seed_sieves;  ///< m
  std::vector<double> layers = {0.0, 0.1, 0.2, 0.3};  ///< layer edges above the floor, m
  std::optional<double> floor_z;   ///< default: the wall named "floor" (a plane)
  std::optional<double> section_y;  ///< default: the sleeper's centre
  double section_half_width = 0.025;  ///< m
  double last_fraction = 0.5;  ///< stiffness "last part": this fraction of the final settlement
};

/// The run directory as read.
struct RunContext {
  ReportOptions options;
  CsvTable timeseries;
  std::optional<CsvTable> breaks, porosity, bodies;
  std::vector<SnapshotRef> snapshots;
  spec::Scenario scenario;
  double area = 0.0;          ///< sleeper area, m^2
  double floor_z = 0.0;       ///< m
  double section_y = 0.0;     ///< m
  std::string monotonic;      ///< stage names ("" if the run has none)
  std::string cyclic;
  double cyclic_frequency = 0.0;  ///< Hz
  std::vector<bool> geocell;      ///< by material index
  std::vector<std::string> notes;  ///< what was assumed or skipped, for the Markdown
  /// Contact law of each material pair (nmat x nmat), if the scenario has one.
  std::vector<std::optional<LinearContactLaw>> laws;
  [[nodiscard]] const LinearContactLaw* law(MaterialIndex a, MaterialIndex b) const;
  [[nodiscard]] std::map<std::int64_t, std::string> template_of() const;  ///< body -> template label
  [[nodiscard]] std::map<std::int64_t, double> size_of() const;  ///< body -> enclosing-sphere diameter, m
};

/// Reads RUN_DIR; throws std::runtime_error (or io::InputError for a bad scenario) naming the
/// file or key at fault.
RunContext read_run(const ReportOptions& options);

}  // namespace ballast::io::report
