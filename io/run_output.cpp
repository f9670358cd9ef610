#include "io/run_output.hpp"

#include "engine/analysis/porosity.hpp"
#include "io/report/csv_table.hpp"

#include <algorithm>
#include <set>
#include <cmath>
#include <cstring>
#include <tuple>
#include <stdexcept>
#include <system_error>

namespace ballast::io {
namespace fs = std::filesystem;

void prepare_output_directory(const fs::path& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw std::runtime_error(dir.string() + ": output path exists and is not a directory");
    std::string names;
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (count < 5) names += (names.empty() ? "" : ", ") + entry.path().filename().string();
      ++count;
    }
    if (count > 0 && !overwrite) {
      throw std::runtime_error(dir.string() + ": output directory already holds a run (" + names +
                               (count > 5 ? ", ..." : "") +
                               "); choose another with --output DIR or pass --overwrite to replace it");
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create output directory: " + ec.message());
}

std::FILE* open_for_writing(const fs::path& file) {
  std::FILE* f = std::fopen(file.string().c_str(), "w");
  if (f == nullptr) throw std::runtime_error(file.string() + ": cannot open for writing");
  return f;
}

namespace {

std::string duration_text(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const auto total = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", total / 3600, (total / 60) % 60, total % 60);
  return buf;
}

}  // namespace

double stage_seconds_left(double elapsed, double fraction_at_start, double fraction_now) {
  const double done_here = fraction_now - fraction_at_start;
  if (!(done_here > 0.0) || !(elapsed > 0.0)) return -1.0;
  return elapsed * (1.0 - fraction_now) / done_here;
}

std::vector<std::string> timeseries_columns(const std::vector<std::string>& wall_names, std::size_t porosity_columns) {
  std::vector<std::string> out = {"step", "time", "stage", "dt", "kinetic", "potential", "contact_strain",
                                  "bond_strain", "slip_dissipated", "dashpot_dissipated", "damping_dissipated",
                                  "wall_work", "spheres", "contacts", "wall_contacts", "bonds_intact",
                                  "bonds_broken", "solve_ratio"};
  for (const auto& n : wall_names)
    for (const char* q : {"fx", "fy", "fz", "dx", "dy", "dz", "vx", "vy", "vz", "stress"}) out.push_back(n + "_" + q);
  for (std::size_t k = 0; k < porosity_columns; ++k) out.push_back("porosity_" + std::to_string(k));
  if (porosity_columns > 0) out.push_back("porosity_mean");
  return out;
}

TimeSeriesWriter::TimeSeriesWriter(const fs::path& file, const System& system, std::size_t porosity_columns)
    : out_(open_for_writing(file)), path_(file), porosity_columns_(porosity_columns) {
  std::vector<std::string> walls;
  for (const auto& w : system.walls) walls.push_back(w.name());
  const std::vector<std::string> columns = timeseries_columns(walls, porosity_columns_);
  for (std::size_t k = 0; k < columns.size(); ++k) std::fprintf(out_, "%s%s", k == 0 ? "" : ",", columns[k].c_str());
  std::fputc('\n', out_);
}

TimeSeriesWriter::~TimeSeriesWriter() {
  if (out_) std::fclose(out_);
}

void TimeSeriesWriter::write(const System& system, const StageProgress& progress, const SystemStats& s,
                             const EnergyLedger& e, double ratio, const std::vector<double>& porosity) {
  std::fprintf(out_, "%lld,%.10g,%s,%.6g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%lld,%lld,%lld,%lld,%lld,%.6g",
               static_cast<long long>(system.step), system.time,
               progress.stage ? progress.stage->name.c_str() : "", system.settings.dt, s.kinetic, s.potential,
               s.contact_strain, s.bond_strain, e.slip, e.dashpot, e.local_damping, e.wall_work,
               static_cast<long long>(s.spheres), static_cast<long long>(s.contacts),
               static_cast<long long>(s.wall_contacts), static_cast<long long>(s.bonds_intact),
               static_cast<long long>(s.bonds_broken), ratio);
  for (const auto& w : system.walls) {
    const Vec3& f = w.force;
    const Vec3& d = w.displacement();
    const Vec3& v = w.velocity();
    std::fprintf(out_, ",%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.6g,%.6g,%.6g,%.10g", f.x(), f.y(), f.z(), d.x(),
                 d.y(), d.z(), v.x(), v.y(), v.z(), w.stress());
  }
  if (porosity_columns_ > 0) {
    double mean = 0.0;
    for (std::size_t k = 0; k < porosity_columns_; ++k) {
      const double value = k < porosity.size() ? porosity[k] : std::nan("");
      std::fprintf(out_, ",%.8g", value);
      mean += value;
    }
    std::fprintf(out_, ",%.8g", mean / static_cast<double>(porosity_columns_));
  }
  std::fputc('\n', out_);
  std::fflush(out_);
}

BreakLogWriter::BreakLogWriter(const fs::path& file) : out_(open_for_writing(file)) {
  std::fprintf(out_, "time,step,x,y,z,mode,sigma,tau,bond_radius,id_a,id_b,body,body_load\n");
  // A run killed before its first break (the end of a sitting) still leaves a readable log.
  std::fflush(out_);
}

BreakLogWriter::~BreakLogWriter() {
  if (out_) std::fclose(out_);
}

void BreakLogWriter::write(const std::vector<BreakEvent>& events) {
  if (events.empty()) return;
  for (const BreakEvent& b : events) {
    std::fprintf(out_, "%.10g,%lld,%.10g,%.10g,%.10g,%s,%.8g,%.8g,%.8g,%lld,%lld,%lld,%.8g\n", b.time,
                 static_cast<long long>(b.step), b.position.x(), b.position.y(), b.position.z(),
                 b.mode == BondFailure::tension ? "tension" : "shear", b.sigma, b.tau, b.radius,
                 static_cast<long long>(b.a), static_cast<long long>(b.b), static_cast<long long>(b.body), b.body_load);
  }
  std::fflush(out_);
}

void write_body_table(const fs::path& file, const std::vector<BodyRecord>& bodies) {
  std::FILE* out = open_for_writing(file);
  std::fprintf(out, "body,template_index,template,size,graded_size\n");
  // A restart that resumes before an adding stage holds that stage's records twice (from its
  // source run's table and from the stage): each body is written once.
  std::set<BodyId> written;
  for (const BodyRecord& b : bodies) {
    if (!written.insert(b.body).second) continue;
    std::fprintf(out, "%lld,%d,%s,%.10g,%.10g\n", static_cast<long long>(b.body), b.template_index,
                 b.template_name.c_str(), b.size, b.graded_size);
  }
  if (std::fclose(out) != 0) throw std::runtime_error(file.string() + ": write failed");
}

std::vector<BodyRecord> read_body_table(const fs::path& file) {
  const report::CsvTable table = report::CsvTable::read(file);
  std::vector<BodyRecord> out(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    out[r].body = static_cast<BodyId>(table.number(r, "body"));
    out[r].template_index = static_cast<int>(table.number(r, "template_index"));
    out[r].template_name = table.text(r, "template");
    out[r].size = table.number(r, "size");
    out[r].graded_size = table.number(r, "graded_size");
  }
  return out;
}

void merge_body_records(std::vector<BodyRecord>& records, const std::vector<BodyRecord>& more) {
  std::set<BodyId> listed;
  for (const BodyRecord& b : records) listed.insert(b.body);
  for (const BodyRecord& b : more)
    if (listed.insert(b.body).second) records.push_back(b);
  std::sort(records.begin(), records.end(), [](const BodyRecord& a, const BodyRecord& b) { return a.body < b.body; });
}

RunOutput::RunOutput(const spec::Scenario& scenario, const fs::path& dir, bool quiet)
    : scenario_(scenario), dir_(dir), quiet_(quiet) {}

void RunOutput::run_started(const System& system) {
  root_ = system.reducer().rank() == 0;
  run_start_ = last_progress_ = Clock::now();
  run_start_step_ = system.step;
  run_start_rebuilds_ = system.rebuild_count();
  const SystemStats stats = system.stats();  // collective
  const auto spheres = stats.spheres;
  spheres_ = static_cast<double>(spheres);
  const double critical = system.critical_timestep();
  geocell_ = scenario_geocell_flags(scenario_);
  if (!root_) return;
  if (!geocell_.empty()) geocell_log_ = std::make_unique<GeocellLog>(dir_ / "geocell.csv");
  const auto& spheres_measured = scenario_.output.porosity_spheres;
  series_ = std::make_unique<TimeSeriesWriter>(dir_ / "timeseries.csv", system, spheres_measured.size());
  if (!spheres_measured.empty()) {
    porosity_log_ = open_for_writing(dir_ / "porosity.csv");
    std::fprintf(porosity_log_, "stage,step,time");
    for (std::size_t k = 0; k < spheres_measured.size(); ++k) std::fprintf(porosity_log_, ",porosity_%zu", k);
    std::fprintf(porosity_log_, ",porosity_mean\n");
    std::fflush(porosity_log_);
  }
  if (scenario_.output.breaks) breaks_ = std::make_unique<BreakLogWriter>(dir_ / "breaks.csv");
  if (!system.body_records.empty()) write_body_table(dir_ / "bodies.csv", system.body_records);
  if (!quiet_) {
    // Counts over all ranks: this rank's own bond list holds only its share (and ghosts' bonds).
    std::printf("ballast: %s: %lld spheres, %zu walls, %lld bonds intact, dt %.4g s (critical %.4g s), %d rank(s)\n",
                scenario_.name.c_str(), static_cast<long long>(spheres), system.walls.size(),
                static_cast<long long>(stats.bonds_intact), system.settings.dt, critical, system.reducer().size());
    std::fflush(stdout);
  }
}

void RunOutput::stage_started(const System& system, const StageProgress& progress) {
  // A stage may have added spheres (add_particles): rates count the spheres there are now.
  if (!progress.stage->add_particles.empty()) {
    spheres_ = static_cast<double>(system.stats().spheres);  // collective
    // ... and its clusters' records: bodies.csv lists every generated body so far.
    if (root_ && !system.body_records.empty()) write_body_table(dir_ / "bodies.csv", system.body_records);
  }
  stage_start_ = Clock::now();
  stage_start_step_ = system.step;
  stage_start_fraction_ = std::max(0.0, progress.fraction);
  if (root_ && !quiet_) {
    std::printf("stage %zu/%zu '%s' from step %lld, t = %.6g s\n", progress.index + 1, scenario_.stages.size(),
                progress.stage->name.c_str(), static_cast<long long>(system.step), system.time);
    std::fflush(stdout);
  }
  write_row(system, progress);
}

void RunOutput::write_row(const System& system, const StageProgress& progress) {
  const SystemStats stats = system.stats();
  const double ratio = system.solve_ratio();
  // The ledger is accumulated per rank: the row reports its sum.
  double ledger[5] = {system.energy.slip, system.energy.dashpot, system.energy.local_damping, system.energy.wall_work,
                      system.energy.bond_released};
  system.reducer().sum(std::span<double>(ledger, 5));
  const EnergyLedger energy{ledger[0], ledger[1], ledger[2], ledger[3], ledger[4]};
  write_breaks(system);
  const std::vector<double> porosity = porosity_now(system);  // collective
  if (!root_) return;
  series_->write(system, progress, stats, energy, ratio, porosity);
}

std::vector<double> RunOutput::porosity_now(const System& system) const {
  std::vector<MeasureSphere> spheres;
  for (const auto& p : scenario_.output.porosity_spheres) spheres.push_back({p.center, p.radius});
  return spheres.empty() ? std::vector<double>{} : measure_porosity(system, spheres);
}

RunOutput::~RunOutput() {
  if (porosity_log_) std::fclose(porosity_log_);
}

void RunOutput::write_breaks(const System& system) {
  if (!scenario_.output.breaks) return;
  const auto& log = system.bonds.breaks;
  const std::size_t n_new = log.size() - breaks_written_;
  const auto* first = reinterpret_cast<const char*>(log.data() + breaks_written_);
  const std::vector<char> all =
      system.reducer().gather_to_root(std::span<const char>(first, n_new * sizeof(BreakEvent)));
  breaks_written_ = log.size();
  if (!root_ || all.empty()) return;
  std::vector<BreakEvent> events(all.size() / sizeof(BreakEvent));
  std::memcpy(static_cast<void*>(events.data()), all.data(), events.size() * sizeof(BreakEvent));
  std::sort(events.begin(), events.end(), [](const BreakEvent& x, const BreakEvent& y) {
    return std::tie(x.step, x.a, x.b) < std::tie(y.step, y.a, y.b);
  });
  breaks_->write(events);
}

void RunOutput::step_done(const System& system, const StageProgress& progress) {
  const auto every = scenario_.output.timeseries_every;
  if (every > 0 && system.step % every == 0) write_row(system, progress);
  if (quiet_ || !root_) return;
  const auto now = Clock::now();
  if (std::chrono::duration<double>(now - last_progress_).count() >= scenario_.output.progress_seconds) {
    last_progress_ = now;
    progress_line(system, progress);
  }
}

void RunOutput::progress_line(const System& system, const StageProgress& progress) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - stage_start_).count();
  const auto steps = static_cast<double>(system.step - stage_start_step_);
  const double rate = elapsed > 0.0 ? steps / elapsed : 0.0;
  const double eta = stage_seconds_left(elapsed, stage_start_fraction_, progress.fraction);
  std::printf("  step %lld  t %.6g s  stage '%s' %s  %.4g steps/s  %.3g particle-steps/s  ETA %s",
              static_cast<long long>(system.step), system.time, progress.stage->name.c_str(),
              progress.fraction >= 0.0 ? (std::to_string(static_cast<int>(100.0 * progress.fraction)) + "%").c_str() : "",
              rate, rate * spheres_, duration_text(eta).c_str());
  if (progress.solve_ratio >= 0.0) std::printf("  ratio %.3g", progress.solve_ratio);
  // The load cycle under way, from the first wall with a cyclic target (counted from 1).
  for (const Wall& w : system.walls) {
    const WallDrive& d = w.drive();
    const bool cyclic = d.kind == WallDrive::Kind::servo || d.kind == WallDrive::Kind::cycle_servo;
    if (!cyclic || !(d.cyclic_frequency > 0.0) || !(d.cyclic_amplitude != 0.0)) continue;
    std::printf("  cycle %lld", static_cast<long long>(std::floor((system.time - d.start_time) * d.cyclic_frequency + 1e-9)) + 1);
    break;
  }
  std::printf("\n");
  std::fflush(stdout);
}

