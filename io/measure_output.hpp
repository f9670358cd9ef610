#pragma once
// Files of a specimen test (scenario `measure:` block): the load curve as CSV and the lab numbers
// as JSON, plus the one-line summary printed at the end of a run.

#include "engine/scenario/measure.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ballast::io {

/// Writes DIR/measure.csv (the curve) and DIR/result.json (the metrics and the test set-up).
void write_measure(const std::filesystem::path& dir, const spec::Scenario& scenario, const SpecimenProbe& probe);

/// One line with the numbers that matter for the test, e.g. "UCS 9.40 MPa at 4.73 % strain, E 0.204 GPa".
std::string measure_summary(const SpecimenResult& result);

/// Reads back the metrics of a result.json written by write_measure (name -> value).
std::vector<std::pair<std::string, double>> read_result_metrics(const std::filesystem::path& file);

}  // namespace ballast::io
