#include "io/snapshot_merge.hpp"

#include "io/hdf5_file.hpp"
#include "io/number_text.hpp"
#include "io/snapshot.hpp"
#include "io/snapshot_layout.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <regex>
#include <system_error>
#include <tuple>

namespace ballast::io {
namespace fs = std::filesystem;

std::vector<std::uint64_t> dataset_shape(const fs::path& file, const std::string& name) {
  try {
    return h5::File::open(file).shape(name);
  } catch (const h5::Error& e) {
    throw SnapshotError(e.what());
  }
}

namespace {

/// What one step directory holds, after the header checks.
struct StepFiles {
  std::int64_t step = 0;
  std::vector<fs::path> files;  ///< by rank
  std::vector<SnapshotHeader> headers;
};

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

/// Reads every header of `step_dir` and checks the set is complete and consistent.
StepFiles check_step(const fs::path& step_dir) {
  std::vector<std::string> problems;
  static const std::regex dir_name(R"(step_(\d{9}))");
  static const std::regex rank_name(R"(rank_(\d{4,})\.h5)");
  static const std::regex tmp_name(R"(rank_(\d{4,})\.h5\.tmp)");
  std::smatch m;
  const std::string dname = step_dir.filename().string();
  if (!std::regex_match(dname, m, dir_name))
    throw SnapshotError(step_dir.string() + ": not a snapshot step directory (expected step_NNNNNNNNN)");
  StepFiles out;
  out.step = std::stoll(m[1].str());

  std::map<int, fs::path> found;
  std::map<int, fs::path> unfinished;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(step_dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, rank_name)) found[std::stoi(m[1].str())] = entry.path();
    else if (std::regex_match(name, m, tmp_name)) unfinished[std::stoi(m[1].str())] = entry.path();
    else problems.push_back(entry.path().string() + ": unexpected file");
  }
  if (ec) throw SnapshotError(step_dir.string() + ": cannot list: " + ec.message());
  if (found.empty()) {
    std::string msg = step_dir.string() + ": no rank files";
    if (!unfinished.empty()) {
      msg += "; only unfinished";
      for (const auto& [rank, file] : unfinished) msg.append(" ").append(file.filename().string());
      msg += " (a write was interrupted)";
    }
    problems.push_back(msg);
    throw SnapshotError("step " + std::to_string(out.step) + " cannot be merged:" + join_lines(problems));
  }

  std::map<int, SnapshotHeader> headers;
  for (const auto& [rank, file] : found) {
    try {
      const SnapshotHeader h = read_snapshot_header(file);
      if (h.rank != rank) problems.push_back(file.string() + ": holds rank " + std::to_string(h.rank));
      if (h.step != out.step) problems.push_back(file.string() + ": holds step " + std::to_string(h.step));
      headers[rank] = h;
    } catch (const SnapshotError& e) {
      problems.push_back(e.what());
    }
  }
  if (!headers.empty()) {
    const auto& [first_rank, ref] = *headers.begin();
    const std::string ref_name = found[first_rank].filename().string();
    for (const auto& [rank, h] : headers) {
      const std::string f = found[rank].string();
      if (h.ranks != ref.ranks)
        problems.push_back(f + ": written by a run of " + std::to_string(h.ranks) + " ranks, " + ref_name + " by " +
                           std::to_string(ref.ranks));
      if (h.scenario_hash != ref.scenario_hash)
        problems.push_back(f + ": scenario hash " + h.scenario_hash + " differs from " + ref_name + " (" +
                           ref.scenario_hash + "): files of different runs");
      if (h.time != ref.time) problems.push_back(f + ": time differs from " + ref_name);
      if (h.total_spheres != ref.total_spheres || h.total_bonds != ref.total_bonds ||
          h.total_breaks != ref.total_breaks)
        problems.push_back(f + ": global counts differ from " + ref_name);
    }
    for (int r = 0; r < ref.ranks; ++r) {
      if (found.count(r) != 0) continue;
      const fs::path want = snapshot_rank_file(step_dir, r);
      problems.push_back(want.string() + ": missing" +
                         (unfinished.count(r) != 0 ? " (its .tmp is there: the write was interrupted)" : ""));
    }
    for (const auto& [rank, file] : found)
      if (rank >= ref.ranks) problems.push_back(file.string() + ": rank beyond the run's " + std::to_string(ref.ranks));
    if (problems.empty()) {
      std::int64_t s = 0, b = 0, k = 0;
      for (const auto& [rank, h] : headers) {
        s += h.spheres;
        b += h.bonds;
        k += h.breaks;
      }
      auto check_sum = [&](const char* what, std::int64_t sum, std::int64_t total) {
        if (sum != total)
          problems.push_back(step_dir.string() + ": rank files hold " + std::to_string(sum) + " " + what +
                             ", the run had " + std::to_string(total));
      };
      check_sum("spheres", s, ref.total_spheres);
      check_sum("bonds", b, ref.total_bonds);
      check_sum("break events", k, ref.total_breaks);
    }
  }
  if (!problems.empty())
    throw SnapshotError("step " + std::to_string(out.step) + " cannot be merged:" + join_lines(problems));
  for (const auto& [rank, file] : found) {
    out.files.push_back(file);
    out.headers.push_back(headers[rank]);
  }
  return out;
}

