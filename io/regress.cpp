// The regression driver: checks before running, one run per case, metrics against references,
// the report files and the regenerated references file.
#include "io/regress.hpp"

#include "io/build_info.hpp"
#include "io/input_error.hpp"
#include "io/number_text.hpp"
#include "io/run_output.hpp"
#include "io/scenario_sources.hpp"
#include "io/scenario_yaml.hpp"
#include "io/yaml_reader.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace ballast::io {
namespace fs = std::filesystem;
namespace {

std::string read_file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The first line a shell command prints ("" when it fails).
std::string command_line_output(const std::string& command) {
  std::FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return "";
  char buf[256] = {};
  std::string out;
  if (std::fgets(buf, sizeof buf, p) != nullptr) out = buf;
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return status == 0 ? out : "";
}

/// The commit of the suite's working tree (with "-dirty" for uncommitted changes to tracked
/// files), or the revision the binary was built from when git cannot say.
std::string current_commit(const std::string& suite_file) {
  const std::string dir = fs::absolute(suite_file).parent_path().string();
  const std::string git = "git -C '" + dir + "' ";
  std::string commit = command_line_output(git + "rev-parse --short=12 HEAD 2>/dev/null");
  if (commit.empty()) return std::string(BALLAST_GIT_REVISION) + " (build time)";
  if (!command_line_output(git + "status --porcelain --untracked-files=no 2>/dev/null").empty()) commit += "-dirty";
  return commit;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

/// Rank 0's values and notes to every rank.
void share(const Reducer& world, std::vector<MetricOutcome>& rows, std::size_t from) {
  if (world.size() == 1) return;
  std::ostringstream out;
  for (std::size_t k = from; k < rows.size(); ++k) out << exact_number_text(rows[k].value) << "\t" << rows[k].note << "\n";
  const std::string text = world.rank() == 0 ? out.str() : std::string();
  std::vector<char> bytes(text.begin(), text.end());
  world.broadcast(bytes);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string line;
  for (std::size_t k = from; k < rows.size() && std::getline(in, line); ++k) {
    const auto tab = line.find('\t');
    rows[k].value = std::strtod(line.substr(0, tab).c_str(), nullptr);
    rows[k].note = tab == std::string::npos ? "" : line.substr(tab + 1);
  }
}

/// The cases to run, in suite order; an unknown name is an error listing the cases.
std::vector<const RegressCase*> select_cases(const RegressSuite& suite, const std::vector<std::string>& only) {
  std::vector<std::string> names;
  for (const auto& c : suite.cases) names.push_back(c.name);
  for (const auto& o : only)
    if (std::find(names.begin(), names.end(), o) == names.end())
      throw InputError(suite.file, "cases", 0, 0, "--only " + o + ": no such case" + yaml::suggest(o, names));
  std::vector<const RegressCase*> out;
  for (const auto& c : suite.cases)
    if (only.empty() || std::find(only.begin(), only.end(), c.name) != only.end()) out.push_back(&c);
  return out;
}

/// The stored references, checked to hold every selected metric (unless they are to be rewritten).
References load_references(const RegressSuite& suite, const std::vector<const RegressCase*>& cases, bool update) {
  const std::string& file = suite.references_file;
  const std::string regenerate = "; run `ballast regress " + suite.file + " --update-references` to make it";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    if (update) return {};
    throw InputError(file, "", 0, 0, "no references file" + regenerate);
  }
  References refs = parse_references(read_file_text(file), file);
  if (update) return refs;
  for (const RegressCase* c : cases) {
    const CaseReference* rc = refs.find(c->name);
    if (rc == nullptr) throw InputError(file, "cases", 0, 0, "no reference for case '" + c->name + "'" + regenerate);
    for (const auto& m : c->metrics) {
      const MetricReference* rm = rc->find(m.name);
      const std::string key = "cases." + c->name + ".metrics." + m.name;
      if (rm == nullptr) throw InputError(file, key, 0, 0, "no reference for metric '" + m.name + "'" + regenerate);
      if (!rm->definition.empty() && rm->definition != m.definition())
        throw InputError(file, key, 0, 0, "the reference was made for '" + rm->definition + "', the suite (" +
                                              suite.file + ":" + std::to_string(m.line) + ") now asks for '" +
                                              m.definition() + "'" + regenerate);
    }
  }
  return refs;
}

/// Rank 0: each metric of a finished case from its run's files (a failure becomes the row's note).
void extract_case(const RegressCase& c, const fs::path& run_dir, std::vector<MetricOutcome>& rows) {
  std::map<std::string, CsvTable> tables;
  for (const auto& m : c.metrics) {
    MetricOutcome r;
    r.case_name = c.name;
    r.metric = m.name;
    r.tolerance = m.tolerance;
    r.value = std::nan("");
    try {
      auto it = tables.find(m.file);
      if (it == tables.end()) it = tables.emplace(m.file, read_csv((run_dir / m.file).string())).first;
      r.value = extract_metric(it->second, m);
    } catch (const std::exception& e) {
      r.note = e.what();
    }
    rows.push_back(r);
  }
}

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, file);
}

