#pragma once
// The datasets of a snapshot file, shared by the per-rank writer, the merger and the restart
// reader, so the three cannot disagree on names, shapes or column order. Internal to io/.

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/core/particles.hpp"
#include "engine/walls/wall.hpp"
#include "io/hdf5_file.hpp"

#include <array>
#include <string>
#include <vector>

namespace ballast::io::layout {

/// Columns of /bonds/section (the derived constants are recomputed on reading).
inline const std::vector<std::string> section_columns = {"radius",  "kn",   "ks",       "sigma_c",   "cohesion",
                                                         "tan_phi", "beta", "overlap0", "contact_kn"};
/// Section columns of snapshots written before incremental contacts (overlap0, contact_kn = 0).
inline constexpr std::size_t section_columns_v1 = 7;
/// Columns of /bonds/state.
inline const std::vector<std::string> state_columns = {"fn",   "fs_x", "fs_y", "fs_z", "mt",
                                                       "mb_x", "mb_y", "mb_z", "un",   "up"};
/// State columns of snapshots written before the non-linear bond laws (un, up = 0).
inline constexpr std::size_t state_columns_v1 = 8;
/// Columns of /walls/drive.
inline const std::vector<std::string> drive_columns = {
    "velocity_x", "velocity_y", "velocity_z", "direction_x", "direction_y", "direction_z", "amplitude",
    "frequency", "phase", "start_time", "target_force", "cyclic_amplitude", "cyclic_frequency", "gain",
    "max_speed"};
/// Names of WallDrive::Kind values, by value.
inline const std::vector<std::string> drive_kinds = {"fixed", "velocity", "sinusoid", "servo", "cycle_servo"};
/// Columns of /walls/cycle_servo: the drive's travel_amplitude, then CycleServoState::packed().
inline constexpr std::size_t cycle_servo_columns = 1 + CycleServoState::packed_size;
/// Its width before the servo's hold and travel fit (2026-12-13): still read while no cycle was
/// under way in it, so that monotonic runs of that day can be continued and branched.
inline constexpr std::size_t cycle_servo_columns_before_hold = 84;

/// Contact histories as flat arrays (keys and three shear components each).
struct HistoryTable {
  std::vector<std::int64_t> a, b;
  std::vector<std::uint32_t> feature;
  std::vector<double> values;  ///< 3 per entry
  [[nodiscard]] std::size_t size() const { return a.size(); }
};

/// The wall datasets: what a wall's motion state is at the snapshot.
struct WallTable {
  std::vector<std::string> name, kind;
  std::vector<double> displacement, velocity, force;  ///< 3 per wall
  std::vector<double> drive;                          ///< drive_columns per wall
  std::vector<double> cycle_servo;                    ///< cycle_servo_columns per wall
  std::vector<double> contact_stiffness;              ///< N/m, for servo gains on restart
  std::vector<double> placement;                      ///< 9 per wall: geometry offset, lo, hi
  std::vector<std::uint8_t> enabled;                  ///< 1 = in the contact search
  [[nodiscard]] std::size_t size() const { return name.size(); }
};

/// Writes the first `n` spheres' restart fields as /spheres/<field name>.
void write_spheres(const h5::File& f, const Particles& p, std::size_t n);
/// Reads /spheres/* into `p` (resized, all owned); fields without `use_restart` are zeroed.
void read_spheres(const h5::File& f, Particles& p, std::int64_t expected);

void write_bonds(const h5::File& f, const BondStore& bonds);
/// Reads /bonds/* and /breaks/* into `bonds` (cleared first).
void read_bonds(const h5::File& f, BondStore& bonds, std::int64_t expected_bonds, std::int64_t expected_breaks);
void write_breaks(const h5::File& f, const std::vector<BreakEvent>& events);

HistoryTable history_table(const ContactHistory& history);
void write_history(const h5::File& f, const std::string& group, const HistoryTable& t);
HistoryTable read_history(const h5::File& f, const std::string& group);

WallTable wall_table(const std::vector<Wall>& walls);
void write_walls(const h5::File& f, const WallTable& t);
WallTable read_walls(const h5::File& f);

}  // namespace ballast::io::layout
