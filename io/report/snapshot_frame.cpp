#include "io/report/snapshot_frame.hpp"

#include "io/hdf5_file.hpp"
#include "io/snapshot_layout.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <regex>
#include <stdexcept>
#include <tuple>

namespace ballast::io::report {
namespace fs = std::filesystem;

std::vector<SnapshotRef> list_snapshots(const fs::path& run_dir) {
  std::map<std::int64_t, SnapshotRef> found;
  std::error_code ec;
  static const std::regex step_dir(R"(step_(\d{9}))"), merged_file(R"(step_(\d{9})\.h5)");
  std::smatch m;
  if (fs::is_directory(run_dir / "snapshots", ec))
    for (const auto& e : fs::directory_iterator(run_dir / "snapshots", ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && std::regex_match(name, m, step_dir)) found[std::stoll(m[1].str())] = {std::stoll(m[1].str()), e.path(), false};
    }
  if (fs::is_directory(run_dir / "merged", ec))
    for (const auto& e : fs::directory_iterator(run_dir / "merged", ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && std::regex_match(name, m, merged_file)) found[std::stoll(m[1].str())] = {std::stoll(m[1].str()), e.path(), true};
    }
  std::vector<SnapshotRef> out;
  for (auto& [step, ref] : found) out.push_back(ref);
  return out;
}

std::int64_t SnapshotFrame::index_of(ParticleId id) const {
  const auto it = std::lower_bound(spheres.id.begin(), spheres.id.begin() + static_cast<std::ptrdiff_t>(spheres.n_owned), id);
  if (it == spheres.id.begin() + static_cast<std::ptrdiff_t>(spheres.n_owned) || *it != id) return -1;
  return it - spheres.id.begin();
}

namespace {

/// Reads one file (rank or merged) and adds its contents to `frame`.
void read_file(const fs::path& file, SnapshotFrame& frame, bool first) {
  const h5::File f = h5::File::open(file);
  const std::string format = f.string_attribute("format");
  if (format != "ballast-snapshot" && format != "ballast-merged") throw f.error("not a ballast snapshot (format '" + format + "')");
  Particles part;
  layout::read_spheres(f, part, f.int_attribute("spheres"));
  frame.spheres.append_owned(part);
  BondStore b;
  layout::read_bonds(f, b, f.int_attribute("bonds"), f.int_attribute("breaks"));
  for (std::size_t k = 0; k < b.size(); ++k) frame.bonds.append(b.a[k], b.b[k], b.section[k], b.state[k], b.broken[k] != 0, b.body[k]);
  frame.bonds.breaks.insert(frame.bonds.breaks.end(), b.breaks.begin(), b.breaks.end());
  const layout::HistoryTable pairs = layout::read_history(f, "/contacts/pairs");
  for (std::size_t k = 0; k < pairs.size(); ++k)
    frame.contacts.emplace_back(std::min(pairs.a[k], pairs.b[k]), std::max(pairs.a[k], pairs.b[k]));
  if (first) {
    frame.step = f.int_attribute("step");
    frame.time = f.double_attribute("time");
    const std::vector<std::string> text = f.read_strings("/scenario/text");
    frame.scenario_text = text.empty() ? std::string() : text.front();
    frame.overrides = f.read_strings("/scenario/overrides");
    if (format == "ballast-snapshot") frame.scenario_file = f.string_attribute("scenario_file");
  }
}

}  // namespace

namespace {

std::vector<fs::path> files_of(const SnapshotRef& ref) {
  std::vector<fs::path> files;
  if (ref.merged) {
    files.push_back(ref.path);
  } else {
    static const std::regex rank_file(R"(rank_\d{4,}\.h5)");
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(ref.path, ec))
      if (std::regex_match(e.path().filename().string(), rank_file)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw std::runtime_error(ref.path.string() + ": no rank files");
  }
  return files;
}

}  // namespace

ScenarioSource read_scenario_source(const SnapshotRef& ref) {
  h5::quiet_errors();
  try {
    const h5::File f = h5::File::open(files_of(ref).front());
    ScenarioSource s;
    const std::vector<std::string> text = f.read_strings("/scenario/text");
    s.text = text.empty() ? std::string() : text.front();
    s.overrides = f.read_strings("/scenario/overrides");
    if (f.string_attribute("format") == "ballast-snapshot") s.file = f.string_attribute("scenario_file");
    return s;
  } catch (const h5::Error& e) {
    throw std::runtime_error(e.what());
  }
}

SnapshotFrame read_frame(const SnapshotRef& ref) {
  h5::quiet_errors();
  SnapshotFrame frame;
  const std::vector<fs::path> files = files_of(ref);
  try {
    for (std::size_t k = 0; k < files.size(); ++k) read_file(files[k], frame, k == 0);
  } catch (const h5::Error& e) {
    throw std::runtime_error(e.what());
  }
  // Spheres by ID, bonds by (a, b), events by (step, a, b): the same order for either form.
  std::vector<std::size_t> order(frame.spheres.n_owned);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return frame.spheres.id[x] < frame.spheres.id[y]; });
  Particles scratch;
  frame.spheres.permute_owned(order, scratch);
  std::vector<std::size_t> bo(frame.bonds.size());
  std::iota(bo.begin(), bo.end(), std::size_t{0});
  const BondStore& src = frame.bonds;
  std::sort(bo.begin(), bo.end(), [&](std::size_t x, std::size_t y) { return std::tie(src.a[x], src.b[x]) < std::tie(src.a[y], src.b[y]); });
  BondStore sorted;
  for (const std::size_t k : bo) sorted.append(src.a[k], src.b[k], src.section[k], src.state[k], src.broken[k] != 0, src.body[k]);
  sorted.breaks = src.breaks;
  std::sort(sorted.breaks.begin(), sorted.breaks.end(), [](const BreakEvent& x, const BreakEvent& y) {
    return std::tie(x.step, x.a, x.b) < std::tie(y.step, y.a, y.b);
  });
  frame.bonds = std::move(sorted);
  std::sort(frame.contacts.begin(), frame.contacts.end());
  frame.contacts.erase(std::unique(frame.contacts.begin(), frame.contacts.end()), frame.contacts.end());
  return frame;
}

}  // namespace ballast::io::report