void write_reports(const fs::path& dir, const RegressSuite& suite, const References& refs,
                   const std::vector<const RegressCase*>& cases, const RegressOutcome& outcome, int ranks) {
  std::ostringstream csv;
  csv << "case,metric,value,reference,difference,tolerance,result,note,seed_values\n";
  for (const auto& r : outcome.metrics) {
    const bool ref = r.reference.has_value();
    std::string note = r.note;
    for (char& ch : note)
      if (ch == ',' || ch == '\n') ch = ';';
    csv << r.case_name << "," << r.metric << "," << exact_number_text(r.value) << "," << (ref ? exact_number_text(*r.reference) : "") << ","
        << (ref ? exact_number_text(r.value - *r.reference) : "") << "," << (ref ? exact_number_text(r.tolerance.allowed(*r.reference)) : "")
        << "," << (r.pass ? "pass" : "FAIL") << "," << note << ",";
    for (std::size_t k = 0; k < r.seed_values.size(); ++k) csv << (k ? ";" : "") << exact_number_text(r.seed_values[k]);
    csv << "\n";
  }
  write_atomically(dir / "regress.csv", csv.str());

  std::ostringstream md;
  md << "# Regression: " << suite.file << "\n\n"
     << "Run " << utc_now() << " at " << current_commit(suite.file) << " on " << ranks << " rank(s); "
     << (outcome.all_pass() ? "all pass" : "**FAILED**") << (outcome.stopped ? " (stopped by signal)" : "") << ".\n\n"
     << "| case | references made at | date | ranks |\n|---|---|---|---|\n";
  for (const RegressCase* c : cases) {
    const CaseReference* rc = refs.find(c->name);
    md << "| " << c->name << " | " << (rc ? rc->commit : "-") << " | " << (rc ? rc->date : "-") << " | "
       << (rc ? std::to_string(rc->ranks) : "-") << " |\n";
  }
  md << "\nPass when |value - reference| <= tolerance = max(absolute, relative |reference|).\n\n```\n"
     << format_outcome_table(outcome.metrics) << "```\n";
  for (const RegressCase* c : cases) {
    if (c->seeds.empty()) continue;
    md << "\nCase `" << c->name << "`: each value is the mean over seeds";
    for (const auto seed : c->seeds) md << " " << seed;
    md << ". Per seed:\n\n| metric |";
    for (const auto seed : c->seeds) md << " " << seed << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < c->seeds.size(); ++k) md << "---|";
    md << "\n";
    for (const auto& r : outcome.metrics) {
      if (r.case_name != c->name) continue;
      md << "| " << r.metric << " |";
      for (const double v : r.seed_values) md << " " << short_number_text(v) << " |";
      md << "\n";
    }
  }
  write_atomically(dir / "regress.md", md.str());
}

}  // namespace

