// Oblique sphere-plane impact, Chung & Ooi (2011) Test 4: |V| = 3.9 m/s at incidence theta from the
// normal, mu = 0.092, e_n = 0.98, parameters read from the definitions CSV. In gross sliding
// (rows marked valid_gross_sliding = yes) the rigid-body limits of the sliding-limit CSV apply:
//   e_t = Vt'/Vt = 1 - mu (1 + e) / tan(theta),  |omega'| = (5/2) mu (1 + e) V cos(theta) / R.
// e_n enters through the damping ratio beta = -ln e / sqrt(pi^2 + ln^2 e). The friction impulse is
// mu times the spring impulse; the dashpot impulse integrates to zero over a contact that starts
// and ends at zero overlap, so the rigid-body limit holds exactly for the linear law.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ballast::verification {
namespace {

constexpr int steps_per_contact = 1000;
constexpr double tol_et = 1e-3;     // relative to the CSV's e_t
constexpr double tol_omega = 1e-3;  // relative to the CSV's omega
constexpr double tol_en = 1e-3;     // relative to e_n

TEST(ObliqueImpact, ChungOoiTest4GrossSlidingLimit) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const ReferenceCsv limit("chung_ooi_2011_test4_sliding_limit.csv");
  const auto materials = defs.select("test", "4");
  ASSERT_EQ(materials.size(), 2u);
  int checked = 0;
  for (const std::size_t row : materials) {
    const std::string name = defs.text(row, "material");
    const double emod = defs.number(row, "E_Pa");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double speed = numbers_in(defs.text(row, "impact_conditions")).at(0);  // "|V|=3.9 m/s"
    const double mu = defs.number(row, "mu");
    const double e_n = defs.number(row, "e_n");
    const double m = ball_mass(rho, r);
    const double kn = deformability_kn_wall(emod, r);

    for (const std::size_t k : limit.select("valid_gross_sliding", "yes")) {
      const double theta = limit.number(k, "theta_deg") * pi / 180.0;
      const double vn = speed * std::cos(theta);
      const double vt = speed * std::sin(theta);

      System sys;
      const MaterialIndex id = sys.laws.add_material(name, rho);
      LinearContactLaw law;
      law.deformability = true;
      law.emod = emod;
      law.kratio = 1.0;
      law.mu = mu;
      law.beta_n = beta_of_restitution(e_n);
      sys.laws.set_contact(id, id, law);
      sys.settings.dt = pi * std::sqrt(m / kn) / steps_per_contact;
      sys.settings.skin = 0.1 * r;
      add_plane(sys, id, Vec3::Zero(), Vec3::UnitZ());
      sys.particles.add(1, Vec3(0.5, 0.5, r + 0.5 * vn * sys.settings.dt), r, m, id);
      sys.particles.v[0] = Vec3(vt, 0.0, -vn);
      sys.initialize();
      bool touched = false;
      for (int s = 0; s < 10 * steps_per_contact; ++s) {
        sys.advance();
        const bool in_contact = sys.particles.x[0].z() < r;
        touched = touched || in_contact;
        if (touched && !in_contact) break;
      }
      sys.run(2);
      ASSERT_TRUE(touched);

      const Vec3& v = sys.particles.v[0];
      const Vec3& w = sys.particles.w[0];
      // Friction on the bottom point spins the sphere in the rolling sense (+y for motion along
      // +x); the CSV gives that spin as a negative number (its sign convention), so compare
      // magnitudes and check the sense separately.
      const double et = v.x() / vt;
      const double et_ref = limit.number(k, "et_sliding");
      const double omega_ref = limit.number(k, "omega_sliding_rad_s");
      EXPECT_NEAR(et / et_ref, 1.0, tol_et) << name << " theta " << theta;
      EXPECT_GT(w.y(), 0.0);
      EXPECT_NEAR(std::abs(w.y()) / std::abs(omega_ref), 1.0, tol_omega) << name << " theta " << theta;
      EXPECT_NEAR(v.z() / vn / e_n, 1.0, tol_en);
      std::printf("[test4 %s %2.0f deg] e_t %.5f (ref %.5f, err %.1e)  omega %.2f (ref %.2f, err %.1e)\n",
                  name.c_str(), limit.number(k, "theta_deg"), et, et_ref, et / et_ref - 1.0, w.y(),
                  omega_ref, std::abs(w.y() / omega_ref) - 1.0);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 2 * 11);  // 35..85 deg in steps of 5, two materials
}

}  // namespace
}  // namespace ballast::verification
