// Fragments by union-find over intact bonds, and percent passing of spheres of known size.
#include "io/report/fragments.hpp"

#include <gtest/gtest.h>

namespace ballast::io::report {
namespace {

BondSection section() { return BondSection::make(1e-3, 1e9, 1e9, 1e6, 1e6, 0.0, 1.0); }

TEST(Fragments, TwoBondedChainsAndABrokenOne) {
  // Body 0: chain 1-2-3 intact. Body 1: chain 4-5-6-7 with bond 5-6 broken -> {4, 5}, {6, 7}.
  // Sphere 8 (body 2, geocell material 1) is left out; sphere 9 has no body.
  Particles p;
  for (int k = 1; k <= 7; ++k) p.add(k, Vec3(0.01 * k, 0, 0), 0.005, 1.0, 0, k <= 3 ? 0 : 1);
  p.add(8, Vec3(0, 1, 0), 0.005, 1.0, 1, 2);
  p.add(9, Vec3(0, 2, 0), 0.005, 1.0, 0, -1);
  BondStore b;
  for (int k : {1, 2, 4, 5, 6}) b.add(k, k + 1, section(), k <= 2 ? 0 : 1);
  BreakEvent e;
  b.mark_broken(3, e);  // bond 5-6
  const std::vector<Fragment> f = find_fragments(p, b, {true, false});
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].body, 0);
  EXPECT_EQ(f[0].spheres, 3);
  EXPECT_EQ(f[1].body, 1);
  EXPECT_EQ(f[1].spheres, 2);
  EXPECT_EQ(f[2].spheres, 2);
  EXPECT_DOUBLE_EQ(f[1].mass, 2.0);
}

TEST(Fragments, SingleSpheresPassBySizeAndMass) {
  // Unbonded spheres, each its own body: sizes = diameters 10, 20, 30, 40 mm, masses from rho d^3.
  Particles p;
  std::vector<double> mass;
  for (int k = 1; k <= 4; ++k) {
    const double r = 0.005 * k;
    p.add(k, Vec3(0.1 * k, 0, 0), r, sphere_mass(2500, r), 0, k);
    mass.push_back(sphere_mass(2500, r));
  }
  const std::vector<Fragment> f = find_fragments(p, BondStore{}, {true});
  ASSERT_EQ(f.size(), 4u);
  std::vector<double> size, m;
  for (const auto& x : f) {
    size.push_back(x.size);
    m.push_back(x.mass);
  }
  EXPECT_DOUBLE_EQ(size[2], 0.03);
  // Mass fractions 1 : 8 : 27 : 64 of 100.
  const std::vector<double> pass = percent_passing(size, m, {0.045, 0.035, 0.025, 0.015, 0.005});
  EXPECT_NEAR(pass[0], 100.0, 1e-9);
  EXPECT_NEAR(pass[1], 36.0, 1e-9);
  EXPECT_NEAR(pass[2], 9.0, 1e-9);
  EXPECT_NEAR(pass[3], 1.0, 1e-9);
  EXPECT_NEAR(pass[4], 0.0, 1e-9);
}

TEST(Fragments, TwoTouchingSpheresSpanTheirIntermediateExtent) {
  // Two equal spheres of radius r side by side along x: extents 4r (x), 2r, 2r -> I = 2r.
  Particles p;
  p.add(1, Vec3(0, 0, 0), 0.01, 1.0, 0, 0);
  p.add(2, Vec3(0.02, 0, 0), 0.01, 1.0, 0, 0);
  BondStore b;
  b.add(1, 2, section(), 0);
  const std::vector<Fragment> f = find_fragments(p, b, {true});
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].size, 0.02, 1e-4);
}

}  // namespace
}  // namespace ballast::io::report
