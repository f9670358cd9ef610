#pragma once
// Specimen generation as PFC's material genesis: distribute spheres inside a region at an initial
// porosity with overlaps, cycle to equilibrium by the solve ratio, trim to the surface (delete the
// spheres whose centre lies outside), then bond (System::install_bonds).

#include "engine/generate/packing.hpp"
#include "engine/generate/specimen_region.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace ballast {

class System;

/// Sphere sizes of a specimen: uniform in radius on [radius_min, radius_max] (equal spheres when
/// they coincide) unless a grading curve is given.
struct SpecimenSizes {
  double radius_min = 0.0, radius_max = 0.0;  ///< m
  std::vector<GradingPoint> grading;          ///< by mass, linear between sieve points
};

/// Radii whose summed sphere volume first reaches (1 - porosity) * region volume, largest first.
std::vector<double> specimen_radii(const SpecimenRegion& region, const SpecimenSizes& sizes, double porosity,
                                   std::mt19937_64& rng);

/// PFC's `ball distribute`: spheres of specimen_radii() placed at once at random with their centres
/// inside the region (and at least r inside its bounding box), overlaps allowed.
std::vector<SphereSeed> distribute_in_region(const SpecimenRegion& region, const SpecimenSizes& sizes,
                                             double porosity, std::mt19937_64& rng);

/// Porosity as PFC reports it: 1 - (summed sphere volume of the spheres, overlaps counted twice)
/// / region volume, over all ranks.
double specimen_porosity(const System& system, const SpecimenRegion& region);

/// Outcome of relax_to_equilibrium().
struct RelaxResult {
  std::int64_t steps = 0;
  double solve_ratio = 0.0;  ///< last measured
  bool converged = false;
};

/// Cycles the system until its solve ratio (System::solve_ratio) is at most `ratio`, measured
/// every `check_every` steps, or `max_steps` have run.
RelaxResult relax_to_equilibrium(System& system, double ratio, std::int64_t max_steps,
                                 std::int64_t check_every = 10);

/// Deletes the spheres whose centre lies outside the region; returns how many (over all ranks).
std::int64_t trim_to_region(System& system, const SpecimenRegion& region);

}  // namespace ballast
