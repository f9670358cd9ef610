// GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512 kernels (-march=native).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "io/loop.hpp"

#include "engine/optimize/least_squares.hpp"
#include "io/run_hash.hpp"
#include "io/scenario_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <utility>

namespace ballast::io {
namespace {

std::string format_value(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}

double column_value(const CurvePoint& p, const std::string& name) {
  if (name == "strain") return p.strain;
  if (name == "stress") return p.stress;
  if (name == "force") return p.force;
  if (name == "displacement") return p.displacement;
  if (name == "time") return p.time;
  if (name == "step") return static_cast<double>(p.step);
  if (name == "bonds_broken") return static_cast<double>(p.bonds_broken);
  if (name == "cycle") return static_cast<double>(p.cycle);
  throw std::invalid_argument("unknown measure.csv column '" + name + "'");
}

// y of the simulated curve at x (linear interpolation; the x column must rise). Beyond the
// simulated range the end value is held: a simulation that stops short cannot match later points,
// and the residual shows it.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const auto k = static_cast<std::size_t>(it - xs.begin());
  const double f = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + f * (ys[k] - ys[k - 1]);
}

}  // namespace

std::string scenario_for(const std::string& path, const std::vector<std::string>& condition_names,
                         const std::vector<double>& conditions) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::size_t close = path[i] == '{' ? path.find('}', i) : std::string::npos;
    if (close == std::string::npos) {
      out += path[i];
      continue;
    }
    const std::string name = path.substr(i + 1, close - i - 1);
    const auto at = std::find(condition_names.begin(), condition_names.end(), name);
    if (at == condition_names.end())
      throw std::invalid_argument("'{" + name + "}' in the scenario path is not one of data.conditions");
    const double v = conditions[static_cast<std::size_t>(at - condition_names.begin())];
    char buf[32];
    if (v == std::round(v) && std::abs(v) < 1e15) std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    else std::snprintf(buf, sizeof buf, "%.10g", v);
    out += buf;
    i = close;
  }
  return out;
}

namespace {

/// Evaluates model variants on the measured curves, with a cache of simulations.
class Evaluator {
 public:
  Evaluator(const LoopConfig& c, const MeasuredData& d, const Simulate& s, std::string cache_dir, const LoopLog& log,
            const Reducer& comm)
      : config_(c), data_(d), simulate_(s), cache_dir_(std::move(cache_dir)), log_(log), comm_(comm) {
    if (!cache_dir_.empty() && comm_.rank() == 0) std::filesystem::create_directories(cache_dir_);
  }

  /// Simulated y at each measured point of curve `k`, for the given overrides (empty on failure).
  std::vector<double> curve(std::size_t k, const std::vector<std::string>& model_overrides) {
    const MeasuredCurve& mc = data_.curves[k];
    const std::string scenario = scenario_for(config_.scenario, data_.condition_names, mc.conditions);
    std::vector<std::string> ov = config_.overrides;
    // Bindings naming the same key add up (e.g. an axial stress sigma3 + q from two conditions).
    std::vector<std::pair<std::string, double>> bound;
    for (const auto& b : config_.bindings) {
      const auto it = std::find(data_.condition_names.begin(), data_.condition_names.end(), b.condition);
      const auto c = static_cast<std::size_t>(it - data_.condition_names.begin());
      const double v = b.offset + b.scale * (b.power == 1.0 ? mc.conditions[c] : std::pow(mc.conditions[c], b.power));
      const auto same = std::find_if(bound.begin(), bound.end(), [&](const auto& e) { return e.first == b.key; });
      if (same == bound.end()) bound.emplace_back(b.key, v);
      else same->second += v;
    }
    for (const auto& [key, v] : bound) ov.push_back(key + "=" + format_value(v));
    ov.insert(ov.end(), model_overrides.begin(), model_overrides.end());
    // The files the scenario reads (templates, meshes) belong to the key as much as its text.
    // The key covers the scenario's text and the files it reads, so an edited scenario or template
    // is never answered from the cache. A variant the scenario rejects is keyed on its text alone;
    // its run reports the failure.
    const std::string& text = scenario_text(scenario);
    std::string inputs = text;
    try {
      inputs = scenario_inputs_text(text, load_scenario(scenario, ov));
    } catch (const std::exception&) {
    }
    const std::string key = run_hash("ballast loop v1", inputs, ov, comm_.size());
    auto it = cache_.find(key);
    if (it == cache_.end()) it = cache_.emplace(key, load_or_run(key, scenario, ov)).first;
    const auto& [xs, ys, ok] = it->second;
    if (!ok) return {};
    std::vector<double> out(mc.x.size());
    if (!config_.observable.metric.empty()) {
      std::fill(out.begin(), out.end(), ys.empty() ? std::numeric_limits<double>::quiet_NaN() : ys.front());
    } else {
      for (std::size_t i = 0; i < mc.x.size(); ++i) out[i] = interpolate(xs, ys, mc.x[i]);
    }
    return out;
  }

