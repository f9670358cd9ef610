// Specimen generation: regions (box, cylinder, closed mesh), radii to a porosity, distribution
// inside a region with overlaps, relaxation to a solve ratio and trimming to the surface.

#include "engine/generate/specimen.hpp"
#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

// The 12 triangles of the cube [0, a]^3.
std::vector<std::array<Vec3, 3>> cube_mesh(double a) {
  const Vec3 c[8] = {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}, {0, 0, a}, {a, 0, a}, {a, a, a}, {0, a, a}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::vector<std::array<Vec3, 3>> out;
  for (const auto& t : f) out.push_back({c[t[0]], c[t[1]], c[t[2]]});
  return out;
}

TEST(SpecimenRegion, VolumesAndInsideTests) {
  const auto box = SpecimenRegion::box(Vec3(0, 0, 0), Vec3(0.013, 0.002, 0.108));
  EXPECT_NEAR(box.volume(), 0.013 * 0.002 * 0.108, 1e-18);
  EXPECT_TRUE(box.contains(Vec3(0.001, 0.001, 0.1)));
  EXPECT_FALSE(box.contains(Vec3(0.001, 0.003, 0.1)));

  const auto cyl = SpecimenRegion::cylinder(Vec3(1, 1, 1), Vec3(0, 0, 2), 0.5, 3.0);
  EXPECT_NEAR(cyl.volume(), pi * 0.25 * 3.0, 1e-12);
  EXPECT_TRUE(cyl.contains(Vec3(1.3, 1.3, 2.0)));
  EXPECT_FALSE(cyl.contains(Vec3(1.4, 1.4, 2.0)));  // 0.566 from the axis
  EXPECT_FALSE(cyl.contains(Vec3(1.0, 1.0, 4.1)));
  EXPECT_NEAR(cyl.hi().x(), 1.5, 1e-12);
  EXPECT_NEAR(cyl.hi().z(), 4.0, 1e-12);

  const auto cube = SpecimenRegion::mesh(cube_mesh(2.0));
  EXPECT_NEAR(cube.volume(), 8.0, 1e-12);
  EXPECT_TRUE(cube.contains(Vec3(0.3, 1.7, 1.1)));
  EXPECT_TRUE(cube.contains(Vec3(1.0, 1.0, 1.0)));
  EXPECT_FALSE(cube.contains(Vec3(2.1, 1.0, 1.0)));
  EXPECT_FALSE(cube.contains(Vec3(1.0, -0.1, 1.0)));
  // The mesh inside test agrees with the box of the same cube at random points.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uni(-0.5, 2.5);
  const auto same = SpecimenRegion::box(Vec3::Zero(), Vec3::Constant(2.0));
  for (int k = 0; k < 2000; ++k) {
    const Vec3 x(uni(rng), uni(rng), uni(rng));
    ASSERT_EQ(cube.contains(x), same.contains(x)) << x.transpose();
  }
}

TEST(Specimen, RadiiReachThePorosityAndNoMore) {
  const auto box = SpecimenRegion::box(Vec3::Zero(), Vec3(0.025, 0.0105, 0.008));
  std::mt19937_64 rng(1);
  const auto radii = specimen_radii(box, SpecimenSizes{1e-3, 1e-3, {}}, 0.28, rng);
  const double vs = 4.0 / 3.0 * pi * 1e-9;
  const double target = 0.72 * box.volume();
  // The smallest count whose volume reaches the target: ceil(target / vs).
  EXPECT_EQ(static_cast<double>(radii.size()), std::ceil(target / vs));
  const auto graded = specimen_radii(box, SpecimenSizes{0.5e-3, 1.5e-3, {}}, 0.4, rng);
  double v = 0.0;
  for (double r : graded) {
    EXPECT_GE(r, 0.5e-3);
    EXPECT_LE(r, 1.5e-3);
    v += 4.0 / 3.0 * pi * r * r * r;
  }
  EXPECT_GE(v, 0.6 * box.volume());
  EXPECT_LT(v - 4.0 / 3.0 * pi * std::pow(1.5e-3, 3), 0.6 * box.volume());
  EXPECT_THROW(specimen_radii(box, SpecimenSizes{1e-3, 1e-3, {}}, 1.0, rng), std::invalid_argument);
}