RegressOutcome run_regress(const RegressSuite& suite, const RegressSettings& settings, const Reducer& world,
                           const RegressRunner& run) {
  const bool root = world.rank() == 0;
  const std::vector<const RegressCase*> cases = select_cases(suite, settings.only);
  const References old_refs = load_references(suite, cases, settings.update_references);
  const fs::path dir = settings.output;
  std::string refused;
  if (root) {
    try {
      prepare_output_directory(dir, settings.overwrite);
    } catch (const std::exception& e) {
      refused = e.what();
    }
  }
  if (world.any(!refused.empty())) throw std::runtime_error(root ? refused : "regress output refused by rank 0");

  RegressOutcome outcome;
  std::vector<const RegressCase*> finished;
  for (const RegressCase* c : cases) {
    const fs::path run_dir = dir / c->name;
    if (root && !settings.quiet) {
      const std::string with = c->overrides.empty() ? "" : " with " + std::to_string(c->overrides.size()) + " override(s)";
      std::printf("regress: case '%s': %s%s -> %s\n", c->name.c_str(), c->scenario_file.c_str(), with.c_str(),
                  run_dir.c_str());
      std::fflush(stdout);
    }
    // One run per seed (or one with the scenario's seed); each metric is then the mean of the runs.
    std::vector<std::optional<std::int64_t>> seeds(c->seeds.begin(), c->seeds.end());
    if (seeds.empty()) seeds.emplace_back();
    std::vector<std::vector<MetricOutcome>> runs;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& seed : seeds) {
      std::vector<std::string> overrides = c->overrides;
      fs::path seed_dir = run_dir;
      if (seed) {
        overrides.push_back("seed=" + std::to_string(*seed));
        seed_dir /= "seed_" + std::to_string(*seed);
      }
      spec::Scenario sc = parse_scenario(c->scenario_text, c->scenario_file, overrides);
      resolve_file_sources(sc);
      if (!run(sc, seed_dir.string())) {
        outcome.stopped = true;
        break;
      }
      std::vector<MetricOutcome> rows;
      if (root) extract_case(*c, seed_dir, rows);
      else
        for (const auto& m : c->metrics) rows.push_back({c->name, m.name, 0.0, {}, m.tolerance, false, {}, {}});
      share(world, rows, 0);
      runs.push_back(std::move(rows));
    }
    if (outcome.stopped) break;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t from = outcome.metrics.size();
    for (std::size_t k = 0; k < c->metrics.size(); ++k) {
      MetricOutcome r = runs.front()[k];
      if (!c->seeds.empty()) {
        double sum = 0.0;
        for (const auto& rows : runs) {
          sum += rows[k].value;
          r.seed_values.push_back(rows[k].value);
          if (r.note.empty()) r.note = rows[k].note;
        }
        r.value = sum / static_cast<double>(runs.size());
      }
      outcome.metrics.push_back(r);
    }
    const CaseReference* rc = old_refs.find(c->name);
    for (std::size_t k = from; k < outcome.metrics.size(); ++k) {
      MetricOutcome& r = outcome.metrics[k];
      const MetricReference* rm = rc ? rc->find(r.metric) : nullptr;
      if (rm) r.reference = rm->value;
      const bool extracted = r.note.empty();
      r.pass = extracted && rm && r.tolerance.passes(r.value, rm->value);
      if (extracted && rc && !rc->scenario_hash.empty() && rc->scenario_hash != c->scenario_hash)
        r.note = "scenario changed since the reference";
    }
    finished.push_back(c);
    if (root && !settings.quiet) {
      std::printf("regress: case '%s' ran in %.1f s\n", c->name.c_str(), seconds);
      std::fflush(stdout);
    }
  }

  References refs = old_refs;
  if (settings.update_references && !outcome.stopped) {
    // Every value must exist before anything is written: a half-made reference is worse than none.
    for (const auto& r : outcome.metrics)
      if (!std::isfinite(r.value))
        throw std::runtime_error("references not written: case '" + r.case_name + "' metric '" + r.metric +
                                 "' has no finite value (" + (r.note.empty() ? "not finite" : r.note) + ")");
    References fresh;
    const std::string commit = root ? current_commit(suite.file) : "";
    const std::string date = utc_now();
    for (const auto& c : suite.cases) {
      if (std::find(finished.begin(), finished.end(), &c) == finished.end()) {
        if (const CaseReference* kept = old_refs.find(c.name)) fresh.cases.push_back(*kept);
        continue;
      }
      CaseReference rc{c.name, commit, date, world.size(), c.scenario_hash, {}};
      for (const auto& m : c.metrics)
        for (const auto& r : outcome.metrics)
          if (r.case_name == c.name && r.metric == m.name) rc.metrics.push_back({m.name, r.value, m.definition()});
      fresh.cases.push_back(std::move(rc));
    }
    std::string failed;
    if (root) {
      try {
        write_atomically(suite.references_file, format_references(fresh));
      } catch (const std::exception& e) {
        failed = e.what();
      }
    }
    if (world.any(!failed.empty())) throw std::runtime_error(root ? failed : "references not written by rank 0");
    for (auto& r : outcome.metrics) {
      r.pass = true;
      r.note = "updated";
    }
    outcome.references_written = true;
    refs = fresh;
  }
  if (root) {
    write_reports(dir, suite, refs, cases, outcome, world.size());
    if (!settings.quiet) std::printf("\n%s", format_outcome_table(outcome.metrics).c_str());
  }
  return outcome;
}

}  // namespace ballast::io