/// Appends every field of `part` to `all` (entries [at, at + part.n_owned)).
void append_spheres(Particles& all, std::size_t at, Particles& part) {
  all.for_each_field([&](const FieldInfo& info, auto& dst) {
    using V = std::decay_t<decltype(dst)>;
    part.for_each_field([&](const FieldInfo& pinfo, auto& src) {
      if constexpr (std::is_same_v<std::decay_t<decltype(src)>, V>) {
        if (pinfo.name == info.name) std::copy(src.begin(), src.end(), dst.begin() + static_cast<std::ptrdiff_t>(at));
      }
    });
  });
}

void sort_history(layout::HistoryTable& t) {
  std::vector<std::size_t> order(t.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return std::tie(t.a[x], t.b[x], t.feature[x]) < std::tie(t.a[y], t.b[y], t.feature[y]);
  });
  layout::HistoryTable s;
  for (const std::size_t k : order) {
    s.a.push_back(t.a[k]);
    s.b.push_back(t.b[k]);
    s.feature.push_back(t.feature[k]);
    s.values.insert(s.values.end(), t.values.begin() + static_cast<std::ptrdiff_t>(3 * k),
                    t.values.begin() + static_cast<std::ptrdiff_t>(3 * k + 3));
  }
  t = std::move(s);
}

void append_history(layout::HistoryTable& all, const layout::HistoryTable& t) {
  all.a.insert(all.a.end(), t.a.begin(), t.a.end());
  all.b.insert(all.b.end(), t.b.begin(), t.b.end());
  all.feature.insert(all.feature.end(), t.feature.begin(), t.feature.end());
  all.values.insert(all.values.end(), t.values.begin(), t.values.end());
}

}  // namespace

