#include "io/snapshot.hpp"

#include "engine/scenario/measure.hpp"
#include "io/build_info.hpp"
#include "io/hdf5_file.hpp"
#include "io/scenario_branch.hpp"
#include "io/snapshot_layout.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <system_error>
#include <type_traits>

namespace ballast::io {
namespace fs = std::filesystem;

std::string scenario_hash(const spec::Scenario& scenario) {
  std::uint64_t h = 14695981039346656037ULL;
  auto mix = [&h](const std::string& s) {
    for (const char c : s) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
    h ^= 0xffU;  // separator, so "ab"+"c" and "a"+"bc" differ
    h *= 1099511628211ULL;
  };
  mix(scenario.source_text);
  for (const auto& o : scenario.overrides) mix(o);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

std::string engine_version() { return BALLAST_VERSION; }
std::string git_revision() { return BALLAST_GIT_REVISION; }

fs::path snapshot_step_dir(const fs::path& run_dir, std::int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step_%09lld", static_cast<long long>(step));
  return run_dir / "snapshots" / buf;
}

fs::path snapshot_rank_file(const fs::path& step_dir, int rank) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "rank_%04d.h5", rank);
  return step_dir / buf;
}

namespace {

/// Pushes a closed file's data to the disk before it gets its final name, so the rename never
/// publishes a file whose blocks are still only in the page cache.
void sync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY);
  if (fd < 0) throw SnapshotError(file.string() + ": cannot reopen to sync");
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw SnapshotError(file.string() + ": fsync failed");
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : "\n") + s;
  return out;
}

}  // namespace

fs::path write_snapshot(const System& system, const spec::Scenario& scenario, const fs::path& step_dir,
                        const StageProgress* progress) {
  const Reducer& red = system.reducer();
  const int rank = red.rank();
  std::int64_t totals[3] = {static_cast<std::int64_t>(system.particles.n_owned),
                            static_cast<std::int64_t>(system.bonds.size()),
                            static_cast<std::int64_t>(system.bonds.breaks.size())};
  red.sum(std::span<std::int64_t>(totals, 3));

  const fs::path file = snapshot_rank_file(step_dir, rank);
  const fs::path tmp = fs::path(file.string() + ".tmp");
  std::error_code ec;
  fs::create_directories(step_dir, ec);  // every rank may race here; only the outcome matters
  if (!fs::is_directory(step_dir, ec)) throw SnapshotError(step_dir.string() + ": cannot create snapshot directory");
  if (fs::exists(file, ec)) throw SnapshotError(file.string() + ": snapshot exists already; not overwriting it");
  fs::remove(tmp, ec);  // left by a killed writer

  ContactHistory pairs(3), wall_pairs(3);
  system.save_contact_history(pairs);
  system.save_wall_contact_history(wall_pairs);
  const layout::HistoryTable pair_table = layout::history_table(pairs);
  const layout::HistoryTable wall_table = layout::history_table(wall_pairs);

  h5::File f = h5::File::create(tmp);
  f.attribute("format", std::string("ballast-snapshot"));
  f.attribute("format_version", snapshot_format_version);
  f.attribute("step", system.step);
  f.attribute("time", system.time);
  const StageProgress none;
  const StageProgress& p = progress != nullptr ? *progress : none;
  f.attribute("cycle", cycles_completed(scenario, p, system.time));
  f.attribute("rank", std::int64_t{rank});
  f.attribute("ranks", std::int64_t{red.size()});
  f.attribute("units", std::string("SI"));
  f.attribute("scenario_name", scenario.name);
  f.attribute("scenario_file", scenario.source_file);
  f.attribute("scenario_hash", scenario_hash(scenario));
  f.attribute("engine_version", engine_version());
  f.attribute("git_revision", git_revision());
  f.attribute("spheres", static_cast<std::int64_t>(system.particles.n_owned));
  f.attribute("bonds", static_cast<std::int64_t>(system.bonds.size()));
  f.attribute("breaks", static_cast<std::int64_t>(system.bonds.breaks.size()));
  f.attribute("total_spheres", totals[0]);
  f.attribute("total_bonds", totals[1]);
  f.attribute("total_breaks", totals[2]);
  f.attribute("pair_contacts", static_cast<std::int64_t>(pair_table.size()));
  f.attribute("wall_contacts", static_cast<std::int64_t>(wall_table.size()));
  f.attribute("dt", system.settings.dt);
  f.attribute("rebuilds", system.rebuild_count());
  f.attribute("energy_slip", system.energy.slip);
  f.attribute("energy_dashpot", system.energy.dashpot);
  f.attribute("energy_local_damping", system.energy.local_damping);
  f.attribute("energy_wall_work", system.energy.wall_work);
  f.attribute("energy_bond_released", system.energy.bond_released);
  f.attribute("stage_index", static_cast<std::int64_t>(p.index));
  f.attribute("stage_steps", p.steps);
  f.attribute("stage_start_time", p.start_time);
  f.attribute("stage_travel_start_x", p.travel_start.x());
  f.attribute("stage_travel_start_y", p.travel_start.y());
  f.attribute("stage_travel_start_z", p.travel_start.z());
  // Scenario text as a dataset: attributes are limited to 64 KiB and scenarios may be larger.
  f.create_group("/scenario");
  f.write_strings("/scenario/text", {scenario.source_text});
  f.write_strings("/scenario/overrides", scenario.overrides);
  f.attribute("scenario_overrides", joined(scenario.overrides));

  layout::write_spheres(f, system.particles, system.particles.n_owned);
  layout::write_bonds(f, system.bonds);
  layout::write_history(f, "/contacts/pairs", pair_table);
  layout::write_history(f, "/contacts/walls", wall_table);
  layout::write_walls(f, layout::wall_table(system.walls));
  f.close();
  sync_file(tmp);
  fs::rename(tmp, file, ec);
  if (ec) throw SnapshotError(tmp.string() + ": cannot rename to " + file.filename().string() + ": " + ec.message());
  return file;
}

