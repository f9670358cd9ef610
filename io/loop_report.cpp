// The files `ballast loop` leaves behind: a Markdown report, and CSV tables for the figures
// (io/python/plot_loop.py turns points.csv into PNGs).

#include "io/loop.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ballast::io {
namespace {

std::string g(double v, int digits = 4) {
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

std::ofstream open(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(10);
  return out;
}

void model_table(std::ostream& md, const LoopResult& r) {
  md << "| model | parameters | chi2/point (train) | rms train | chi2/point (held out) | rms held out | BIC | "
        "structured residual |\n|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const LoopModel& m, bool chosen) {
    md << "| " << (chosen ? "**" + m.name + "** (chosen)" : m.name) << " | " << m.parameters.size() << " | "
       << g(m.n_train ? m.chi2_train / m.n_train : 0.0) << " | " << g(m.rms_train) << " | "
       << (m.n_holdout ? g(m.chi2_holdout / m.n_holdout) : std::string("-")) << " | "
       << (m.n_holdout ? g(m.rms_holdout) : std::string("-")) << " | " << g(m.bic, 6) << " | "
       << (m.train_diagnosis.structured ? "yes" : "no") << " |\n";
  };
  if (r.as_declared.values.size() > 0) row(r.as_declared, false);
  row(r.base, r.chosen < 0);
  for (std::size_t c = 0; c < r.candidates.size(); ++c) row(r.candidates[c], static_cast<int>(c) == r.chosen);
}

void parameter_table(std::ostream& md, const LoopModel& m) {
  md << "| parameter | value | standard error |\n|---|---|---|\n";
  for (std::size_t j = 0; j < m.parameters.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    const double se = i < m.standard_error.size() ? m.standard_error(i) : std::nan("");
    md << "| `" << m.parameters[j].key << "` | " << g(m.values(i), 6) << " | " << (std::isfinite(se) ? g(se, 3) : "not identified")
       << " |\n";
  }
}

void per_condition(std::ostream& md, const LoopResult& r) {
  md << "| curve | held out | points | rms base | rms chosen |\n|---|---|---|---|---|\n";
  const LoopModel& c = r.chosen_model();
  for (std::size_t k = 0; k < r.data.curves.size(); ++k) {
    const auto& mc = r.data.curves[k];
    auto rms = [&](const LoopModel& m) {
      double s = 0.0;
      for (std::size_t i = 0; i < mc.x.size(); ++i) s += std::pow(mc.y[i] - m.simulated[k][i], 2);
      return std::sqrt(s / static_cast<double>(mc.x.size()));
    };
    md << "| " << mc.label << " | " << (mc.held_out ? "yes" : "no") << " | " << mc.x.size() << " | " << g(rms(r.base))
       << " | " << g(rms(c)) << " |\n";
  }
}

}  // namespace

void write_loop_report(const std::string& dir, const LoopConfig& config, const LoopResult& r) {
  {
    auto out = open(dir + "/points.csv");
    out << "curve,label,held_out,x,measured,sigma,base,chosen\n";
    const LoopModel& c = r.chosen_model();
    for (std::size_t k = 0; k < r.data.curves.size(); ++k) {
      const auto& mc = r.data.curves[k];
      for (std::size_t i = 0; i < mc.x.size(); ++i)
        out << k << ",\"" << mc.label << "\"," << (mc.held_out ? 1 : 0) << "," << mc.x[i] << "," << mc.y[i] << ","
            << mc.sigma[i] << "," << r.base.simulated[k][i] << "," << c.simulated[k][i] << "\n";
    }
  }
  {
    auto out = open(dir + "/effects.csv");
    out << "effect,parameters,chi2_removed,fraction,match,bic_gain,recalibrated,chosen\n";
    for (const auto& s : r.ranking) {
      bool recal = false, chosen = false;
      for (std::size_t c = 0; c < r.candidates.size(); ++c)
        if (r.candidates[c].name == s.name) {
          recal = true;
          chosen = static_cast<int>(c) == r.chosen;
        }
      out << s.name << "," << s.parameters << "," << s.chi2_removed << "," << s.fraction << "," << s.match << ","
          << s.bic_gain << "," << (recal ? 1 : 0) << "," << (chosen ? 1 : 0) << "\n";
    }
  }
  {
    auto out = open(dir + "/models.csv");
    out << "model,parameter,value,standard_error,chi2_train,n_train,chi2_holdout,n_holdout,bic\n";
    auto rows = [&](const LoopModel& m) {
      for (std::size_t j = 0; j < m.parameters.size(); ++j) {
        const auto i = static_cast<Eigen::Index>(j);
        out << m.name << "," << m.parameters[j].key << "," << m.values(i) << ","
            << (i < m.standard_error.size() ? m.standard_error(i) : std::nan("")) << "," << m.chi2_train << ","
            << m.n_train << "," << m.chi2_holdout << "," << m.n_holdout << "," << m.bic << "\n";
      }
    };
    rows(r.base);
    for (const auto& m : r.candidates) rows(m);
  }
  auto md = open(dir + "/loop.md");
  const LoopModel& chosen = r.chosen_model();
  md << "# ballast loop: " << config.file << "\n\n";
  md << "Data: `" << r.data.file << "`, " << r.data.curves.size() << " curves of " << r.data.y_name << " against "
     << r.data.x_name << "; scenario `" << config.scenario << "`; " << r.simulations << " simulations.\n\n";
  md << "## Error before and after\n\n";
  model_table(md, r);
  md << "\nThe first row is the declared model at its start values; `base` is the same model calibrated.\n";
  md << "\nSelection: " << r.criterion << ".\n\n";
  md << "## Residual of the declared model\n\n";
  const auto findings = r.base.train_diagnosis.findings();
  if (findings.empty()) md << "No structure: the misfit is noise at the stated uncertainty.\n";
  for (const auto& f : findings) md << "- " << f << "\n";
  md << "\n| test | statistic | p | significant |\n|---|---|---|---|\n";
  for (const auto& t : r.base.train_diagnosis.tests)
    md << "| " << t.name << " | " << t.kind << " = " << g(t.statistic, 3) << " | " << g(t.p, 3) << " | "
       << (t.significant ? "yes" : "no") << " |\n";
  md << "\n## Candidate effects (ranked by the BIC gain of their signature)\n\n";
  md << "| effect | parameters | share of chi2 explained | signature match (cosine) | BIC gain | expected signature |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& s : r.ranking) {
    std::string signature;
    for (const auto& e : config.effects)
      if (e.name == s.name) signature = e.signature;
    md << "| " << s.name << " | " << s.parameters << " | " << g(100.0 * s.fraction, 3) << " % | " << g(s.match, 3) << " | "
       << g(s.bic_gain, 4) << " | " << signature << " |\n";
  }
  md << "\n## Chosen model: " << chosen.name << "\n\n";
  parameter_table(md, chosen);
  if (r.chosen >= 0) {
    md << "\nIts residual: ";
    const auto after = chosen.train_diagnosis.findings();
    md << (after.empty()                            ? "no structure left (noise at the stated uncertainty).\n"
           : chosen.train_diagnosis.structured ? "still structured:\n"
                                                : "no structure left, but above the stated uncertainty:\n");
    for (const auto& f : after) md << "- " << f << "\n";
  }
  md << "\n## Per curve\n\n";
  per_condition(md, r);
  md << "\nFigures: `measured_vs_simulated.png`, `residuals.png` (from points.csv by io/python/plot_loop.py).\n";
}

}  // namespace ballast::io
