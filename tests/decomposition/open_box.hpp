#pragma once
// The scenario several MPI tests share: random rock spheres in an open-topped box of plane walls,
// linear contacts, gravity. Each test picks its box, sizes, stiffness and damping.

#include "engine/scenario/spec.hpp"

#include <string>

namespace ballast::testing {

/// What varies between the tests that use an open box.
struct OpenBox {
  std::uint64_t seed = 1;
  Vec3 hi = Vec3::Ones();  ///< the box is [0, hi]
  double r_min = 0.0, r_max = 0.0;
  std::int64_t count = 0;
  bool overlapping = false;
  double kn = 0.0, ks = 0.0;
  double damping_normal = 0.0;
  double gravity = 9.81;  ///< m/s^2, downwards
};

inline spec::Wall plane_wall(const std::string& name, const Vec3& point, const Vec3& normal) {
  spec::Wall w;
  w.name = name;
  w.material = "steel";
  w.geometry = spec::PlaneGeometry{point, normal};
  return w;
}

/// The scenario of `box` (no stages: each test runs the System itself).
inline spec::Scenario open_box_scenario(const OpenBox& box) {
  spec::Scenario sc;
  sc.seed = box.seed;
  sc.materials = {spec::Material{"rock", 2600.0}, spec::Material{"steel", 0.0}};
  spec::Contact c;
  c.material_a = c.material_b = "rock";
  c.kn = box.kn;
  c.ks = box.ks;
  c.friction = 0.5;
  c.damping_normal = box.damping_normal;
  spec::Contact cw = c;
  cw.material_b = "steel";
  sc.contacts = {c, cw};
  const Vec3 lo = Vec3::Zero();
  const Vec3& hi = box.hi;
  spec::RandomSource rs;
  rs.lo = lo;
  rs.hi = hi;
  rs.radius_min = box.r_min;
  rs.radius_max = box.r_max;
  rs.count = box.count;
  rs.allow_overlap = box.overlapping;
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = rs;
  sc.particles = {src};
  sc.walls = {plane_wall("floor", lo, Vec3::UnitZ()), plane_wall("x0", lo, Vec3::UnitX()),
              plane_wall("x1", hi, -Vec3::UnitX()), plane_wall("y0", lo, Vec3::UnitY()),
              plane_wall("y1", hi, -Vec3::UnitY())};
  sc.domain_lo = lo;
  sc.domain_hi = hi;
  sc.gravity = Vec3(0.0, 0.0, -box.gravity);
  return sc;
}

}  // namespace ballast::testing