  int simulations() const { return simulations_; }

 private:
  struct Stored {
    std::vector<double> x, y;
    bool ok = false;
  };

  const std::string& scenario_text(const std::string& path) {
    auto it = scenario_texts_.find(path);
    if (it == scenario_texts_.end()) {
      std::ifstream in(path);
      std::stringstream text;
      text << in.rdbuf();
      it = scenario_texts_.emplace(path, text.str()).first;
    }
    return it->second;
  }

  Stored load_or_run(const std::string& key, const std::string& scenario, const std::vector<std::string>& overrides) {
    const std::string file = cache_dir_.empty() ? "" : cache_dir_ + "/" + key + ".csv";
    Stored s;
    // Every rank must agree, or one would run a (collective) simulation alone. A file written in
    // this process is never read back (the memory cache answers first), so this sees only
    // complete files of earlier loops.
    if (comm_.any(!file.empty() && std::filesystem::exists(file))) {
      std::ifstream in(file);
      std::string line;
      std::getline(in, line);
      s.ok = line == "ok";
      double x = 0, y = 0;
      char comma = 0;
      while (in >> x >> comma >> y) {
        s.x.push_back(x);
        s.y.push_back(y);
      }
      return s;
    }
    ++simulations_;
    SimulatedRun run;
    try {
      const spec::Scenario sc = load_scenario(scenario, overrides);
      run = simulate_(sc, cache_dir_.empty() ? std::string() : cache_dir_ + "/" + key);
    } catch (const std::exception& e) {
      run.ok = false;
      run.error = e.what();
    }
    s.ok = run.ok;
    if (!run.ok && log_) log_("  simulation failed: " + run.error);
    const auto& obs = config_.observable;
    if (run.ok && !obs.metric.empty()) {
      bool found = false;
      for (const auto& [name, value] : run.result.metrics())
        if (name == obs.metric) {
          s.y.push_back(value * obs.y_scale);
          s.x.push_back(0.0);
          found = true;
        }
      if (!found) throw std::invalid_argument("unknown metric '" + obs.metric + "'");
    } else if (run.ok) {
      // Keep the part of the curve where x rises (a curve is compared along its loading branch).
      for (const auto& p : run.curve) {
        const double x = column_value(p, obs.x) * obs.x_scale;
        if (!s.x.empty() && x <= s.x.back()) continue;
        s.x.push_back(x);
        s.y.push_back(column_value(p, obs.y) * obs.y_scale);
      }
    }
    if (!file.empty() && comm_.rank() == 0) {
      std::ofstream out(file);
      out << (s.ok ? "ok" : "failed") << "\n";
      // Round-trip precision: a loop answered from this cache must take the same path as the
      // loop that wrote it (12 digits made a rerun's optimiser wander off after a few steps).
      out.precision(17);
      for (std::size_t i = 0; i < s.x.size(); ++i) out << s.x[i] << "," << s.y[i] << "\n";
    }
    return s;
  }

