// Restitution of the linear spring-dashpot (no tension clamp) against the damped-oscillator closed
// form e = exp(-beta pi / sqrt(1 - beta^2)), and the inverse mapping used for Chung & Ooi Test 3,
// beta = -ln e / sqrt(pi^2 + ln^2 e), which must give back e = 0.2 .. 1.0.
// Sphere on a plane: m* = m, kn = pi R E* (deformability, E* = E of the CSV).

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

// The contact ends between two steps while the dashpot pulls (force -c v at zero overlap), so e
// carries a first-order error of about 2 beta omega dt = 2 beta pi / steps: 8e-4 at beta = 0.5
// with 2000 steps per contact.
constexpr int steps_per_contact = 2000;
constexpr double tol_e = 2e-3;  // relative

struct Material {
  std::string name;
  double emod, rho, r, v;
};

std::vector<Material> test3_materials(std::vector<double>* e_list) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  std::vector<Material> out;
  for (const std::size_t row : defs.select("test", "3")) {
    out.push_back({defs.text(row, "material"), defs.number(row, "E_Pa"), defs.number(row, "rho_kg_m3"),
                   defs.number(row, "R_m"), numbers_in(defs.text(row, "impact_conditions")).at(0)});
    if (e_list != nullptr) *e_list = numbers_in(defs.text(row, "description"), "e_in");
  }
  return out;
}

// Drops the sphere on the plane and returns v_out / v_in.
double measured_restitution(const Material& mat, const LinearContactLaw& law) {
  const double m = ball_mass(mat.rho, mat.r);
  const double kn = deformability_kn_wall(mat.emod, mat.r);
  System sys;
  const MaterialIndex id = sys.laws.add_material(mat.name, mat.rho);
  sys.laws.set_contact(id, id, law);
  sys.settings.dt = pi * std::sqrt(m / kn) / steps_per_contact;
  sys.settings.skin = 0.1 * mat.r;
  add_plane(sys, id, Vec3::Zero(), Vec3::UnitZ());
  sys.particles.add(1, Vec3(0.5, 0.5, mat.r + 0.5 * mat.v * sys.settings.dt), mat.r, m, id);
  sys.particles.v[0] = Vec3(0.0, 0.0, -mat.v);
  sys.initialize();
  bool touched = false;
  for (int k = 0; k < 10 * steps_per_contact; ++k) {
    sys.advance();
    const bool in_contact = sys.particles.x[0].z() < mat.r;
    if (in_contact) touched = true;
    if (touched && !in_contact) break;
  }
  sys.run(2);
  EXPECT_TRUE(touched);
  return sys.particles.v[0].z() / mat.v;
}

LinearContactLaw dashpot_law(double emod, double beta) {
  LinearContactLaw law;
  law.deformability = true;
  law.emod = emod;
  law.beta_n = beta;
  law.no_tension = false;
  return law;
}

TEST(Restitution, DampingRatioClosedForm) {
  for (const Material& mat : test3_materials(nullptr)) {
    for (const double beta : {0.05, 0.1, 0.2, 0.3, 0.5}) {
      const double e = measured_restitution(mat, dashpot_law(mat.emod, beta));
      const double expected = restitution_of_beta(beta);
      EXPECT_NEAR(e / expected, 1.0, tol_e) << mat.name << " beta " << beta;
      std::printf("[restitution %s beta %.2f] e %.6f expected %.6f rel err %.2e\n", mat.name.c_str(),
                  beta, e, expected, e / expected - 1.0);
    }
  }
}

