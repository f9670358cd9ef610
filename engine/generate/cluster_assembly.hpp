#pragma once
// Assemblies of breakable ballast clusters (002: 960 clusters of four templates in equal shares,
// sizes from the grading curve, generated at a target porosity): templates drawn in fixed shares,
// sizes from a grading by mass, random orientations, placed without overlap between clusters by
// random sequential addition. Seeded and deterministic.

#include "engine/generate/cluster_template.hpp"
#include "engine/generate/packing.hpp"

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

namespace ballast {

/// What the grading's sieve sizes measure on a cluster.
enum class ClusterSizeMeasure {
  enclosing,  ///< diameter of the smallest enclosing sphere (the `cluster` source's size)
  volume,     ///< diameter of the sphere of equal (union) volume
  sieve,      ///< intermediate principal extent I: the square aperture the stone just passes
};

/// How to build an assembly. Sizes follow `grading` (by mass) in the chosen measure.
struct ClusterAssemblyRequest {
  std::vector<ClusterTemplate> templates;
  std::vector<double> shares;  ///< by number, one per template; empty = equal shares
  std::vector<GradingPoint> grading;
  ClusterSizeMeasure measure = ClusterSizeMeasure::sieve;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  std::optional<double> porosity;     ///< target 1 - (union volume of clusters) / box volume
  std::optional<std::int64_t> count;  ///< or this many clusters
  std::int64_t max_attempts = 100000;  ///< placement tries per cluster
  /// Spheres already in place that no cluster sphere may overlap (a stage adding clusters to a
  /// running model); not owned, must outlive the call.
  std::span<const SphereSeed> obstacles;
};

/// One placed cluster.
struct PlacedCluster {
  int template_index = 0;
  double size = 0.0;        ///< enclosing-sphere diameter, m
  double graded_size = 0.0;  ///< the size in the request's measure (drawn from the grading), m
  double volume = 0.0;      ///< union volume of its spheres, m^3
  /// Union volume / summed sphere volume of its template (< 1: its spheres overlap). Giving each
  /// sphere this fraction of its own mass makes the cluster weigh density x union volume.
  double fill = 1.0;
  Vec3 centre = Vec3::Zero();  ///< centre of the enclosing sphere
  /// Rotation from the template frame (a matrix, not a quaternion: a vector of 32-byte aligned
  /// Eigen quaternions is not safe across translation units built with AVX).
  Mat3 rotation = Mat3::Identity();
  std::size_t first_sphere = 0;  ///< its spheres are [first_sphere, first_sphere + sphere_count)
  std::size_t sphere_count = 0;
};

/// The generated clusters and all their spheres, cluster by cluster.
struct ClusterAssembly {
  std::vector<PlacedCluster> clusters;
  std::vector<SphereSeed> spheres;
};

/// Measure of a template per unit enclosing diameter (1 for `enclosing`).
double size_measure_per_enclosing(const ClusterTemplate& t, ClusterSizeMeasure measure);

/// Union volume of a template per cubed unit enclosing diameter.
double unit_volume(const ClusterTemplate& t);

/// Union volume of a template over the sum of its sphere volumes (1 without overlaps).
double fill_fraction(const ClusterTemplate& t);

/// Builds an assembly. Template counts are the shares rounded by largest remainder, in a seeded
/// shuffled order; graded sizes are drawn from the grading (number density weighted so the set
/// matches it by mass within each template); clusters are placed largest first, each at a random
/// centre and uniformly random orientation with every sphere inside the box and none overlapping
/// a sphere of another cluster or an obstacle. Throws std::runtime_error if a cluster cannot be placed.
ClusterAssembly generate_cluster_assembly(const ClusterAssemblyRequest& request, std::mt19937_64& rng);

/// Percent passing by mass of the assembly's graded sizes at each sieve size (for checks).
std::vector<double> percent_passing(const ClusterAssembly& assembly, const std::vector<double>& sieves);

}  // namespace ballast