  const LoopConfig& config_;
  const MeasuredData& data_;
  const Simulate& simulate_;
  std::string cache_dir_;
  const LoopLog& log_;
  const Reducer& comm_;
  std::map<std::string, std::string> scenario_texts_;  ///< per scenario path (placeholders resolved)
  std::map<std::string, Stored> cache_;
  int simulations_ = 0;
};

std::vector<std::string> overrides_for(const std::vector<LoopParameter>& ps, const Eigen::VectorXd& v,
                                       const std::vector<std::string>& extra) {
  std::vector<std::string> ov = extra;
  for (std::size_t j = 0; j < ps.size(); ++j) {
    const double value = v(static_cast<Eigen::Index>(j));
    ov.push_back(ps[j].key + "=" + format_value(value));
    for (const auto& [key, ratio] : ps[j].tied) ov.push_back(key + "=" + format_value(ratio * value));
  }
  return ov;
}

/// A parameter's start: given, else the middle of its (log-)range.
double start_value(const LoopParameter& p) {
  if (p.start) return *p.start;
  return p.log ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper);
}

/// Everything needed to evaluate and fit one model variant.
struct Variant {
  std::string name;
  std::vector<LoopParameter> parameters;
  std::vector<std::string> extra;  ///< the effect's switch overrides
};

class LoopDriver {
 public:
  LoopDriver(const LoopConfig& c, const MeasuredData& d, Evaluator& e, const LoopLog& log)
      : config_(c), data_(d), eval_(e), log_(log) {
    for (std::size_t k = 0; k < d.curves.size(); ++k)
      if (!d.curves[k].held_out) train_.push_back(k);
  }

  /// Normalised residuals (measured - simulated) / sigma over the given curves; empty on failure.
  Eigen::VectorXd residuals(const Variant& v, const Eigen::VectorXd& x, const std::vector<std::size_t>& curves) {
    std::vector<double> r;
    const auto ov = overrides_for(v.parameters, x, v.extra);
    for (const auto k : curves) {
      const auto sim = eval_.curve(k, ov);
      if (sim.empty()) return {};
      const auto& mc = data_.curves[k];
      for (std::size_t i = 0; i < mc.x.size(); ++i) r.push_back((mc.y[i] - sim[i]) / mc.sigma[i]);
    }
    return Eigen::Map<Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  }

