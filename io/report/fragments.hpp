#pragma once
// Fragments of broken stones and the particle size distribution by the seed's sieves (002
// Table 8). A fragment is a set of spheres of one body joined by intact bonds; its size is the
// intermediate principal extent of its spheres' union, the `sieve` size measure the cluster
// generator draws the grading in (engine/generate/cluster_template.hpp, describe()).

#include "engine/core/particles.hpp"
#include "engine/bond/bond_store.hpp"

#include <cstdint>
#include <vector>

namespace ballast::io::report {

/// One fragment.
struct Fragment {
  BodyId body = -1;
  std::int64_t spheres = 0;
  double mass = 0.0;  ///< kg (sum of its spheres' gravitational masses)
  double size = 0.0;  ///< intermediate principal extent, m (a single sphere: its diameter)
};

/// Fragments of the first `spheres.n_owned` spheres (sorted by ID) with body >= 0 and
/// `include[material]` true: union-find over the intact bonds joining two spheres of one body.
/// Ordered by body, then by their smallest sphere ID.
std::vector<Fragment> find_fragments(const Particles& spheres, const BondStore& bonds, const std::vector<bool>& include);

/// Percent passing by mass at each sieve (sizes below the aperture pass), 0 without mass.
/// `size` and `mass` are parallel.
std::vector<double> percent_passing(const std::vector<double>& size, const std::vector<double>& mass,
                                    const std::vector<double>& sieves);

}  // namespace ballast::io::report