SnapshotHeader read_snapshot_header(const fs::path& file) {
  try {
    const h5::File f = h5::File::open(file);
    if (f.string_attribute("format") != "ballast-snapshot")
      throw f.error("not a ballast snapshot (attribute format is '" + f.string_attribute("format") + "')");
    const std::int64_t version = f.int_attribute("format_version");
    if (version != snapshot_format_version)
      throw f.error("snapshot format version " + std::to_string(version) + ", this build reads " +
                    std::to_string(snapshot_format_version));
    SnapshotHeader h;
    h.step = f.int_attribute("step");
    h.time = f.double_attribute("time");
    h.cycle = f.int_attribute("cycle");
    h.rank = static_cast<int>(f.int_attribute("rank"));
    h.ranks = static_cast<int>(f.int_attribute("ranks"));
    h.scenario_hash = f.string_attribute("scenario_hash");
    h.engine_version = f.string_attribute("engine_version");
    h.git_revision = f.string_attribute("git_revision");
    h.spheres = f.int_attribute("spheres");
    h.bonds = f.int_attribute("bonds");
    h.breaks = f.int_attribute("breaks");
    h.total_spheres = f.int_attribute("total_spheres");
    h.total_bonds = f.int_attribute("total_bonds");
    h.total_breaks = f.int_attribute("total_breaks");
    return h;
  } catch (const h5::Error& e) {
    throw SnapshotError(e.what());
  }
}

void read_snapshot_state(const fs::path& file, RestoredState& state, ResumePoint& at) {
  const SnapshotHeader h = read_snapshot_header(file);
  try {
    const h5::File f = h5::File::open(file);
    layout::read_spheres(f, state.particles, h.spheres);
    layout::read_bonds(f, state.bonds, h.bonds, h.breaks);
    for (auto [group, history] : {std::pair{"/contacts/pairs", &state.pair_history},
                                  std::pair{"/contacts/walls", &state.wall_history}}) {
      const layout::HistoryTable t = layout::read_history(f, group);
      history->clear();
      history->reserve(t.size());
      for (std::size_t k = 0; k < t.size(); ++k)
        history->store(ContactKey{t.a[k], t.b[k], t.feature[k]}, std::span<const double>(&t.values[3 * k], 3));
    }
    const layout::WallTable w = layout::read_walls(f);
    state.walls.assign(w.size(), RestoredWall{});
    const std::size_t nd = layout::drive_columns.size();
    for (std::size_t k = 0; k < w.size(); ++k) {
      RestoredWall& r = state.walls[k];
      r.name = w.name[k];
      r.displacement = Vec3(w.displacement[3 * k], w.displacement[3 * k + 1], w.displacement[3 * k + 2]);
      r.velocity = Vec3(w.velocity[3 * k], w.velocity[3 * k + 1], w.velocity[3 * k + 2]);
      r.force = Vec3(w.force[3 * k], w.force[3 * k + 1], w.force[3 * k + 2]);
      r.contact_stiffness = w.contact_stiffness[k];
      r.enabled = w.enabled[k] != 0;
      const double* q = &w.placement[9 * k];
      r.offset = Vec3(q[0], q[1], q[2]);
      r.lo = Vec3(q[3], q[4], q[5]);
      r.hi = Vec3(q[6], q[7], q[8]);
      const auto kind = std::find(layout::drive_kinds.begin(), layout::drive_kinds.end(), w.kind[k]);
      r.drive.kind = static_cast<WallDrive::Kind>(kind - layout::drive_kinds.begin());
      const double* d = &w.drive[k * nd];
      r.drive.velocity = Vec3(d[0], d[1], d[2]);
      r.drive.direction = Vec3(d[3], d[4], d[5]);
      r.drive.amplitude = d[6];
      r.drive.frequency = d[7];
      r.drive.phase = d[8];
      r.drive.start_time = d[9];
      r.drive.target_force = d[10];
      r.drive.cyclic_amplitude = d[11];
      r.drive.cyclic_frequency = d[12];
      r.drive.gain = d[13];
      r.drive.max_speed = d[14];
      const double* c = &w.cycle_servo[k * layout::cycle_servo_columns];
      r.drive.travel_amplitude = c[0];
      r.cycle_servo = CycleServoState::unpacked(c + 1);
    }
    state.step = h.step;
    state.time = h.time;
    state.dt = f.double_attribute("dt");
    state.rebuilds = f.int_attribute("rebuilds");
    state.energy.slip = f.double_attribute("energy_slip");
    state.energy.dashpot = f.double_attribute("energy_dashpot");
    state.energy.local_damping = f.double_attribute("energy_local_damping");
    state.energy.wall_work = f.double_attribute("energy_wall_work");
    state.energy.bond_released = f.double_attribute("energy_bond_released");
    at.progress.index = static_cast<std::size_t>(f.int_attribute("stage_index"));
    at.progress.steps = f.int_attribute("stage_steps");
    at.progress.start_time = f.double_attribute("stage_start_time");
    at.progress.travel_start = Vec3(f.double_attribute("stage_travel_start_x"), f.double_attribute("stage_travel_start_y"),
                                    f.double_attribute("stage_travel_start_z"));
  } catch (const h5::Error& e) {
    throw SnapshotError(e.what());
  }
}