  LoopModel calibrate(const Variant& v, const Eigen::VectorXd& start) {
    std::vector<optimize::Parameter> ps;
    for (std::size_t j = 0; j < v.parameters.size(); ++j) {
      const auto& p = v.parameters[j];
      const double s = std::clamp(start(static_cast<Eigen::Index>(j)), p.lower, p.upper);
      ps.push_back({p.key, p.lower, p.upper, p.log, s});
    }
    const optimize::ParameterSpace space(ps);
    optimize::LeastSquaresOptions opt;
    opt.max_evaluations = config_.max_evaluations;
    opt.seed = config_.seed;
    opt.scale = optimize::ResidualScale::unit;
    const auto fn = [&](const Eigen::VectorXd& x) { return residuals(v, x, train_); };
    const auto observer = [&](std::size_t i, const optimize::Evaluation& e, bool best) {
      if (!log_) return;
      std::ostringstream line;
      line << "  [" << v.name << "] evaluation " << i + 1 << ": chi2 " << e.objective << (best ? " (best)" : "");
      log_(line.str());
    };
    const auto fit = optimize::minimize_least_squares(space, optimize::ResidualFunction(fn), opt, observer);
    LoopModel m;
    m.name = v.name;
    m.parameters = v.parameters;
    m.values = fit.best;
    m.evaluations = static_cast<int>(fit.history.size());
    // The optimiser's model Jacobian can be poor after restarts; a one-sided finite difference
    // at the best point (a step of 1 % of each range, in log for log parameters) costs one run per
    // parameter and gives the covariance and the signature projection a sound footing.
    const Eigen::VectorXd r0 = residuals(v, m.values, train_);
    Eigen::MatrixXd jac = fit.jacobian;
    if (r0.size() > 0) {
      jac.resize(r0.size(), static_cast<Eigen::Index>(v.parameters.size()));
      for (std::size_t j = 0; j < v.parameters.size(); ++j) {
        const auto& p = v.parameters[j];
        const auto i = static_cast<Eigen::Index>(j);
        Eigen::VectorXd x = m.values;
        const double up = p.log ? x(i) * std::pow(p.upper / p.lower, 0.01) : x(i) + 0.01 * (p.upper - p.lower);
        const double down = p.log ? x(i) / std::pow(p.upper / p.lower, 0.01) : x(i) - 0.01 * (p.upper - p.lower);
        x(i) = up <= p.upper ? up : down;
        const Eigen::VectorXd r = residuals(v, x, train_);
        if (r.size() == r0.size()) jac.col(i) = (r - r0) / (x(i) - m.values(i));
        else jac.col(i).setZero();
      }
      m.evaluations += static_cast<int>(v.parameters.size());  // r0 is the best point, already run
    }
    jacobian_ = jac;
    // Columns in physical units differ by many decades (a modulus in Pa beside a friction); the
    // covariance is taken with each column scaled by its parameter's size and scaled back.
    Eigen::VectorXd size(jac.cols());
    for (Eigen::Index i = 0; i < jac.cols(); ++i) {
      const auto& p = v.parameters[static_cast<std::size_t>(i)];
      size(i) = p.log ? std::abs(m.values(i)) : p.upper - p.lower;
    }
    const Eigen::MatrixXd scaled_cov = optimize::linearised_covariance(jac * size.asDiagonal(), 1.0);
    m.standard_error = scaled_cov.diagonal().cwiseSqrt().cwiseProduct(size);
    summarise(v, m);
    return m;
  }

  /// Fills the model's errors, diagnoses and simulated curves at its values.
  void summarise(const Variant& v, LoopModel& m) {
    const auto ov = overrides_for(v.parameters, m.values, v.extra);
    ResidualData train, all;
    train.x_name = all.x_name = data_.x_name;
    train.condition_names = all.condition_names = data_.condition_names;
    double sq_train = 0.0, sq_hold = 0.0;
    m.simulated.assign(data_.curves.size(), {});
    for (std::size_t k = 0; k < data_.curves.size(); ++k) {
      const auto& mc = data_.curves[k];
      auto sim = eval_.curve(k, ov);
      if (sim.empty()) sim.assign(mc.x.size(), std::numeric_limits<double>::quiet_NaN());
      m.simulated[k] = sim;
      for (std::size_t i = 0; i < mc.x.size(); ++i) {
        ResidualPoint p{static_cast<int>(k), mc.x[i], mc.y[i], sim[i], mc.sigma[i], mc.conditions};
        const double z2 = p.z() * p.z(), d2 = (mc.y[i] - sim[i]) * (mc.y[i] - sim[i]);
        if (mc.held_out) {
          m.chi2_holdout += z2;
          sq_hold += d2;
          ++m.n_holdout;
        } else {
          m.chi2_train += z2;
          sq_train += d2;
          ++m.n_train;
          train.points.push_back(p);
        }
        all.points.push_back(p);
      }
    }
    m.rms_train = m.n_train ? std::sqrt(sq_train / m.n_train) : 0.0;
    m.rms_holdout = m.n_holdout ? std::sqrt(sq_hold / m.n_holdout) : 0.0;
    m.bic = m.chi2_train + static_cast<double>(m.parameters.size()) * std::log(std::max(1, m.n_train));
    m.train_diagnosis = diagnose_residual(train, config_.alpha);
    m.all_diagnosis = diagnose_residual(all, config_.alpha);
  }

