#pragma once
// Bond breakages grouped as seed 002's Tables 5-7 and 6-9: by layer (height of the break above
// the floor) and by stone shape (the template of the broken bond's body), each with the count,
// the mean bond stress at failure and the mean failure-plane (breakage) diameter 2 rbar.

#include "io/report/csv_table.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ballast::io::report {

/// One row of breaks.csv.
struct BreakRecord {
  std::int64_t step = 0;
  double time = 0.0;
  double x = 0.0, y = 0.0, z = 0.0;  ///< bond centre at failure, m
  bool tension = false;
  double sigma = 0.0, tau = 0.0;  ///< normal and shear stress at failure, Pa
  double radius = 0.0;            ///< bond radius, m
  std::int64_t a = 0, b = 0, body = -1;
  double body_load = -1.0;  ///< N (BreakEvent::body_load); -1 where breaks.csv has no such column
  /// body_load / D^2 with D the body's enclosing-sphere diameter (bodies.csv), Pa; -1 unknown.
  double point_load_index = -1.0;
};

/// Reads the rows of breaks.csv (as written by io/run_output.cpp).
std::vector<BreakRecord> break_records(const CsvTable& breaks);
/// Sets point_load_index of the breaks whose body has a size in `size_of` (body -> D, m).
void add_point_load_index(std::vector<BreakRecord>& breaks, const std::map<std::int64_t, double>& size_of);

/// Count and means of one group of breaks. Failure strength = max(sigma, tau) of each break,
/// the stress that reached its strength (sigma for tension, tau for shear failures). The
/// point-load index is averaged over the breaks that have one (`indexed` of them).
struct BreakStats {
  std::string label;
  std::int64_t count = 0;
  double mean_sigma = 0.0, mean_tau = 0.0, mean_strength = 0.0;  ///< Pa (0 without breaks)
  double mean_diameter = 0.0;                                      ///< 2 rbar, m
  std::int64_t indexed = 0;
  double mean_point_load_index = 0.0;  ///< Pa (0 when no break has one)
  void add(const BreakRecord& b);
  void finish();  ///< turns the sums into means
};

/// Breaks by layer: [edges[k], edges[k+1]) of height above `floor_z`, labelled in mm ("0-100"),
/// then one row for anything outside the edges (if any) and a last row "all".
std::vector<BreakStats> by_layer(const std::vector<BreakRecord>& breaks, double floor_z, const std::vector<double>& edges);

/// Breaks by the template of their body (`template_of`: body -> template label); bodies not in the
/// map count as "unknown"; a last row "all".
std::vector<BreakStats> by_template(const std::vector<BreakRecord>& breaks, const std::map<std::int64_t, std::string>& template_of);

}  // namespace ballast::io::report
