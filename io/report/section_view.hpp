#pragma once
// A vertical section through the chamber beneath the sleeper (002: displacement vectors and
// contact force chains): the spheres whose centre lies in the slab |y - y_c| <= half_width.

#include "io/report/snapshot_frame.hpp"

#include <array>
#include <functional>
#include <vector>

namespace ballast::io::report {

/// Displacements of the slab's spheres between two snapshots (selected at the first).
struct SectionDisplacement {
  std::vector<ParticleId> id;
  std::vector<Vec3> from;          ///< position in the first snapshot, m
  std::vector<Vec3> displacement;  ///< last minus first, m
};

SectionDisplacement section_displacement(const SnapshotFrame& first, const SnapshotFrame& last, double y_centre,
                                         double half_width);

/// Contact normal forces between spheres of the slab: lines between touching sphere centres.
struct ForceChains {
  std::vector<Vec3> points;                  ///< sphere centres, m
  std::vector<std::array<int, 2>> lines;     ///< indices into points
  std::vector<double> normal_force;          ///< per line, N (compression positive)
};

/// Normal stiffness of the contact between spheres i and j of the frame (N/m), or a value <= 0
/// where the two do not interact (no contact law, or one body with same_body off).
using PairStiffness = std::function<double(std::size_t i, std::size_t j)>;

/// Fn = kn (overlap - overlap0) for every contact-history pair in the slab with a positive
/// elastic overlap; overlap0 is the installation overlap of a bonded pair with an incremental
/// contact (BondSection::overlap0), else 0. The dashpot part is not included.
ForceChains force_chains(const SnapshotFrame& frame, double y_centre, double half_width, const PairStiffness& kn);

}  // namespace ballast::io::report