TEST(Specimen, DistributesCentresInsideTheRegion) {
  const auto cyl = SpecimenRegion::cylinder(Vec3::Zero(), Vec3::UnitZ(), 0.01, 0.02);
  std::mt19937_64 rng(5);
  const auto seeds = distribute_in_region(cyl, SpecimenSizes{1e-3, 1e-3, {}}, 0.3, rng);
  EXPECT_EQ(static_cast<double>(seeds.size()), std::ceil(0.7 * cyl.volume() / (4.0 / 3.0 * pi * 1e-9)));
  int overlapping = 0;
  for (std::size_t a = 0; a < seeds.size(); ++a) {
    EXPECT_TRUE(cyl.contains(seeds[a].x));
    for (std::size_t b = a + 1; b < seeds.size(); ++b) overlapping += (seeds[a].x - seeds[b].x).norm() < 2e-3 ? 1 : 0;
  }
  EXPECT_GT(overlapping, 0);  // distribute, not random sequential addition
}

// Overlapping spheres in a box of walls relax to the solve ratio; trimming to the lower half then
// removes exactly the spheres whose centre lies above it.
TEST(Specimen, RelaxesToTheSolveRatioAndTrims) {
  System sys;
  const MaterialIndex hdpe = sys.laws.add_material("hdpe", 950.0);
  const MaterialIndex mould = sys.laws.add_material("mould", 0.0);
  LinearContactLaw law;
  law.kn = 2e3;
  law.ks = 2e3;
  law.mu = 0.18;
  sys.laws.set_contact(hdpe, hdpe, law);
  sys.laws.set_contact(hdpe, mould, law);
  const Vec3 lo = Vec3::Zero(), hi(0.01, 0.01, 0.01);
  const auto box = SpecimenRegion::box(lo, hi);
  std::mt19937_64 rng(2);
  const auto seeds = distribute_in_region(box, SpecimenSizes{1e-3, 1e-3, {}}, 0.45, rng);
  for (std::size_t k = 0; k < seeds.size(); ++k)
    sys.particles.add(static_cast<ParticleId>(k), seeds[k].x, seeds[k].radius, sphere_mass(950.0, seeds[k].radius), hdpe);
  const char* names[3][2] = {{"x0", "x1"}, {"y0", "y1"}, {"z0", "z1"}};
  for (int a = 0; a < 3; ++a) {
    sys.walls.emplace_back(names[a][0], mould, WallGeometry::plane(lo, Vec3::Unit(a)), 0.0);
    sys.walls.emplace_back(names[a][1], mould, WallGeometry::plane(hi, -Vec3::Unit(a)), 0.0);
  }
  sys.domain.lo = lo - Vec3::Constant(0.002);
  sys.domain.hi = hi + Vec3::Constant(0.002);
  sys.settings.skin = 2e-4;
  sys.settings.local_damping = 0.7;
  sys.settings.dt = 0.2 * std::sqrt(sphere_mass(950.0, 1e-3) / law.kn);
  const RelaxResult res = relax_to_equilibrium(sys, 1e-3, 200000);
  EXPECT_TRUE(res.converged) << "ratio " << res.solve_ratio << " after " << res.steps;
  EXPECT_LE(sys.solve_ratio(), 1e-3);
  EXPECT_NEAR(specimen_porosity(sys, box), 1.0 - static_cast<double>(seeds.size()) * 4.0 / 3.0 * pi * 1e-9 / box.volume(), 1e-12);

  const auto half = SpecimenRegion::box(lo, Vec3(0.01, 0.01, 0.005));
  std::int64_t above = 0;
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) above += half.contains(sys.particles.x[i]) ? 0 : 1;
  ASSERT_GT(above, 0);
  EXPECT_EQ(trim_to_region(sys, half), above);
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i) EXPECT_TRUE(half.contains(sys.particles.x[i]));
  sys.run(10);
  EXPECT_EQ(sys.stats().spheres, static_cast<std::int64_t>(seeds.size()) - above);
}

}  // namespace
}  // namespace ballast
