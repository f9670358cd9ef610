#pragma once
// The sleeper's response in a chamber run, from the time series: stress vs settlement in the
// monotonic stage with its normal stiffness, and the permanent settlement at each load minimum
// of the cyclic stage (seed 002, "Outputs"; spec ballast-chamber.md section 4).

#include "io/report/csv_table.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ballast::io::report {

/// The sleeper in the rows of one stage: settlement from the stage's first row (downwards
/// positive) and stress = vertical contact force / area.
struct LoadCurve {
  std::vector<std::int64_t> step;
  std::vector<double> time;        ///< s
  std::vector<double> settlement;  ///< m
  std::vector<double> stress;      ///< Pa
  [[nodiscard]] std::size_t size() const { return step.size(); }
};

/// Rows of `stage` in the time series (columns WALL_dz, WALL_fz); empty if the stage has no rows.
LoadCurve load_curve(const CsvTable& timeseries, const std::string& stage, const std::string& wall, double area);

/// Normal stiffness of a stress-settlement curve, three ways (Pa/m).
struct Stiffness {
  double settlement_end = 0.0, stress_end = 0.0;
  double seed = 0.0;         ///< stress / settlement at the end of the push (002's definition)
  double secant_last = 0.0;  ///< (stress_end - stress_a) / (settlement_end - settlement_a) over the last part
  double tangent_fit = 0.0;  ///< least-squares slope (with intercept) over the same rows
  double from_settlement = 0.0;  ///< where the last part starts, m
  std::size_t fit_points = 0;
  bool valid = false;        ///< false: no positive final settlement
};

/// Stiffness of (settlement, stress); the last part holds the rows with settlement >=
/// (1 - last_fraction) x the final settlement.
Stiffness normal_stiffness(const std::vector<double>& settlement, const std::vector<double>& stress, double last_fraction);

/// One load cycle: the permanent settlement at its load minimum.
struct CycleRow {
  int cycle = 0;            ///< N, from 1
  double time = 0.0;        ///< of the minimum row, s
  double settlement = 0.0;  ///< m, from the start of the cyclic stage
  double stress_min = 0.0;  ///< Pa
  std::int64_t step = 0;    ///< of the minimum row
};

/// Cycles of period 1 / frequency from the curve's first time; for each complete cycle the
/// row of lowest stress in it. Throws std::invalid_argument if frequency <= 0.
std::vector<CycleRow> cycle_minima(const LoadCurve& curve, double frequency);

/// Number of entries of `sorted_steps` in (from, to].
std::int64_t count_in(const std::vector<std::int64_t>& sorted_steps, std::int64_t from, std::int64_t to);

}  // namespace ballast::io::report
