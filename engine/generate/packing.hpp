#pragma once
// Sphere generators: lattices and random packings by size distribution. They return sphere
// lists; the scenario builder (or a specimen generator) adds them to a System.

#include "engine/core/types.hpp"

#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace ballast {

/// A generated sphere: centre and radius.
struct SphereSeed {
  Vec3 x = Vec3::Zero();
  double radius = 0.0;
};

/// One point of a grading curve: sieve size (diameter, m) and percent passing by mass.
struct GradingPoint {
  double size = 0.0;
  double percent_passing = 0.0;
};

/// Simple cubic lattice of spheres of radius r at centre spacing `spacing` inside [lo, hi].
std::vector<SphereSeed> cubic_lattice(const Vec3& lo, const Vec3& hi, double r, double spacing);
/// Hexagonal close-packed layers (ABAB) of spheres of radius r, centre spacing `spacing`.
std::vector<SphereSeed> hexagonal_lattice(const Vec3& lo, const Vec3& hi, double r, double spacing);

/// Draws sphere diameters whose mass distribution follows the grading curve (linear in size
/// between sieve points), until their solid volume reaches `solid_volume`. Sorted large first.
std::vector<double> sample_grading(const std::vector<GradingPoint>& grading, double solid_volume,
                                   std::mt19937_64& rng);

/// Places spheres of the given radii at random in [lo, hi] (centres kept r inside the box).
/// Without overlap: random sequential addition, up to `max_attempts` tries per sphere; throws
/// std::runtime_error naming how many were placed if it jams. With overlap allowed: every sphere
/// is placed at once (PFC's distribute), to be relaxed by cycling. `obstacles` are spheres already
/// in place (a stage adding spheres to a running model): without overlap, no new sphere overlaps
/// one of them either; with overlap allowed they are ignored.
std::vector<SphereSeed> random_packing(const Vec3& lo, const Vec3& hi, const std::vector<double>& radii,
                                       bool allow_overlap, std::int64_t max_attempts,
                                       std::mt19937_64& rng, std::span<const SphereSeed> obstacles = {});

/// The obstacles that can touch a sphere lying inside [lo, hi]: those that reach into the box.
std::vector<SphereSeed> obstacles_in_box(std::span<const SphereSeed> obstacles, const Vec3& lo, const Vec3& hi);

}  // namespace ballast