void RunOutput::stage_finished(const System& system, const StageProgress& progress, bool met) {
  write_row(system, progress);
  const std::vector<double> porosity = porosity_now(system);  // collective
  if (root_ && porosity_log_ != nullptr) {
    double mean = 0.0, lo = 1.0, hi = 0.0;
    std::fprintf(porosity_log_, "%s,%lld,%.10g", progress.stage->name.c_str(), static_cast<long long>(system.step),
                 system.time);
    for (double p : porosity) {
      std::fprintf(porosity_log_, ",%.8g", p);
      mean += p / static_cast<double>(porosity.size());
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
    std::fprintf(porosity_log_, ",%.8g\n", mean);
    std::fflush(porosity_log_);
    if (!quiet_)
      std::printf("porosity after stage '%s': %.4f (%zu spheres, %.4f to %.4f)\n", progress.stage->name.c_str(), mean,
                  porosity.size(), lo, hi);
  }
  if (!geocell_.empty()) {
    const report::GeocellStrain g = live_geocell_strain(system, geocell_);  // collective
    if (root_) {
      geocell_log_->write(progress.stage->name, system.step, system.time, g);
      if (!quiet_)
        std::printf("geocell after stage '%s': mean tensile strain %.3f %% (%lld of %lld intact bonds), %lld bonds broken\n",
                    progress.stage->name.c_str(), 100.0 * g.mean_tensile_strain, static_cast<long long>(g.in_tension),
                    static_cast<long long>(g.bonds_intact), static_cast<long long>(g.bonds_broken));
    }
  }
  if (!root_ || quiet_) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - stage_start_).count();
  std::printf("stage '%s' %s after %lld steps (%.1f s)\n", progress.stage->name.c_str(),
              met ? "done" : "stopped before its criterion", static_cast<long long>(progress.steps), elapsed);
  std::fflush(stdout);
}

void RunOutput::run_finished(const System& system) {
  write_breaks(system);
  if (!root_) return;
  if (!quiet_) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - run_start_).count();
    const auto steps = static_cast<double>(system.step - run_start_step_);
    const double n = spheres_;
    std::printf("performance: %.0f spheres x %.0f steps in %.2f s = %.4g particle-steps/s on %d rank(s); %lld rebuilds; "
                "rank 0: %s\n",
                n, steps, elapsed, elapsed > 0.0 ? n * steps / elapsed : 0.0, system.reducer().size(),
                static_cast<long long>(system.rebuild_count() - run_start_rebuilds_), system.timers.summary().c_str());
  }
  // Lost spheres change the result, so they are reported even by a quiet run.
  if (system.lost_spheres() > 0)
    std::printf("lost: %lld spheres left the domain and were deleted, with %lld bonds (domain.delete_outside)\n",
                static_cast<long long>(system.lost_spheres()), static_cast<long long>(system.lost_bonds()));
  std::fflush(stdout);
}

}  // namespace ballast::io
