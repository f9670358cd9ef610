#include "engine/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace ballast::stats {
namespace {

constexpr double tiny = 1e-300;
constexpr double eps = 1e-15;
constexpr int max_iterations = 10000;

// P(a, x) by its power series, valid and fast for x < a + 1.
double gamma_p_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < max_iterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * eps) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) by its continued fraction (modified Lentz), for x >= a + 1.
double gamma_q_fraction(double a, double x) {
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int n = 1; n < max_iterations; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// Continued fraction of the incomplete beta function (modified Lentz).
double beta_fraction(double a, double b, double x) {
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < max_iterations; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}

// Regularised incomplete beta I_x(a, b).
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                                b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

}  // namespace

double gamma_q(double a, double x) {
  if (!(a > 0.0) || x < 0.0) throw std::invalid_argument("gamma_q: needs a > 0 and x >= 0");
  if (x == 0.0) return 1.0;
  if (x < a + 1.0) return 1.0 - gamma_p_series(a, x);
  return gamma_q_fraction(a, x);
}

double chi2_upper(double x, double dof) { return x <= 0.0 ? 1.0 : gamma_q(0.5 * dof, 0.5 * x); }

double normal_two_sided(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

double student_t_two_sided(double t, double dof) {
  if (!(dof > 0.0)) return 1.0;
  if (!std::isfinite(t)) return 0.0;
  return incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
}

LineFit fit_line(std::span<const double> x, std::span<const double> y, std::span<const double> w) {
  LineFit f;
  f.n = static_cast<int>(x.size());
  if (x.size() != y.size() || x.size() != w.size()) throw std::invalid_argument("fit_line: sizes differ");
  if (f.n < 3) return f;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sw += w[i];
    sx += w[i] * x[i];
    sy += w[i] * y[i];
  }
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += w[i] * (x[i] - mx) * (x[i] - mx);
    sxy += w[i] * (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  // Scatter about the line sets the slope's error, so the test does not trust stated sigmas.
  double ss = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - f.intercept - f.slope * x[i];
    ss += w[i] * r * r;
  }
  const double dof = f.n - 2.0;
  f.slope_error = std::sqrt(ss / dof / sxx);
  if (f.slope_error > 0.0) {
    f.t = f.slope / f.slope_error;
    f.p = student_t_two_sided(f.t, dof);
  } else {
    f.t = f.slope == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    f.p = f.slope == 0.0 ? 1.0 : 0.0;
  }
  return f;
}

std::vector<double> ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> r(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = average;
    i = j + 1;
  }
  return r;
}

Correlation spearman(std::span<const double> x, std::span<const double> y) {
  Correlation c;
  c.n = static_cast<int>(x.size());
  if (x.size() != y.size()) throw std::invalid_argument("spearman: sizes differ");
  if (c.n < 3) return c;
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * (c.n + 1.0);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (int i = 0; i < c.n; ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (!(sxx > 0.0 && syy > 0.0)) return c;  // a constant variable correlates with nothing
  c.rho = sxy / std::sqrt(sxx * syy);
  const double r2 = std::min(c.rho * c.rho, 1.0 - 1e-15);
  c.p = student_t_two_sided(c.rho * std::sqrt((c.n - 2.0) / (1.0 - r2)), c.n - 2.0);
  return c;
}

RunsTest runs_test(std::span<const double> sequence) {
  RunsTest t;
  int last = 0;
  for (const double v : sequence) {
    const int s = v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
    if (s == 0) continue;
    (s > 0 ? t.positive : t.negative) += 1;
    if (s != last) ++t.runs;
    last = s;
  }
  const double n1 = t.positive, n2 = t.negative, n = n1 + n2;
  if (n1 == 0 || n2 == 0) {
    // One-signed: the expectation under independence is 1 + 2 n1 n2 / n = 1 with no variance;
    // the p-value is the chance of all n signs agreeing, 2 (1/2)^n.
    t.expected = 1.0;
    t.p = n > 0 ? std::min(1.0, 2.0 * std::pow(0.5, n)) : 1.0;
    t.z = n > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    if (n < 2) t.z = 0.0;
    return t;
  }
  t.expected = 1.0 + 2.0 * n1 * n2 / n;
  t.variance = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
  t.z = t.variance > 0.0 ? (t.runs - t.expected) / std::sqrt(t.variance) : 0.0;
  t.p = normal_two_sided(t.z);
  return t;
}

RunsTest combine_runs(std::span<const RunsTest> tests) {
  RunsTest c;
  double one_sided_p = 1.0;
  for (const auto& t : tests) {
    c.runs += t.runs;
    c.positive += t.positive;
    c.negative += t.negative;
    c.expected += t.expected;
    c.variance += t.variance;
    if (t.variance == 0.0 && t.positive + t.negative >= 2) one_sided_p *= 0.5 * t.p;  // all one sign
  }
  if (c.variance > 0.0) {
    c.z = (c.runs - c.expected) / std::sqrt(c.variance);
    c.p = normal_two_sided(c.z);
  } else if (one_sided_p < 1.0) {
    c.z = -std::numeric_limits<double>::infinity();  // every curve one-signed: as few runs as can be
  }
  // Curves that never change sign add no variance; their joint chance still counts.
  c.p = std::min(c.p, std::min(1.0, 2.0 * one_sided_p));
  return c;
}

}  // namespace ballast::stats
