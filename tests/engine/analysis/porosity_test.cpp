// Porosity in measurement spheres: the sphere-sphere intersection volume against the two-cap
// closed form, and measured porosities of a single sphere and of a cubic lattice (1 - pi/6).
#include "engine/analysis/porosity.hpp"

#include "engine/generate/packing.hpp"
#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

// Sum of the two spherical caps cut off by the radical plane (heights from the plane position).
double two_caps(double R, double r, double d) {
  const double x = (d * d + R * R - r * r) / (2.0 * d);  // plane distance from R's centre
  const double h1 = R - x, h2 = r - (d - x);
  const auto cap = [](double rad, double h) { return pi * h * h * (3.0 * rad - h) / 3.0; };
  return cap(R, h1) + cap(r, h2);
}

TEST(Porosity, LensVolumeMatchesTwoCaps) {
  // Equal unit spheres one radius apart: pi (4R + d)(2R - d)^2 / 12 = 5 pi / 12.
  EXPECT_NEAR(sphere_intersection_volume(1.0, 1.0, 1.0), 5.0 * pi / 12.0, 1e-14);
  for (double d : {1.21, 1.5, 2.2, 2.79})
    EXPECT_NEAR(sphere_intersection_volume(2.0, 0.8, d), two_caps(2.0, 0.8, d), 1e-12) << d;
  EXPECT_NEAR(sphere_intersection_volume(0.8, 2.0, 1.5), two_caps(2.0, 0.8, 1.5), 1e-12);  // symmetric
}

TEST(Porosity, LensVolumeLimits) {
  EXPECT_EQ(sphere_intersection_volume(2.0, 0.5, 2.5), 0.0);   // touching
  EXPECT_EQ(sphere_intersection_volume(2.0, 0.5, 3.0), 0.0);   // apart
  EXPECT_NEAR(sphere_intersection_volume(2.0, 0.5, 1.0), 4.0 / 3.0 * pi * 0.125, 1e-15);  // inside
  // Continuous where the small sphere touches the inside of the large one.
  EXPECT_NEAR(sphere_intersection_volume(2.0, 0.5, 1.5 + 1e-9), 4.0 / 3.0 * pi * 0.125, 1e-8);
  // Half in: a small sphere centred on the surface of a large one has about half its volume inside.
  const double half = sphere_intersection_volume(100.0, 1.0, 100.0);
  EXPECT_NEAR(half / (4.0 / 3.0 * pi), 0.5, 0.01);
}

void add_spheres(System& sys, const std::vector<SphereSeed>& seeds) {
  sys.laws.add_material("rock", 2500.0);
  ParticleId id = 1;
  for (const auto& s : seeds) sys.particles.add(id++, s.x, s.radius, sphere_mass(2500.0, s.radius), 0, -1);
}

TEST(Porosity, OneSphereInside) {
  System sys;
  add_spheres(sys, {{Vec3(0.1, 0.0, 0.0), 0.2}});
  const auto p = measure_porosity(sys, {{Vec3::Zero(), 1.0}, {Vec3(5.0, 0, 0), 1.0}});
  EXPECT_NEAR(p[0], 1.0 - 0.008, 1e-14);
  EXPECT_NEAR(p[1], 1.0, 0.0);
  // A sphere of a cluster with union mass counts its solid fraction (here a half) of its volume.
  sys.particles.mass[0] *= 0.5;
  EXPECT_NEAR(measure_porosity(sys, {{Vec3::Zero(), 1.0}})[0], 1.0 - 0.004, 1e-14);
}

TEST(Porosity, CubicLatticeHasOneMinusPiOverSix) {
  System sys;
  const double a = 0.01;
  add_spheres(sys, cubic_lattice(Vec3::Zero(), Vec3(0.4, 0.4, 0.4), a, 2.0 * a));
  // Spheres of 10 to 15 lattice radii, off the lattice's symmetry points: exact partial volumes
  // leave only the lattice-sum fluctuation, well below a percent.
  const std::vector<MeasureSphere> m{{Vec3(0.2, 0.2, 0.2), 0.1},
                                     {Vec3(0.2031, 0.1977, 0.2113), 0.15},
                                     {Vec3(0.18, 0.21, 0.19), 0.123}};
  for (double p : measure_porosity(sys, m)) EXPECT_NEAR(p, 1.0 - pi / 6.0, 0.004);
}

}  // namespace
}  // namespace ballast