  /// d(simulated / sigma) per unit step of each effect parameter, at the base model's values. An
  /// effect switched in by overrides (a different contact law) has one column: the change when it
  /// is switched on with its parameters at their start values.
  EffectSignature signature(const Variant& base, const LoopModel& fitted, const LoopEffect& e,
                            const Eigen::VectorXd& base_residual, std::vector<double>& steps) {
    EffectSignature sig;
    sig.name = e.name;
    steps.clear();
    const bool switched = !e.overrides.empty();
    const std::size_t columns = switched ? 1 : e.parameters.size();
    sig.sensitivity.resize(base_residual.size(), static_cast<Eigen::Index>(columns));
    sig.parameter_count = static_cast<int>(e.parameters.size());
    for (std::size_t j = 0; j < columns; ++j) {
      Variant v = base;
      v.extra.insert(v.extra.end(), e.overrides.begin(), e.overrides.end());
      Eigen::VectorXd values = fitted.values;
      double h = 1.0;
      if (!switched) {
        const auto& p = e.parameters[j];
        const double room = p.upper - p.off >= p.off - p.lower ? p.upper - p.off : p.lower - p.off;
        h = config_.step_fraction * room;
      }
      steps.push_back(h);
      for (std::size_t q = 0; q < e.parameters.size(); ++q) {
        v.parameters.push_back(e.parameters[q]);
        values.conservativeResize(values.size() + 1);
        values(values.size() - 1) = switched ? start_value(e.parameters[q]) : e.parameters[q].off + (q == j ? h : 0.0);
      }
      const Eigen::VectorXd r = residuals(v, values, train_);
      // r = (measured - simulated) / sigma, so the simulated change is base_r - r; a failed run
      // gives the effect no credit.
      if (r.size() == base_residual.size()) sig.sensitivity.col(static_cast<Eigen::Index>(j)) = base_residual - r;
      else sig.sensitivity.col(static_cast<Eigen::Index>(j)).setZero();
      // One-sided when 'off' is a bound (or the effect is a switch): it acts in one direction only.
      sig.one_sided.push_back(switched || e.parameters[j].off == e.parameters[j].lower ||
                              e.parameters[j].off == e.parameters[j].upper);
    }
    return sig;
  }

  const Eigen::MatrixXd& last_jacobian() const { return jacobian_; }
  const std::vector<std::size_t>& train() const { return train_; }

 private:
  const LoopConfig& config_;
  const MeasuredData& data_;
  Evaluator& eval_;
  const LoopLog& log_;
  std::vector<std::size_t> train_;  ///< curves the calibration sees (held-out ones are only summarised)
  Eigen::MatrixXd jacobian_;
};

}  // namespace

