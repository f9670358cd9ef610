// A contact law with same_body = false ignores the overlap of two spheres of one body (a cluster's
// template overlap), for both the direct and the deformability stiffness, while spheres of
// different bodies or of no body (-1) still repel with kn times the overlap. The same holds on the
// effect path (a law with rolling resistance, here), which has its own pair loop.
#include "engine/system/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ballast {
namespace {

double repulsion(BodyId a, BodyId b, bool same_body, bool deformability, bool effect = false) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2500.0);
  LinearContactLaw law;
  if (deformability) {
    law.deformability = true;
    law.emod = 1e8;
  } else {
    law.kn = law.ks = 1e6;
  }
  law.same_body = same_body;
  if (effect) law.effects.rolling.mu_roll = 0.1;
  sys.laws.set_contact(mat, mat, law);
  sys.settings.dt = 1e-7;
  sys.settings.skin = 1e-3;
  const double r = 0.01, overlap = 1e-3;
  sys.particles.add(1, Vec3::Zero(), r, sphere_mass(2500.0, r), mat, a);
  sys.particles.add(2, Vec3(2.0 * r - overlap, 0, 0), r, sphere_mass(2500.0, r), mat, b);
  sys.initialize();
  return sys.particles.f[1].x();  // on sphere 2, along +x
}

TEST(SameBodyContact, OverlapOfOneBodyCarriesNoForce) {
  for (bool deform : {false, true}) {
    EXPECT_EQ(repulsion(3, 3, false, deform), 0.0) << deform;
    const double kn = deform ? pi * 1e-4 * 1e8 / 0.02 : 1e6;
    EXPECT_NEAR(repulsion(3, 4, false, deform), kn * 1e-3, 1e-9 * kn) << deform;
    EXPECT_NEAR(repulsion(-1, -1, false, deform), kn * 1e-3, 1e-9 * kn) << deform;
    EXPECT_NEAR(repulsion(3, 3, true, deform), kn * 1e-3, 1e-9 * kn) << deform;
    EXPECT_EQ(repulsion(3, 3, false, deform, true), 0.0) << deform;
    EXPECT_NEAR(repulsion(3, 4, false, deform, true), kn * 1e-3, 1e-9 * kn) << deform;
  }
}

// Pairs no law evaluates stay out of the neighbour list; when a law changes between steps (a
// stage switching same_body on), the next step rebuilds the list and the mates repel, and
// switching it off again drops them.
TEST(SameBodyContact, LawChangeBetweenStepsRebuildsTheList) {
  System sys;
  const MaterialIndex mat = sys.laws.add_material("rock", 2500.0);
  LinearContactLaw law;
  law.kn = law.ks = 1e6;
  law.same_body = false;
  sys.laws.set_contact(mat, mat, law);
  sys.settings.dt = 1e-7;
  sys.settings.skin = 1e-3;
  const double r = 0.01, overlap = 1e-3;
  sys.particles.add(1, Vec3::Zero(), r, sphere_mass(2500.0, r), mat, 3);
  sys.particles.add(2, Vec3(2.0 * r - overlap, 0, 0), r, sphere_mass(2500.0, r), mat, 3);
  sys.initialize();
  // Spheres are re-sorted at rebuilds: find sphere 2 by its ID.
  const auto force_on_2 = [&sys] {
    const auto& p = sys.particles;
    for (std::size_t k = 0; k < p.n_owned; ++k)
      if (p.id[k] == 2) return p.f[k].x();
    return std::nan("");
  };
  EXPECT_EQ(sys.neighbors().pair_count(), 0u);
  EXPECT_EQ(force_on_2(), 0.0);

  law.same_body = true;
  sys.laws.set_contact(mat, mat, law);
  sys.advance();
  EXPECT_EQ(sys.neighbors().pair_count(), 1u);
  EXPECT_NEAR(force_on_2(), 1e6 * overlap, 1e-3);

  law.same_body = false;
  sys.laws.set_contact(mat, mat, law);
  sys.advance();
  EXPECT_EQ(sys.neighbors().pair_count(), 0u);
  EXPECT_EQ(force_on_2(), 0.0);
}

}  // namespace
}  // namespace ballast
