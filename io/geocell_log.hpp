#pragma once
// geocell.csv: the geocell's bond strain at the end of every stage of a run (seed 002 reports the
// geocell's mean tensile strain). It is reduced over the ranks from the live bonds, so a run needs
// no snapshot for it and the regression suite can check it like the porosity.

#include "engine/scenario/spec.hpp"
#include "engine/system/system.hpp"
#include "io/report/geocell_strain.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace ballast::io {

/// geocell[m] for each material of the scenario (report::is_geocell_material of its name).
std::vector<bool> geocell_material_flags(const std::vector<std::string>& material_names);

/// The flags of the scenario's materials, or empty when none is a geocell's: its run then writes
/// no geocell.csv.
std::vector<bool> scenario_geocell_flags(const spec::Scenario& scenario);

/// The geocell's strain now, over all ranks (collective): the bonds whose two spheres both have a
/// geocell material, each counted once, on the rank that owns its first sphere. `ruptures` stays
/// empty (the report reads them from a snapshot).
report::GeocellStrain live_geocell_strain(const System& system, const std::vector<bool>& geocell);

/// The columns of geocell.csv.
const std::vector<std::string>& geocell_log_columns();

/// geocell.csv on rank 0: one row per stage end.
class GeocellLog {
 public:
  explicit GeocellLog(const std::filesystem::path& file);
  ~GeocellLog();
  GeocellLog(const GeocellLog&) = delete;
  GeocellLog& operator=(const GeocellLog&) = delete;
  void write(const std::string& stage, std::int64_t step, double time, const report::GeocellStrain& g);

 private:
  std::FILE* out_ = nullptr;
};

}  // namespace ballast::io