namespace {

void add_ledger(EnergyLedger& into, const EnergyLedger& e) {
  into.slip += e.slip;
  into.dashpot += e.dashpot;
  into.local_damping += e.local_damping;
  into.wall_work += e.wall_work;
  into.bond_released += e.bond_released;
}

}  // namespace

void read_restart(const fs::path& step_dir, int rank, int ranks, const spec::Scenario& scenario,
                  RestoredState& state, ResumePoint& at, bool branch) {
  auto require_file = [&](const fs::path& file) {
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) return;
    const bool tmp = fs::exists(file.string() + ".tmp", ec);
    throw SnapshotError(file.string() + (tmp ? ": missing (only its .tmp: the write was interrupted)" : ": missing") +
                        "; a restart needs every rank file of the run that wrote it");
  };
  const fs::path first = snapshot_rank_file(step_dir, 0);
  require_file(first);
  const SnapshotHeader h0 = read_snapshot_header(first);
  if (h0.scenario_hash != scenario_hash(scenario)) {
    if (!branch)
      throw SnapshotError(first.string() + ": written for another scenario text or other --set overrides (hash " +
                          h0.scenario_hash + ", this run " + scenario_hash(scenario) +
                          "); --branch continues it if the two agree up to its stage");
    const h5::File f = h5::File::open(first);
    const auto text = f.read_strings("/scenario/text");
    const ScenarioText from{text.empty() ? std::string() : text.front(), f.read_strings("/scenario/overrides"),
                            first.string() + " (its scenario)"};
    const ScenarioText to{scenario.source_text, scenario.overrides, scenario.source_file};
    const auto stage = static_cast<std::size_t>(f.int_attribute("stage_index"));
    const std::string differs = branch_difference(from, to, stage);
    if (!differs.empty())
      throw SnapshotError(first.string() + ": cannot branch from it: " + differs + " differs between its scenario and " +
                          scenario.source_file + ", and the snapshot is in stage " + std::to_string(stage + 1) +
                          " (stages up to it, and every key but name, output, measure, decomposition and stages, must agree)");
  }
  const int writers = h0.ranks;
  // At the writer's rank count each rank reads its own file first, so spheres keep their order
  // and the continuation is bit-identical. At another rank count every rank takes the whole
  // model; the halo's first exchange keeps each rank's own cells (results then agree within the
  // 1-vs-N tolerance). Break logs and energy ledgers are per rank: at another rank count, old
  // rank r's log goes to new rank r mod ranks and the summed ledger to new rank 0.
  const bool same_count = writers == ranks;
  std::vector<int> order;
  if (same_count) order.push_back(rank);
  for (int r = 0; r < writers; ++r)
    if (!same_count || r != rank) order.push_back(r);
  EnergyLedger total;
  bool base = true;
  for (int r : order) {
    const fs::path file = snapshot_rank_file(step_dir, r);
    require_file(file);
    const SnapshotHeader h = read_snapshot_header(file);
    if (h.ranks != writers || h.step != h0.step || h.scenario_hash != h0.scenario_hash || h.rank != r)
      throw SnapshotError(file.string() + ": does not belong with " + first.filename().string() +
                          " (other step, rank count, rank or scenario)");
    const bool my_log = same_count ? r == rank : r % ranks == rank;
    if (base) {
      read_snapshot_state(file, state, at);
      add_ledger(total, state.energy);
      if (!my_log) state.bonds.breaks.clear();
      base = false;
      continue;
    }
    RestoredState part;
    ResumePoint ignored;
    read_snapshot_state(file, part, ignored);
    add_ledger(total, part.energy);
    state.particles.append_owned(part.particles);
    const BondStore& b = part.bonds;
    for (std::size_t k = 0; k < b.size(); ++k)
      state.bonds.append(b.a[k], b.b[k], b.section[k], b.state[k], b.broken[k] != 0, b.body[k]);
    if (my_log) state.bonds.breaks.insert(state.bonds.breaks.end(), b.breaks.begin(), b.breaks.end());
    part.pair_history.for_each([&](const ContactKey& key, std::span<const double> v) { state.pair_history.store(key, v); });
    part.wall_history.for_each([&](const ContactKey& key, std::span<const double> v) { state.wall_history.store(key, v); });
  }
  if (!same_count) state.energy = rank == 0 ? total : EnergyLedger{};
}