LoopResult run_loop(const LoopConfig& config, const MeasuredData& measured, const Simulate& simulate,
                    const std::string& cache_dir, const LoopLog& log, const Reducer& comm) {
  LoopResult out;
  out.data = measured;
  for (auto& c : out.data.curves) {
    c.held_out = std::any_of(config.holdout.begin(), config.holdout.end(), [&](const auto& match) {
      return std::all_of(match.begin(), match.end(), [&](const auto& kv) {
        const auto it = std::find(out.data.condition_names.begin(), out.data.condition_names.end(), kv.first);
        return it != out.data.condition_names.end() &&
               c.conditions[static_cast<std::size_t>(it - out.data.condition_names.begin())] == kv.second;
      });
    });
  }
  Evaluator eval(config, out.data, simulate, cache_dir, log, comm);
  LoopDriver driver(config, out.data, eval, log);
  if (driver.train().empty()) throw std::invalid_argument(config.file + ": every curve is held out; nothing to calibrate on");

  // 1. The declared model, calibrated to every training curve at once.
  const Variant base{"base", config.parameters, {}};
  Eigen::VectorXd start(static_cast<Eigen::Index>(config.parameters.size()));
  for (std::size_t j = 0; j < config.parameters.size(); ++j) {
    const auto& p = config.parameters[j];
    start(static_cast<Eigen::Index>(j)) = start_value(p);
  }
  if (log) log("loop: calibrating the declared model (" + std::to_string(config.parameters.size()) + " parameters) on " +
               std::to_string(driver.train().size()) + " curves");
  out.base = driver.calibrate(base, start);
  // The model as the user declared it (start values; the optimiser ran them first, so cached).
  out.as_declared.name = "as declared (start values)";
  out.as_declared.parameters = config.parameters;
  out.as_declared.values = start;
  driver.summarise(base, out.as_declared);
  const Eigen::VectorXd base_r = driver.residuals(base, out.base.values, driver.train());
  const Eigen::MatrixXd base_sens = -driver.last_jacobian();

  // 2. Structure in the residual decides whether effects are looked for at all.
  if (log) {
    log("loop: base model chi2/point " + format_value(out.base.train_diagnosis.chi2_per_point) +
        (out.base.train_diagnosis.structured ? ", residual structured" : ", residual without structure"));
    for (const auto& f : out.base.train_diagnosis.findings()) log("  " + f);
  }
  out.criterion = "an effect is accepted if it lowers the training BIC (chi2 + k ln n) below the base model's and "
                  "does not raise the held-out chi2; among those, the lowest held-out chi2 wins (the lowest BIC "
                  "when nothing is held out)";
  if (!out.base.train_diagnosis.structured && out.base.train_diagnosis.noise_level) {
    out.simulations = eval.simulations();
    return out;
  }

  // 3. Rank the candidates by the residual their signature explains.
  std::vector<EffectSignature> signatures;
  std::vector<std::vector<double>> steps(config.effects.size());
  for (std::size_t e = 0; e < config.effects.size(); ++e) {
    if (log) log("loop: signature of '" + config.effects[e].name + "'");
    signatures.push_back(driver.signature(base, out.base, config.effects[e], base_r, steps[e]));
  }
  out.ranking = rank_effects(base_r, base_sens, signatures);
  if (log)
    for (const auto& s : out.ranking)
      log("  " + s.name + ": explains " + format_value(std::round(1000.0 * s.fraction) / 10.0) + " % of chi2, BIC gain " +
          format_value(std::round(10.0 * s.bic_gain) / 10.0));

  // 4. Recalibrate the best few with their effect added.
  for (std::size_t r = 0; r < out.ranking.size() && static_cast<int>(r) < config.recalibrate; ++r) {
    const auto& score = out.ranking[r];
    if (score.chi2_removed <= 0.0) break;
    const auto e = static_cast<std::size_t>(
        std::find_if(config.effects.begin(), config.effects.end(), [&](const LoopEffect& x) { return x.name == score.name; }) -
        config.effects.begin());
    const LoopEffect& effect = config.effects[e];
    Variant v{effect.name, config.parameters, effect.overrides};
    Eigen::VectorXd x0 = out.base.values;
    for (std::size_t j = 0; j < effect.parameters.size(); ++j) {
      const auto& p = effect.parameters[j];
      v.parameters.push_back(p);
      x0.conservativeResize(x0.size() + 1);
      // Start where the linearised fit says the effect's parameter should go (a switched-in law
      // starts from its parameters' start values).
      x0(x0.size() - 1) = effect.overrides.empty()
                              ? std::clamp(p.off + score.step(static_cast<Eigen::Index>(j)) * steps[e][j], p.lower, p.upper)
                              : start_value(p);
    }
    if (log) log("loop: recalibrating with '" + effect.name + "'");
    out.candidates.push_back(driver.calibrate(v, x0));
  }

  // 5. Select.
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < out.candidates.size(); ++c) {
    const auto& m = out.candidates[c];
    if (!(m.bic < out.base.bic)) continue;
    if (m.n_holdout > 0 && m.chi2_holdout > out.base.chi2_holdout) continue;
    const double score = m.n_holdout > 0 ? m.chi2_holdout : m.bic;
    if (score < best) {
      best = score;
      out.chosen = static_cast<int>(c);
    }
  }
  out.simulations = eval.simulations();
  return out;
}

}  // namespace ballast::io
