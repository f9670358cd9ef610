#include "io/report/chamber_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ballast::io::report {

LoadCurve load_curve(const CsvTable& ts, const std::string& stage, const std::string& wall, double area) {
  LoadCurve c;
  double z0 = 0.0;
  for (std::size_t r = 0; r < ts.rows(); ++r) {
    if (ts.text(r, "stage") != stage) continue;
    const double dz = ts.number(r, wall + "_dz");
    if (c.size() == 0) z0 = dz;
    c.step.push_back(static_cast<std::int64_t>(ts.number(r, "step")));
    c.time.push_back(ts.number(r, "time"));
    c.settlement.push_back(z0 - dz);
    c.stress.push_back(ts.number(r, wall + "_fz") / area);
  }
  return c;
}

Stiffness normal_stiffness(const std::vector<double>& s, const std::vector<double>& p, double last_fraction) {
  Stiffness k;
  if (s.empty() || s.size() != p.size()) return k;
  k.settlement_end = s.back();
  k.stress_end = p.back();
  if (!(k.settlement_end > 0.0)) return k;
  k.valid = true;
  k.seed = k.stress_end / k.settlement_end;
  k.from_settlement = (1.0 - std::clamp(last_fraction, 0.0, 1.0)) * k.settlement_end;
  std::size_t first = 0;
  while (first + 1 < s.size() && s[first] < k.from_settlement) ++first;
  const double ds = s.back() - s[first];
  k.secant_last = ds > 0.0 ? (p.back() - p[first]) / ds : 0.0;
  // Least squares y = a + b x over rows [first, end).
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = first; i < s.size(); ++i) {
    n += 1;
    sx += s[i];
    sy += p[i];
    sxx += s[i] * s[i];
    sxy += s[i] * p[i];
  }
  const double den = n * sxx - sx * sx;
  k.tangent_fit = den > 0.0 ? (n * sxy - sx * sy) / den : 0.0;
  k.fit_points = static_cast<std::size_t>(n);
  return k;
}

std::vector<CycleRow> cycle_minima(const LoadCurve& c, double frequency) {
  if (!(frequency > 0.0)) throw std::invalid_argument("cycle_minima: the cyclic frequency must be positive");
  std::vector<CycleRow> out;
  if (c.size() == 0) return out;
  const double t0 = c.time.front(), period = 1.0 / frequency;
  const int cycles = static_cast<int>(std::floor((c.time.back() - t0) / period + 1e-6));
  std::size_t r = 0;
  for (int n = 1; n <= cycles; ++n) {
    const double end = t0 + n * period * (1.0 + 1e-9);
    CycleRow row;
    row.cycle = n;
    row.stress_min = INFINITY;
    for (; r < c.size() && c.time[r] <= end; ++r) {
      if (c.stress[r] < row.stress_min) {
        row.stress_min = c.stress[r];
        row.time = c.time[r];
        row.settlement = c.settlement[r];
        row.step = c.step[r];
      }
    }
    if (std::isfinite(row.stress_min)) out.push_back(row);
  }
  return out;
}

std::int64_t count_in(const std::vector<std::int64_t>& sorted, std::int64_t from, std::int64_t to) {
  const auto lo = std::upper_bound(sorted.begin(), sorted.end(), from);
  const auto hi = std::upper_bound(sorted.begin(), sorted.end(), to);
  return hi > lo ? hi - lo : 0;
}

}  // namespace ballast::io::report