SnapshotWriter::SnapshotWriter(const spec::Scenario& scenario, fs::path run_dir, bool overwrite, bool quiet)
    : scenario_(scenario), run_dir_(std::move(run_dir)), overwrite_(overwrite), quiet_(quiet) {}

void SnapshotWriter::run_started(const System& system) {
  if (scenario_.output.snapshot_every <= 0) return;
  const Reducer& red = system.reducer();
  const fs::path dir = run_dir_ / "snapshots";
  std::error_code ec;
  bool refuse = false;
  if (red.rank() == 0 && fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
    if (overwrite_) {
      fs::remove_all(dir, ec);
      fs::remove_all(run_dir_ / "merged", ec);
      if (!quiet_) std::printf("snapshots: removed the snapshots of an earlier run in %s (--overwrite)\n", dir.c_str());
    } else {
      refuse = true;
    }
  }
  // The reduction doubles as a barrier: no rank writes before rank 0 has cleared the directory.
  if (red.any(refuse))
    throw SnapshotError(dir.string() + ": holds snapshots of an earlier run; pass --overwrite to replace them");
}

void SnapshotWriter::step_done(const System& system, const StageProgress& progress) {
  const auto every = scenario_.output.snapshot_every;
  if (every > 0 && system.step % every == 0 && system.step != last_step_) write(system, progress);
}

void SnapshotWriter::write(const System& system, const StageProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path step_dir = snapshot_step_dir(run_dir_, system.step);
  const Reducer& red = system.reducer();
  std::error_code ec;
  // Agreed over ranks before anyone writes, so one rank's refusal cannot leave others waiting.
  const bool clash = fs::exists(snapshot_rank_file(step_dir, red.rank()), ec);
  if (red.any(clash)) throw SnapshotError(step_dir.string() + ": snapshot exists already; not overwriting it");
  fs::path file;
  std::string failure;
  try {
    file = write_snapshot(system, scenario_, step_dir, &progress);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (red.any(!failure.empty()))
    throw SnapshotError(failure.empty() ? "a snapshot failed on another rank" : failure);
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  bytes_ += static_cast<double>(fs::file_size(file, ec));
  ++written_;
  last_step_ = system.step;
}

void SnapshotWriter::run_interrupted(const System& system, const StageProgress& progress) {
  if (scenario_.output.snapshot_every <= 0 || system.step == last_step_) return;
  write(system, progress);
  if (system.reducer().rank() == 0 && !quiet_) {
    std::printf("snapshot: stopped at step %lld, state written to %s\n", static_cast<long long>(system.step),
                snapshot_step_dir(run_dir_, system.step).c_str());
    std::fflush(stdout);
  }
}

void SnapshotWriter::stage_finished(const System& system, const StageProgress& progress, bool /*criterion_met*/) {
  if (scenario_.output.snapshot_every <= 0 || system.step == last_step_) return;
  if (progress.index + 1 == scenario_.stages.size()) write(system, progress);
}

void SnapshotWriter::run_finished(const System& system) {
  if (scenario_.output.snapshot_every <= 0) return;
  const Reducer& red = system.reducer();
  const double slowest = red.max(seconds_);
  const double bytes = red.sum(bytes_);
  if (red.rank() != 0 || quiet_ || written_ == 0) return;
  const double n = static_cast<double>(written_);
  std::printf("snapshots: %lld written to %s, %.3g s each (slowest rank), %.3g MB each over %d rank file(s)\n",
              static_cast<long long>(written_), (run_dir_ / "snapshots").c_str(), slowest / n, bytes / n / 1e6,
              red.size());
  std::fflush(stdout);
}

}  // namespace ballast::io