// LAMMPS-style viscous coefficient per effective mass: c = m* gamma_n, equivalent to
// beta = gamma_n / (2 omega), omega = sqrt(kn / m*).
TEST(Restitution, GammaFormMatchesDampingRatio) {
  for (const Material& mat : test3_materials(nullptr)) {
    const double m = ball_mass(mat.rho, mat.r);
    const double omega = std::sqrt(deformability_kn_wall(mat.emod, mat.r) / m);
    const double beta = 0.2;
    LinearContactLaw law = dashpot_law(mat.emod, 0.0);
    law.gamma_n = 2.0 * beta * omega;
    const double e = measured_restitution(mat, law);
    EXPECT_NEAR(e / restitution_of_beta(beta), 1.0, tol_e) << mat.name;
  }
}

// Sphere-sphere: the dashpot must use m* = m1 m2 / (m1 + m2) (unequal spheres), and m* = m of the
// free sphere when its partner is fixed; otherwise e departs from the closed form.
double pair_restitution(double r1, double r2, bool fix_first, double beta) {
  const double rho = 4000.0;
  const double emod = 3.8e11;
  const double m1 = ball_mass(rho, r1);
  const double m2 = ball_mass(rho, r2);
  const double m_eff = fix_first ? m2 : m1 * m2 / (m1 + m2);
  const double kn = pi * std::min(r1, r2) * std::min(r1, r2) * emod / (r1 + r2);
  System sys;
  const MaterialIndex id = sys.laws.add_material("ball", rho);
  sys.laws.set_contact(id, id, dashpot_law(emod, beta));
  sys.settings.dt = pi * std::sqrt(m_eff / kn) / steps_per_contact;
  sys.settings.skin = 0.1 * std::min(r1, r2);
  const double v = 1.0;
  sys.particles.add(1, Vec3(0.5 - r1, 0.5, 0.5), r1, m1, id);
  sys.particles.add(2, Vec3(0.5 + r2 + v * sys.settings.dt, 0.5, 0.5), r2, m2, id);
  if (fix_first) sys.particles.fixity[0] = fix_all;
  sys.particles.v[1] = Vec3(-v, 0.0, 0.0);
  sys.initialize();
  auto gap = [&]() {
    const std::size_t a = sys.particles.id[0] == 1 ? 0 : 1;
    return (sys.particles.x[1 - a] - sys.particles.x[a]).norm() - r1 - r2;
  };
  bool touched = false;
  for (int k = 0; k < 10 * steps_per_contact; ++k) {
    sys.advance();
    if (gap() < 0.0) touched = true;
    if (touched && gap() >= 0.0) break;
  }
  EXPECT_TRUE(touched);
  const std::size_t a = sys.particles.id[0] == 1 ? 0 : 1;
  return (sys.particles.v[1 - a] - sys.particles.v[a]).x() / v;
}

TEST(Restitution, SpherePairEffectiveMass) {
  const double beta = 0.3;
  const double expected = restitution_of_beta(beta);
  const double e_unequal = pair_restitution(0.0025, 0.005, false, beta);
  const double e_fixed = pair_restitution(0.005, 0.0025, true, beta);
  EXPECT_NEAR(e_unequal / expected, 1.0, tol_e);
  EXPECT_NEAR(e_fixed / expected, 1.0, tol_e);
  std::printf("[restitution pair] unequal err %.2e, fixed partner err %.2e\n", e_unequal / expected - 1.0,
              e_fixed / expected - 1.0);
}

TEST(Restitution, ChungOoiTest3InverseMapping) {
  std::vector<double> e_list;
  const auto materials = test3_materials(&e_list);
  ASSERT_EQ(e_list.size(), 5u);  // e_in = 0.2 0.4 0.6 0.8 1.0
  for (const Material& mat : materials) {
    for (const double e_target : e_list) {
      const double e = measured_restitution(mat, dashpot_law(mat.emod, beta_of_restitution(e_target)));
      EXPECT_NEAR(e / e_target, 1.0, tol_e) << mat.name << " e " << e_target;
      std::printf("[test3 %s e %.1f] measured %.6f rel err %.2e\n", mat.name.c_str(), e_target, e,
                  e / e_target - 1.0);
    }
  }
}

}  // namespace
}  // namespace ballast::verification
