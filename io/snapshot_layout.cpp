#include "io/snapshot_layout.hpp"

#include <algorithm>
#include <type_traits>

namespace ballast::io::layout {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as n x 3 doubles");

std::span<const double> flat(const std::vector<Vec3>& v, std::size_t n) {
  return {v.empty() ? nullptr : v.data()->data(), 3 * n};
}

std::vector<Vec3> to_vec3(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
  return out;
}

void put3(std::vector<double>& out, const Vec3& v) { out.insert(out.end(), {v.x(), v.y(), v.z()}); }

}  // namespace

void write_spheres(const h5::File& f, const Particles& p, std::size_t n) {
  f.create_group("/spheres");
  // for_each_field only reads here; it is non-const because the same visitor also resizes.
  auto& fields = const_cast<Particles&>(p);
  fields.for_each_field([&](const FieldInfo& info, auto& vec) {
    if ((info.uses & use_restart) == 0) return;
    using T = typename std::decay_t<decltype(vec)>::value_type;
    const std::string name = "/spheres/" + std::string(info.name);
    if constexpr (std::is_same_v<T, Vec3>) f.write<double>(name, flat(vec, n), 3);
    else f.write<T>(name, std::span<const T>(vec.data(), n));
  });
}

void read_spheres(const h5::File& f, Particles& p, std::int64_t expected) {
  p.n_ghost = 0;
  p.n_owned = 0;
  p.resize(0);
  p.resize(static_cast<std::size_t>(expected));
  p.n_owned = static_cast<std::size_t>(expected);
  p.for_each_field([&](const FieldInfo& info, auto& vec) {
    using T = typename std::decay_t<decltype(vec)>::value_type;
    if ((info.uses & use_restart) == 0) {
      if constexpr (std::is_same_v<T, Vec3>) std::fill(vec.begin(), vec.end(), Vec3::Zero().eval());
      else std::fill(vec.begin(), vec.end(), T{});
      return;
    }
    const std::string name = "/spheres/" + std::string(info.name);
    if constexpr (std::is_same_v<T, Vec3>) vec = to_vec3(f.read<double>(name, 3, expected));
    else vec = f.read<T>(name, 0, expected);
  });
}

void write_bonds(const h5::File& f, const BondStore& bonds) {
  f.create_group("/bonds");
  const std::size_t n = bonds.size();
  f.write<std::int64_t>("/bonds/a", bonds.a);
  f.write<std::int64_t>("/bonds/b", bonds.b);
  std::vector<double> section, state;
  section.reserve(n * section_columns.size());
  state.reserve(n * state_columns.size());
  for (std::size_t k = 0; k < n; ++k) {
    const BondSection& s = bonds.section[k];
    section.insert(section.end(), {s.radius, s.kn, s.ks, s.sigma_c, s.cohesion, s.tan_phi, s.beta, s.overlap0,
                                   s.contact_kn});
    const BondState& st = bonds.state[k];
    state.push_back(st.fn);
    put3(state, st.fs);
    state.push_back(st.mt);
    put3(state, st.mb);
    state.insert(state.end(), {st.un, st.up});
  }
  f.write<double>("/bonds/section", section, section_columns.size());
  f.write_strings("/bonds/section_columns", section_columns);
  f.write<double>("/bonds/state", state, state_columns.size());
  f.write_strings("/bonds/state_columns", state_columns);
  f.write<std::uint8_t>("/bonds/broken", bonds.broken);
  f.write<std::int64_t>("/bonds/body", bonds.body);
  write_breaks(f, bonds.breaks);
}

void write_breaks(const h5::File& f, const std::vector<BreakEvent>& events) {
  f.create_group("/breaks");
  const std::size_t n = events.size();
  std::vector<double> time(n), sigma(n), tau(n), radius(n), load(n), position;
  std::vector<std::int64_t> step(n), a(n), b(n), body(n);
  std::vector<std::uint8_t> mode(n);
  position.reserve(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const BreakEvent& e = events[k];
    time[k] = e.time;
    step[k] = e.step;
    put3(position, e.position);
    mode[k] = static_cast<std::uint8_t>(e.mode);
    sigma[k] = e.sigma;
    tau[k] = e.tau;
    radius[k] = e.radius;
    a[k] = e.a;
    b[k] = e.b;
    body[k] = e.body;
    load[k] = e.body_load;
  }
  f.write<double>("/breaks/time", time);
  f.write<std::int64_t>("/breaks/step", step);
  f.write<double>("/breaks/position", position, 3);
  f.write<std::uint8_t>("/breaks/mode", mode);  // 1 tension, 2 shear
  f.write<double>("/breaks/sigma", sigma);
  f.write<double>("/breaks/tau", tau);
  f.write<double>("/breaks/radius", radius);
  f.write<std::int64_t>("/breaks/a", a);
  f.write<std::int64_t>("/breaks/b", b);
  f.write<std::int64_t>("/breaks/body", body);
  f.write<double>("/breaks/body_load", load);
}

