#pragma once
// Reader of LAMMPS data files written for `atom_style sphere` (e.g. by `write_data`), so that
// ballast can start from exactly the state a LAMMPS or LIGGGHTS benchmark starts from.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/types.hpp"

namespace ballast::io {

/// One line of `Atoms # sphere` plus its `Velocities` line, in the file's own (LJ or SI) units.
struct LammpsAtom {
  std::int64_t id = 0;
  int type = 0;
  double diameter = 0.0;
  double density = 0.0;
  Vec3 x = Vec3::Zero();  ///< unwrapped position: the file's x plus the image flags times the box
  Vec3 v = Vec3::Zero();  ///< translational velocity (zero without a `Velocities` section)
  Vec3 w = Vec3::Zero();  ///< angular velocity (zero without a `Velocities` section)
  std::array<int, 3> image{0, 0, 0};  ///< image flags ix iy iz as read (0 when the file has none)
};

/// The content of a LAMMPS sphere data file: header counts, box and atoms in file order.
struct LammpsData {
  std::int64_t atom_count = 0;  ///< `N atoms` from the header (equals atoms.size())
  int atom_types = 0;           ///< `N atom types` from the header
  Vec3 lo = Vec3::Zero();       ///< xlo ylo zlo
  Vec3 hi = Vec3::Zero();       ///< xhi yhi zhi
  std::vector<LammpsAtom> atoms;
  bool has_velocities = false;  ///< true when a `Velocities` section gave every atom a velocity
};

/// Reads a LAMMPS data file of atom_style sphere.
///
/// Header: `atoms`, `atom types`, `xlo xhi`, `ylo yhi`, `zlo zhi` and `xy xz yz` are read; other
/// header lines (`bonds`, `ellipsoids`, `extra ... per atom`, ...) and anything after `#` are
/// skipped. Sections: `Atoms # sphere` with columns `id type diameter density x y z [ix iy iz]`
/// (a bare `Atoms` is taken as sphere, any other style hint is an error) and `Velocities` with
/// `id vx vy vz wx wy wz`; other standard sections (Masses, Bonds, ... Coeffs) are skipped.
///
/// Positions are unwrapped by the image flags, as LAMMPS' `Domain::unmap` does:
/// x + ix*Lx + iy*xy + iz*xz, y + iy*Ly + iz*yz, z + iz*Lz (the tilt factors are zero for an
/// orthogonal box, so simply x + ix*Lx). The flags themselves are kept in `image`.
///
/// Throws InputError (file, section or header keyword as key, 1-based line and column) for a
/// missing file, an unknown section, an atom style other than sphere, a wrong column count, a
/// non-numeric or non-finite value, an atom type out of range, a negative diameter or a
/// non-positive density, a count different from the header, a duplicate id, a velocity for an
/// unknown id, and a `Velocities` section that does not cover every atom.
LammpsData read_lammps_data(const std::string& path);

}  // namespace ballast::io
