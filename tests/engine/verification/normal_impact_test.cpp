// Undamped normal impact with the linear law (Chung & Ooi 2011 Tests 1 and 2, materials and sizes
// from the reference CSV, kn from the deformability method with E* = E of the CSV).
// Closed forms for a linear spring of stiffness kn and effective mass m*:
//   contact time t_c = pi sqrt(m*/kn), peak overlap delta_max = v_n sqrt(m*/kn), rebound = v_n.

#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

namespace ballast::verification {
namespace {

constexpr int steps_per_contact = 200;
constexpr double tol_contact_time = 1e-3;  // relative; both ends interpolated linearly
constexpr double tol_peak = 1e-3;           // relative
constexpr double tol_rebound = 1e-4;      // relative

struct ImpactMeasure {
  double contact_time = 0.0;
  double peak_overlap = 0.0;
  double rebound_speed = 0.0;
  int contact_steps = 0;
};

// Advances until the contact is over; zero crossings of the overlap are interpolated linearly.
ImpactMeasure run_impact(System& sys, const std::function<double(const System&)>& overlap,
                         const std::function<double(const System&)>& separation_speed) {
  ImpactMeasure m;
  const double dt = sys.settings.dt;
  double prev = overlap(sys);
  double t_start = -1.0;
  double t_end = -1.0;
  for (int k = 0; k < 20 * steps_per_contact; ++k) {
    sys.advance();
    const double d = overlap(sys);
    if (prev <= 0.0 && d > 0.0) t_start = sys.time - dt * d / (d - prev);
    if (d > 0.0) {
      ++m.contact_steps;
      m.peak_overlap = std::max(m.peak_overlap, d);
    }
    if (prev > 0.0 && d <= 0.0) {
      t_end = sys.time - dt * d / (d - prev);
      break;
    }
    prev = d;
  }
  sys.run(3);
  m.contact_time = (t_start >= 0.0 && t_end >= 0.0) ? t_end - t_start : 0.0;
  m.rebound_speed = separation_speed(sys);
  return m;
}

LinearContactLaw undamped_deformability(double emod) {
  LinearContactLaw law;
  law.deformability = true;
  law.emod = emod;
  law.kratio = 1.0;
  law.mu = 0.0;
  return law;
}

TEST(NormalImpact, TwoIdenticalSpheresChungOoiTest1) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const auto rows = defs.select("test", "1");
  ASSERT_EQ(rows.size(), 2u);
  for (const std::size_t row : rows) {
    const double emod = defs.number(row, "E_Pa");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double v_each = numbers_in(defs.text(row, "impact_conditions")).at(0);  // "+-10 m/s each"
    const double m = ball_mass(rho, r);
    const double m_eff = 0.5 * m;
    const double kn = deformability_kn_pair(emod, r);
    const double v_n = 2.0 * v_each;
    const double t_c = pi * std::sqrt(m_eff / kn);
    const double delta_max = v_n * std::sqrt(m_eff / kn);

    System sys;
    const MaterialIndex mat = sys.laws.add_material(defs.text(row, "material"), rho);
    sys.laws.set_contact(mat, mat, undamped_deformability(emod));
    sys.settings.dt = t_c / steps_per_contact;
    sys.settings.skin = 0.1 * r;
    const double gap = 0.5 * v_each * sys.settings.dt;  // touch within the first step
    sys.particles.add(1, Vec3(0.5 - r - gap, 0.5, 0.5), r, m, mat);
    sys.particles.add(2, Vec3(0.5 + r + gap, 0.5, 0.5), r, m, mat);
    sys.particles.v[0] = Vec3(v_each, 0.0, 0.0);
    sys.particles.v[1] = Vec3(-v_each, 0.0, 0.0);
    sys.initialize();

    auto find = [](const System& s, ParticleId id) {
      for (std::size_t i = 0; i < s.particles.n_owned; ++i)
        if (s.particles.id[i] == id) return i;
      return std::size_t{0};
    };
    const auto overlap = [&](const System& s) {
      return 2.0 * r - (s.particles.x[find(s, 2)] - s.particles.x[find(s, 1)]).norm();
    };
    const auto speed = [&](const System& s) {
      return (s.particles.v[find(s, 2)] - s.particles.v[find(s, 1)]).x();
    };
    const ImpactMeasure got = run_impact(sys, overlap, speed);
    SCOPED_TRACE(defs.text(row, "material"));
    EXPECT_GE(got.contact_steps, 50);
    EXPECT_NEAR(got.contact_time / t_c, 1.0, tol_contact_time);
    EXPECT_NEAR(got.peak_overlap / delta_max, 1.0, tol_peak);
    EXPECT_NEAR(got.rebound_speed / v_n, 1.0, tol_rebound);
    std::printf("[test1 %s] t_c err %.2e  peak err %.2e  rebound err %.2e (%d steps)\n",
                defs.text(row, "material").c_str(), got.contact_time / t_c - 1.0,
                got.peak_overlap / delta_max - 1.0, got.rebound_speed / v_n - 1.0, got.contact_steps);
  }
}

TEST(NormalImpact, SphereOnPlaneChungOoiTest2) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const auto rows = defs.select("test", "2");
  ASSERT_EQ(rows.size(), 2u);
  for (const std::size_t row : rows) {
    const double emod = defs.number(row, "E_Pa");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double v_n = numbers_in(defs.text(row, "impact_conditions")).at(0);  // "0.2 m/s"
    const double m = ball_mass(rho, r);
    const double kn = deformability_kn_wall(emod, r);
    const double t_c = pi * std::sqrt(m / kn);
    const double delta_max = v_n * std::sqrt(m / kn);

    System sys;
    const MaterialIndex mat = sys.laws.add_material(defs.text(row, "material"), rho);
    sys.laws.set_contact(mat, mat, undamped_deformability(emod));
    sys.settings.dt = t_c / steps_per_contact;
    sys.settings.skin = 0.1 * r;
    add_plane(sys, mat, Vec3::Zero(), Vec3::UnitZ());
    sys.particles.add(1, Vec3(0.5, 0.5, r + 0.5 * v_n * sys.settings.dt), r, m, mat);
    sys.particles.v[0] = Vec3(0.0, 0.0, -v_n);
    sys.initialize();

    const auto overlap = [&](const System& s) { return r - s.particles.x[0].z(); };
    const auto speed = [](const System& s) { return s.particles.v[0].z(); };
    const ImpactMeasure got = run_impact(sys, overlap, speed);
    SCOPED_TRACE(defs.text(row, "material"));
    EXPECT_GE(got.contact_steps, 50);
    EXPECT_NEAR(got.contact_time / t_c, 1.0, tol_contact_time);
    EXPECT_NEAR(got.peak_overlap / delta_max, 1.0, tol_peak);
    EXPECT_NEAR(got.rebound_speed / v_n, 1.0, tol_rebound);
    std::printf("[test2 %s] t_c err %.2e  peak err %.2e  rebound err %.2e (%d steps)\n",
                defs.text(row, "material").c_str(), got.contact_time / t_c - 1.0,
                got.peak_overlap / delta_max - 1.0, got.rebound_speed / v_n - 1.0, got.contact_steps);
  }
}

}  // namespace
}  // namespace ballast::verification