MergedStep merge_step(const fs::path& step_dir, const fs::path& out_dir, bool overwrite) {
  const StepFiles files = check_step(step_dir);
  const SnapshotHeader& head = files.headers.front();
  MergedStep result;
  result.step = files.step;
  result.ranks = head.ranks;
  char name[32];
  std::snprintf(name, sizeof name, "step_%09lld", static_cast<long long>(files.step));
  result.h5 = out_dir / (std::string(name) + ".h5");
  result.xdmf = out_dir / (std::string(name) + ".xmf");
  std::error_code ec;
  if (!overwrite && (fs::exists(result.h5, ec) || fs::exists(result.xdmf, ec)))
    throw SnapshotError(result.h5.string() + ": merged file exists already; pass --overwrite to replace it");

  Particles spheres;
  spheres.resize(static_cast<std::size_t>(head.total_spheres));
  spheres.n_owned = static_cast<std::size_t>(head.total_spheres);
  std::vector<BondStore> bond_parts(files.files.size());
  std::vector<BreakEvent> breaks;
  layout::HistoryTable pairs, wall_pairs;
  layout::WallTable walls;
  std::vector<std::string> scenario_text, overrides;
  std::size_t at = 0;
  std::vector<std::string> problems;
  for (std::size_t r = 0; r < files.files.size(); ++r) {
    try {
      const h5::File f = h5::File::open(files.files[r]);
      Particles part;
      layout::read_spheres(f, part, files.headers[r].spheres);
      append_spheres(spheres, at, part);
      at += part.n_owned;
      layout::read_bonds(f, bond_parts[r], files.headers[r].bonds, files.headers[r].breaks);
      breaks.insert(breaks.end(), bond_parts[r].breaks.begin(), bond_parts[r].breaks.end());
      append_history(pairs, layout::read_history(f, "/contacts/pairs"));
      append_history(wall_pairs, layout::read_history(f, "/contacts/walls"));
      if (r == 0) {
        walls = layout::read_walls(f);
        scenario_text = f.read_strings("/scenario/text");
        overrides = f.read_strings("/scenario/overrides");
      }
    } catch (const h5::Error& e) {
      problems.push_back(e.what());
    }
  }
  if (!problems.empty())
    throw SnapshotError("step " + std::to_string(files.step) + " cannot be merged:" + join_lines(problems));

  // Spheres by global ID; a repeated ID means two ranks claimed one sphere.
  std::vector<std::size_t> order(spheres.n_owned);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return spheres.id[x] < spheres.id[y]; });
  Particles scratch;
  spheres.permute_owned(order, scratch);
  for (std::size_t k = 1; k < spheres.n_owned; ++k)
    if (spheres.id[k] == spheres.id[k - 1])
      throw SnapshotError(step_dir.string() + ": sphere ID " + std::to_string(spheres.id[k]) +
                          " is in more than one rank file");

  // Bonds by (a, b), each with the merged index of its two spheres for the XDMF polylines.
  struct BondRef {
    ParticleId a, b;
    std::size_t part, k;
  };
  std::vector<BondRef> refs;
  for (std::size_t r = 0; r < bond_parts.size(); ++r)
    for (std::size_t k = 0; k < bond_parts[r].size(); ++k) refs.push_back({bond_parts[r].a[k], bond_parts[r].b[k], r, k});
  std::sort(refs.begin(), refs.end(), [](const BondRef& x, const BondRef& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  BondStore bonds;
  std::vector<std::int64_t> vertices;
  vertices.reserve(2 * refs.size());
  auto index_of = [&](ParticleId id) -> std::int64_t {
    const auto it = std::lower_bound(spheres.id.begin(), spheres.id.end(), id);
    if (it == spheres.id.end() || *it != id)
      throw SnapshotError(step_dir.string() + ": a bond refers to sphere " + std::to_string(id) +
                          ", which no rank file holds");
    return it - spheres.id.begin();
  };
  for (const BondRef& ref : refs) {
    const BondStore& src = bond_parts[ref.part];
    bonds.append(ref.a, ref.b, src.section[ref.k], src.state[ref.k], src.broken[ref.k] != 0, src.body[ref.k]);
    vertices.push_back(index_of(ref.a));
    vertices.push_back(index_of(ref.b));
  }
  std::sort(breaks.begin(), breaks.end(), [](const BreakEvent& x, const BreakEvent& y) {
    return std::tie(x.step, x.a, x.b) < std::tie(y.step, y.a, y.b);
  });
  bonds.breaks = breaks;
  sort_history(pairs);
  sort_history(wall_pairs);

  fs::create_directories(out_dir, ec);
  const fs::path tmp = fs::path(result.h5.string() + ".tmp");
  fs::remove(tmp, ec);
  try {
    h5::File f = h5::File::create(tmp);
    f.attribute("format", std::string("ballast-merged"));
    f.attribute("format_version", snapshot_format_version);
    f.attribute("step", files.step);
    f.attribute("time", head.time);
    f.attribute("cycle", head.cycle);
    f.attribute("ranks", std::int64_t{head.ranks});
    f.attribute("units", std::string("SI"));
    f.attribute("scenario_hash", head.scenario_hash);
    f.attribute("engine_version", head.engine_version);
    f.attribute("git_revision", head.git_revision);
    f.attribute("spheres", static_cast<std::int64_t>(spheres.n_owned));
    f.attribute("bonds", static_cast<std::int64_t>(bonds.size()));
    f.attribute("breaks", static_cast<std::int64_t>(bonds.breaks.size()));
    f.create_group("/scenario");
    f.write_strings("/scenario/text", scenario_text);
    f.write_strings("/scenario/overrides", overrides);
    layout::write_spheres(f, spheres, spheres.n_owned);
    std::vector<std::int64_t> vertex(spheres.n_owned);
    std::iota(vertex.begin(), vertex.end(), std::int64_t{0});
    f.write<std::int64_t>("/spheres/vertex", vertex);  // polyvertex connectivity for XDMF
    layout::write_bonds(f, bonds);
    f.write<std::int64_t>("/bonds/vertices", vertices, 2);  // merged sphere index of a and b
    layout::write_history(f, "/contacts/pairs", pairs);
    layout::write_history(f, "/contacts/walls", wall_pairs);
    layout::write_walls(f, walls);
    f.close();
  } catch (const h5::Error& e) {
    fs::remove(tmp, ec);
    throw SnapshotError(e.what());
  }
  fs::rename(tmp, result.h5, ec);
  if (ec) throw SnapshotError(result.h5.string() + ": cannot rename the merged file into place: " + ec.message());
  write_xdmf(result.h5, result.xdmf);
  result.spheres = static_cast<std::int64_t>(spheres.n_owned);
  result.bonds = static_cast<std::int64_t>(bonds.size());
  result.breaks = static_cast<std::int64_t>(bonds.breaks.size());
  return result;
}

MergeReport merge_run(const fs::path& run_dir, bool overwrite) {
  const fs::path snaps = run_dir / "snapshots";
  std::error_code ec;
  if (!fs::is_directory(snaps, ec))
    throw SnapshotError(snaps.string() + ": no snapshot directory (was output.snapshot_every set?)");
  std::vector<fs::path> steps;
  for (const auto& entry : fs::directory_iterator(snaps, ec))
    if (entry.is_directory()) steps.push_back(entry.path());
  if (steps.empty()) throw SnapshotError(snaps.string() + ": holds no snapshot steps");
  std::sort(steps.begin(), steps.end());
  MergeReport report;
  for (const auto& dir : steps) {
    try {
      report.merged.push_back(merge_step(dir, run_dir / "merged", overwrite));
    } catch (const SnapshotError& e) {
      report.problems.emplace_back(e.what());
    }
  }
  return report;
}

namespace {

/// One <DataItem> pointing into the HDF5 file.
std::string data_item(const std::string& h5_name, const std::string& path, const std::vector<std::uint64_t>& dims,
                      const char* number_type, int precision) {
  std::string d;
  for (const auto x : dims) {
    if (!d.empty()) d += ' ';
    d += std::to_string(x);
  }
  return "<DataItem Dimensions=\"" + d + "\" NumberType=\"" + number_type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + h5_name + ":" + path + "</DataItem>";
}

}  // namespace

namespace {

std::string xdmf_text(const fs::path& h5) {
  const h5::File f = h5::File::open(h5);
  const std::string name = h5.filename().string();  // relative: the pair moves together
  const auto n = f.shape("/spheres/id")[0];
  const auto nb = f.shape("/bonds/a")[0];
  const double time = f.double_attribute("time");
  auto item = [&](const std::string& path, const char* type, int precision) {
    return data_item(name, path, f.shape(path), type, precision);
  };
  auto attribute = [&](const char* label, const char* kind, const char* center, const std::string& path,
                       const char* type, int precision) {
    return std::string("      <Attribute Name=\"") + label + "\" AttributeType=\"" + kind + "\" Center=\"" + center +
           "\">\n        " + item(path, type, precision) + "\n      </Attribute>\n";
  };
  const std::string time_text = exact_number_text(time);
  const std::string geometry = "      <Geometry GeometryType=\"XYZ\">\n        " +
                               item("/spheres/position", "Float", 8) + "\n      </Geometry>\n";
  std::string x = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n  <Domain>\n";
  x += "    <Grid Name=\"spheres\" GridType=\"Uniform\">\n      <Time Value=\"" + time_text + "\"/>\n";
  x += "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + std::to_string(n) +
       "\" NodesPerElement=\"1\">\n        " + item("/spheres/vertex", "Int", 8) + "\n      </Topology>\n";
  x += geometry;
  x += attribute("radius", "Scalar", "Node", "/spheres/radius", "Float", 8);
  x += attribute("velocity", "Vector", "Node", "/spheres/velocity", "Float", 8);
  x += attribute("angular_velocity", "Vector", "Node", "/spheres/angular_velocity", "Float", 8);
  x += attribute("force", "Vector", "Node", "/spheres/force", "Float", 8);
  x += attribute("id", "Scalar", "Node", "/spheres/id", "Int", 8);
  x += attribute("body", "Scalar", "Node", "/spheres/body", "Int", 8);
  x += attribute("material", "Scalar", "Node", "/spheres/material", "Int", 4);
  x += "    </Grid>\n";
  x += "    <Grid Name=\"bonds\" GridType=\"Uniform\">\n      <Time Value=\"" + time_text + "\"/>\n";
  x += "      <Topology TopologyType=\"Polyline\" NumberOfElements=\"" + std::to_string(nb) +
       "\" NodesPerElement=\"2\">\n        " + item("/bonds/vertices", "Int", 8) + "\n      </Topology>\n";
  x += geometry;
  x += attribute("broken", "Scalar", "Cell", "/bonds/broken", "UChar", 1);
  x += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return x;
}

}  // namespace

void write_xdmf(const fs::path& h5, const fs::path& xmf) {
  std::string x;
  try {
    x = xdmf_text(h5);
  } catch (const h5::Error& e) {
    throw SnapshotError(e.what());
  }
  const fs::path tmp = fs::path(xmf.string() + ".tmp");
  {
    std::ofstream out(tmp);
    out << x;
    if (!out) throw SnapshotError(xmf.string() + ": cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, xmf, ec);
  if (ec) throw SnapshotError(xmf.string() + ": cannot rename into place: " + ec.message());
}

}  // namespace ballast::io
