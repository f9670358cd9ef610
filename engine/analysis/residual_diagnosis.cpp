#include "engine/analysis/residual_diagnosis.hpp"

#include "engine/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <map>

namespace ballast {
namespace {

// A number with three significant digits.
std::string sig3(double v) {
  std::ostringstream out;
  out.precision(3);
  out << v;
  return out.str();
}

}  // namespace

std::vector<std::string> ResidualDiagnosis::findings() const {
  std::vector<std::string> out;
  if (!noise_level)
    out.push_back("misfit above the stated uncertainty: chi2 per point " + sig3(chi2_per_point) + " (p = " + sig3(chi2_p) + ")");
  for (const auto& t : tests)
    if (t.significant) {
      std::string line = t.name;
      line += ": ";
      line += t.meaning;
      line += " (" + t.kind + " = " + sig3(t.statistic) + ", p = " + sig3(t.p) + ")";
      out.push_back(line);
    }
  return out;
}

ResidualDiagnosis diagnose_residual(const ResidualData& data, double alpha) {
  ResidualDiagnosis d;
  const auto& pts = data.points;
  d.n = static_cast<int>(pts.size());
  if (pts.empty()) return d;
  std::vector<double> x(pts.size()), z(pts.size()), w(pts.size(), 1.0);
  double sq = 0.0;
  bool positive_x = true;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    x[i] = pts[i].x;
    z[i] = pts[i].z();
    d.chi2 += z[i] * z[i];
    sq += (pts[i].measured - pts[i].simulated) * (pts[i].measured - pts[i].simulated);
    positive_x = positive_x && pts[i].x > 0.0;
  }
  d.rms = std::sqrt(sq / d.n);
  d.chi2_per_point = d.chi2 / d.n;
  d.chi2_p = stats::chi2_upper(d.chi2, d.n);
  d.noise_level = d.chi2_p >= alpha;

  auto trend = [&](const std::vector<double>& xs, const std::string& label) {
    const stats::LineFit f = stats::fit_line(xs, z, w);
    StructureTest t{"trend in " + label, f.t, "t", f.p, false, ""};
    t.meaning = f.slope > 0 ? "the model falls increasingly short (measured - simulated grows) as " + label + " rises"
                            : "the model overshoots increasingly as " + label + " rises";
    d.tests.push_back(t);
  };
  trend(x, data.x_name);
  if (positive_x) {
    std::vector<double> lx(x.size());
    std::transform(x.begin(), x.end(), lx.begin(), [](double v) { return std::log(v); });
    trend(lx, "log " + data.x_name);
  }

  // Per-curve mean residuals against each condition: a condition the model does not respond to
  // correctly shows as a rank correlation of the curve means with it.
  std::map<int, std::pair<double, int>> curve_sum;
  std::map<int, const ResidualPoint*> curve_point;
  for (const auto& p : pts) {
    auto& s = curve_sum[p.curve];
    s.first += p.z();
    s.second += 1;
    curve_point.emplace(p.curve, &p);
  }
  for (std::size_t c = 0; c < data.condition_names.size(); ++c) {
    std::vector<double> value, mean;
    for (const auto& [curve, s] : curve_sum) {
      const auto* p = curve_point[curve];
      if (c >= p->conditions.size()) continue;
      value.push_back(p->conditions[c]);
      mean.push_back(s.first / s.second);
    }
    const bool varies = !value.empty() && std::any_of(value.begin(), value.end(), [&](double v) { return v != value[0]; });
    if (!varies || value.size() < 3) continue;
    const stats::Correlation r = stats::spearman(value, mean);
    StructureTest t{"correlation with " + data.condition_names[c], r.rho, "rho", r.p, false, ""};
    t.meaning = r.rho > 0 ? "the model falls short more as " + data.condition_names[c] + " rises"
                          : "the model overshoots more as " + data.condition_names[c] + " rises";
    d.tests.push_back(t);
  }

  // Signs along x within each curve.
  std::map<int, std::vector<std::pair<double, double>>> by_curve;
  for (const auto& p : pts) by_curve[p.curve].emplace_back(p.x, p.z());
  std::vector<stats::RunsTest> runs;
  for (auto& [curve, v] : by_curve) {
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<double> seq(v.size());
    std::transform(v.begin(), v.end(), seq.begin(), [](const auto& q) { return q.second; });
    runs.push_back(stats::runs_test(seq));
  }
  const stats::RunsTest all = stats::combine_runs(runs);
  d.tests.push_back({"runs of one sign along " + data.x_name, all.z, "z", all.p, false,
                     all.z < 0 ? "residuals stay on one side for long stretches: a missing smooth dependence"
                               : "residuals alternate more than noise would"});

  // Bonferroni over the structure tests keeps the family-wise false-alarm rate at alpha.
  const double threshold = alpha / static_cast<double>(d.tests.size());
  for (auto& t : d.tests) {
    t.significant = t.p < threshold;
    d.structured = d.structured || t.significant;
  }
  return d;
}

}  // namespace ballast