void read_bonds(const h5::File& f, BondStore& bonds, std::int64_t expected_bonds, std::int64_t expected_breaks) {
  bonds.clear();
  const std::int64_t n = expected_bonds;
  const auto a = f.read<std::int64_t>("/bonds/a", 0, n);
  const auto b = f.read<std::int64_t>("/bonds/b", 0, n);
  const auto shape = f.shape("/bonds/section");
  const std::size_t ns = shape.size() == 2 && shape[1] == section_columns_v1 ? section_columns_v1 : section_columns.size();
  const auto section = f.read<double>("/bonds/section", ns, n);
  const auto state_shape = f.shape("/bonds/state");
  const std::size_t nt =
      state_shape.size() == 2 && state_shape[1] == state_columns_v1 ? state_columns_v1 : state_columns.size();
  const auto state = f.read<double>("/bonds/state", nt, n);
  const auto broken = f.read<std::uint8_t>("/bonds/broken", 0, n);
  const auto body = f.read<std::int64_t>("/bonds/body", 0, n);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double* s = &section[k * ns];
    const double* t = &state[k * nt];
    BondState st;
    st.fn = t[0];
    st.fs = Vec3(t[1], t[2], t[3]);
    st.mt = t[4];
    st.mb = Vec3(t[5], t[6], t[7]);
    if (nt > state_columns_v1) {
      st.un = t[8];
      st.up = t[9];
    }
    BondSection sec = BondSection::make(s[0], s[1], s[2], s[3], s[4], s[5], s[6]);
    if (ns > section_columns_v1) {
      sec.overlap0 = s[7];
      sec.contact_kn = s[8];
    }
    bonds.append(a[k], b[k], sec, st, broken[k] != 0, body[k]);
  }
  const std::int64_t m = expected_breaks;
  const auto time = f.read<double>("/breaks/time", 0, m);
  const auto step = f.read<std::int64_t>("/breaks/step", 0, m);
  const auto position = f.read<double>("/breaks/position", 3, m);
  const auto mode = f.read<std::uint8_t>("/breaks/mode", 0, m);
  const auto sigma = f.read<double>("/breaks/sigma", 0, m);
  const auto tau = f.read<double>("/breaks/tau", 0, m);
  const auto radius = f.read<double>("/breaks/radius", 0, m);
  const auto ea = f.read<std::int64_t>("/breaks/a", 0, m);
  const auto eb = f.read<std::int64_t>("/breaks/b", 0, m);
  const auto ebody = f.read<std::int64_t>("/breaks/body", 0, m);
  // Snapshots written before the body load was recorded lack it: those breaks read 0.
  const auto eload = f.exists("/breaks/body_load") ? f.read<double>("/breaks/body_load", 0, m) : std::vector<double>(ebody.size(), 0.0);
  bonds.breaks.resize(time.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    BreakEvent& e = bonds.breaks[k];
    e.time = time[k];
    e.step = step[k];
    e.position = Vec3(position[3 * k], position[3 * k + 1], position[3 * k + 2]);
    if (mode[k] > 2) throw f.error("/breaks/mode holds an unknown failure mode " + std::to_string(mode[k]));
    e.mode = static_cast<BondFailure>(mode[k]);
    e.sigma = sigma[k];
    e.tau = tau[k];
    e.radius = radius[k];
    e.a = ea[k];
    e.b = eb[k];
    e.body = ebody[k];
    e.body_load = eload[k];
  }
}

HistoryTable history_table(const ContactHistory& history) {
  HistoryTable t;
  history.for_each([&](const ContactKey& key, std::span<const double> v) {
    t.a.push_back(key.a);
    t.b.push_back(key.b);
    t.feature.push_back(key.feature);
    for (int c = 0; c < 3; ++c) t.values.push_back(c < static_cast<int>(v.size()) ? v[static_cast<std::size_t>(c)] : 0.0);
  });
  return t;
}

void write_history(const h5::File& f, const std::string& group, const HistoryTable& t) {
  f.create_group(group);
  f.write<std::int64_t>(group + "/a", t.a);
  f.write<std::int64_t>(group + "/b", t.b);
  f.write<std::uint32_t>(group + "/feature", t.feature);
  f.write<double>(group + "/shear", t.values, 3);
}

HistoryTable read_history(const h5::File& f, const std::string& group) {
  HistoryTable t;
  t.a = f.read<std::int64_t>(group + "/a");
  const auto n = static_cast<std::int64_t>(t.a.size());
  t.b = f.read<std::int64_t>(group + "/b", 0, n);
  t.feature = f.read<std::uint32_t>(group + "/feature", 0, n);
  t.values = f.read<double>(group + "/shear", 3, n);
  return t;
}

