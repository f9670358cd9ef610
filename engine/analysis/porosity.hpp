#pragma once
// Porosity in measurement spheres, as PFC's `measure` does it (002 used six 300 mm spheres):
// porosity = 1 - (solid volume inside the sphere) / (sphere volume), where the solid volume is the
// sum over spheres of their exact intersection with the measurement sphere. Each sphere counts
// with its solid fraction mass / (density x sphere volume): 1 for a plain sphere (PFC's rule),
// the template's union / summed volume for a cluster built with union mass, so a cluster whose
// spheres overlap adds its own volume once, not the sum of its spheres.

#include "engine/core/types.hpp"

#include <vector>

namespace ballast {

class System;

/// A measurement sphere.
struct MeasureSphere {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  ///< m
};

/// Volume of the intersection of spheres of radii R and r whose centres are d apart, m^3 (a
/// lens; the smaller sphere if it lies inside the larger, 0 if they are apart).
double sphere_intersection_volume(double R, double r, double d);

/// Solid volume inside `m` from this rank's owned spheres (no reduction), m^3.
double local_solid_volume(const System& system, const MeasureSphere& m);

/// Porosity in each measurement sphere, reduced over ranks (collective).
std::vector<double> measure_porosity(const System& system, const std::vector<MeasureSphere>& spheres);

}  // namespace ballast