WallTable wall_table(const std::vector<Wall>& walls) {
  WallTable t;
  for (const Wall& w : walls) {
    t.name.push_back(w.name());
    const WallDrive& d = w.drive();
    t.kind.push_back(drive_kinds[static_cast<std::size_t>(d.kind)]);
    put3(t.displacement, w.displacement());
    put3(t.velocity, w.velocity());
    put3(t.force, w.force);
    t.contact_stiffness.push_back(w.contact_stiffness);
    t.enabled.push_back(w.enabled() ? 1 : 0);
    put3(t.placement, w.geometry().offset());
    put3(t.placement, w.geometry().lo());
    put3(t.placement, w.geometry().hi());
    put3(t.drive, d.velocity);
    put3(t.drive, d.direction);
    t.drive.insert(t.drive.end(), {d.amplitude, d.frequency, d.phase, d.start_time, d.target_force,
                                   d.cyclic_amplitude, d.cyclic_frequency, d.gain, d.max_speed});
    t.cycle_servo.push_back(d.travel_amplitude);
    const std::vector<double> state = w.cycle_servo().packed();
    t.cycle_servo.insert(t.cycle_servo.end(), state.begin(), state.end());
  }
  return t;
}

void write_walls(const h5::File& f, const WallTable& t) {
  f.create_group("/walls");
  f.write_strings("/walls/name", t.name);
  f.write_strings("/walls/drive_kind", t.kind);
  f.write<double>("/walls/displacement", t.displacement, 3);
  f.write<double>("/walls/velocity", t.velocity, 3);
  f.write<double>("/walls/force", t.force, 3);
  f.write<double>("/walls/contact_stiffness", t.contact_stiffness);
  f.write<std::uint8_t>("/walls/enabled", t.enabled);
  f.write<double>("/walls/placement", t.placement, 9);  // offset, lo, hi of the geometry (restart)
  f.write<double>("/walls/drive", t.drive, drive_columns.size());
  f.write_strings("/walls/drive_columns", drive_columns);
  f.write<double>("/walls/cycle_servo", t.cycle_servo, cycle_servo_columns);
}

WallTable read_walls(const h5::File& f) {
  WallTable t;
  t.name = f.read_strings("/walls/name");
  const auto n = static_cast<std::int64_t>(t.name.size());
  t.kind = f.read_strings("/walls/drive_kind");
  if (static_cast<std::int64_t>(t.kind.size()) != n) throw f.error("/walls/drive_kind does not match /walls/name");
  for (const auto& k : t.kind)
    if (std::find(drive_kinds.begin(), drive_kinds.end(), k) == drive_kinds.end())
      throw f.error("/walls/drive_kind holds an unknown drive '" + k + "'");
  t.displacement = f.read<double>("/walls/displacement", 3, n);
  t.velocity = f.read<double>("/walls/velocity", 3, n);
  t.force = f.read<double>("/walls/force", 3, n);
  t.contact_stiffness = f.read<double>("/walls/contact_stiffness", 0, n);
  // Snapshots written before walls could be switched off hold every wall enabled.
  t.enabled = f.exists("/walls/enabled") ? f.read<std::uint8_t>("/walls/enabled", 0, n)
                                         : std::vector<std::uint8_t>(static_cast<std::size_t>(n), 1);
  t.placement = f.read<double>("/walls/placement", 9, n);
  t.drive = f.read<double>("/walls/drive", drive_columns.size(), n);
  // Snapshots from before the cycle servo have no such dataset (no wall had one); those from
  // before its hold have the older width, read only while no cycle was under way.
  const bool stored = f.exists("/walls/cycle_servo");
  const std::vector<std::uint64_t> shape = stored ? f.shape("/walls/cycle_servo") : std::vector<std::uint64_t>{};
  const bool older = shape.size() == 2 && shape[1] == cycle_servo_columns_before_hold;
  if (stored && !older) {
    t.cycle_servo = f.read<double>("/walls/cycle_servo", cycle_servo_columns, n);
    return t;
  }
  std::vector<double> travel_amplitude(static_cast<std::size_t>(n), 0.0);
  if (older) {
    const auto old = f.read<double>("/walls/cycle_servo", cycle_servo_columns_before_hold, n);
    for (std::int64_t k = 0; k < n; ++k) {
      const double* row = &old[static_cast<std::size_t>(k) * cycle_servo_columns_before_hold];
      if (row[1] >= 0.0)
        throw f.error("/walls/cycle_servo: wall '" + t.name[static_cast<std::size_t>(k)] +
                      "' was inside cycle " + std::to_string(static_cast<std::int64_t>(row[1])) +
                      " of a cycle servo of the older format (84 columns, before its hold and travel fit); "
                      "expected a snapshot taken before the cycle servo started");
      travel_amplitude[static_cast<std::size_t>(k)] = row[0];
    }
  }
  const std::vector<double> fresh = CycleServoState{}.packed();
  for (std::int64_t k = 0; k < n; ++k) {
    t.cycle_servo.push_back(travel_amplitude[static_cast<std::size_t>(k)]);
    t.cycle_servo.insert(t.cycle_servo.end(), fresh.begin(), fresh.end());
  }
  return t;
}

}  // namespace ballast::io::layout
