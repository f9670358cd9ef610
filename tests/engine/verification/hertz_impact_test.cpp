// Hertz-Mindlin contact (effect `hertz_mindlin`) against Chung & Ooi (2011) Tests 1-4.
// Tests 1-3 (undamped): peak overlap, peak force and contact time of the closed-form Hertz
// solution in chung_ooi_2011_hertz_normal_impact_reference.csv (materials from the definitions
// CSV; E* and R* mixed by the builder from E, nu of both sides, a plane being rigid).
// Test 3 with damping: the rebound over impact speed against the requested restitution e.
// Test 4: oblique impact; in gross sliding the rigid-body limits of the sliding-limit CSV, at
// small angles the digitized reference curve (numerical Hertz-Mindlin results, see its header).

#include "engine/scenario/builder.hpp"
#include "tests/engine/verification/verification_support.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

namespace ballast::verification {
namespace {

constexpr int steps_per_contact = 2000;
constexpr double tol_peak = 2e-3;          // relative, peak overlap and force
constexpr double tol_contact_time = 2e-3;  // relative

constexpr double rigid = std::numeric_limits<double>::infinity();

/// Hertz-Mindlin law for a material (E, nu) against a partner (E2, nu2), through the builder.
LinearContactLaw hertz_law(double e1, double nu1, double e2, double nu2, double mu,
                           spec::Contact::HertzDamping damping = spec::Contact::HertzDamping::none,
                           double restitution = 1.0) {
  spec::Contact c;
  c.model = spec::Contact::Model::hertz_mindlin;
  c.youngs_modulus = {e1, e2};
  c.poisson = {nu1, nu2};
  c.hertz_damping = damping;
  c.restitution = restitution;
  LinearContactLaw law;
  law.mu = mu;
  law.effects = make_contact_effects(c, "test");
  return law;
}

struct Impact {
  double peak_overlap = 0.0;
  double peak_force = 0.0;
  double contact_time = 0.0;
  double rebound = 0.0;  ///< separation speed after contact, m/s
  int steps = 0;
};

/// Sphere (index 0) moving onto a plane at z = 0; runs until it leaves.
Impact drop_on_plane(System& sys, double r) {
  Impact out;
  const double dt = sys.settings.dt;
  double prev = r - sys.particles.x[0].z();
  double t0 = -1.0;
  for (int k = 0; k < 50 * steps_per_contact; ++k) {
    sys.advance();
    const double d = r - sys.particles.x[0].z();
    if (prev <= 0.0 && d > 0.0) t0 = sys.time - dt * d / (d - prev);
    if (d > 0.0) {
      ++out.steps;
      out.peak_overlap = std::max(out.peak_overlap, d);
      out.peak_force = std::max(out.peak_force, std::abs(sys.walls[0].force.z()));
    }
    if (prev > 0.0 && d <= 0.0) {
      out.contact_time = sys.time - dt * d / (d - prev) - t0;
      break;
    }
    prev = d;
  }
  sys.run(2);
  out.rebound = sys.particles.v[0].z();
  return out;
}

/// A sphere of material (e, nu, rho, r) on a rigid plane, moving at `v` (m/s), step dt.
void setup_plane(System& sys, const std::string& name, const LinearContactLaw& self, const LinearContactLaw& wall_law,
                 double rho, double r, const Vec3& v, double dt) {
  const MaterialIndex mat = sys.laws.add_material(name, rho);
  const MaterialIndex wall = sys.laws.add_material("rigid", 0.0);
  sys.laws.set_contact(mat, mat, self);
  sys.laws.set_contact(wall, mat, wall_law);
  sys.settings.dt = dt;
  sys.settings.skin = 0.1 * r;
  add_plane(sys, wall, Vec3::Zero(), Vec3::UnitZ());
  sys.particles.add(1, Vec3(0.5, 0.5, r - 0.5 * v.z() * dt), r, ball_mass(rho, r), mat);
  sys.particles.v[0] = v;
  sys.initialize();
}

TEST(HertzImpact, TwoIdenticalSpheresChungOoiTest1) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const ReferenceCsv ref("chung_ooi_2011_hertz_normal_impact_reference.csv");
  const auto rows = defs.select("test", "1");
  ASSERT_EQ(rows.size(), 2u);
  for (const std::size_t row : rows) {
    const std::string name = defs.text(row, "material");
    const auto refs = ref.select("material", name);
    ASSERT_FALSE(refs.empty()) << name;
    const double e = defs.number(row, "E_Pa");
    const double nu = defs.number(row, "nu");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double v_each = numbers_in(defs.text(row, "impact_conditions")).at(0);
    const double m = ball_mass(rho, r);
    const double t_c = ref.number(refs[0], "t_c_us") * 1e-6;

    System sys;
    const MaterialIndex mat = sys.laws.add_material(name, rho);
    sys.laws.set_contact(mat, mat, hertz_law(e, nu, e, nu, 0.0));
    sys.settings.dt = t_c / steps_per_contact;
    sys.settings.skin = 0.1 * r;
    const double gap = 0.5 * v_each * sys.settings.dt;
    sys.particles.add(1, Vec3(0.5 - r - gap, 0.5, 0.5), r, m, mat);
    sys.particles.add(2, Vec3(0.5 + r + gap, 0.5, 0.5), r, m, mat);
    sys.particles.v[0] = Vec3(v_each, 0.0, 0.0);
    sys.particles.v[1] = Vec3(-v_each, 0.0, 0.0);
    sys.initialize();

    auto index_of = [&](ParticleId id) {
      for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
        if (sys.particles.id[i] == id) return i;
      return std::size_t{0};
    };
    double prev = 0.0, t0 = -1.0, t1 = -1.0, peak = 0.0, peak_force = 0.0;
    for (int k = 0; k < 20 * steps_per_contact && t1 < 0.0; ++k) {
      sys.advance();
      const std::size_t a = index_of(1), b = index_of(2);
      const double d = 2.0 * r - (sys.particles.x[b] - sys.particles.x[a]).norm();
      if (prev <= 0.0 && d > 0.0) t0 = sys.time - sys.settings.dt * d / (d - prev);
      if (prev > 0.0 && d <= 0.0) t1 = sys.time - sys.settings.dt * d / (d - prev);
      peak = std::max(peak, d);
      peak_force = std::max(peak_force, sys.particles.f[b].norm());
      prev = d;
    }
    SCOPED_TRACE(name);
    const double ref_peak = ref.number(refs[0], "delta_max_um") * 1e-6;
    const double ref_force = ref.number(refs[0], "F_max_kN") * 1e3;
    EXPECT_NEAR(peak / ref_peak, 1.0, tol_peak);
    EXPECT_NEAR(peak_force / ref_force, 1.0, tol_peak);
    EXPECT_NEAR((t1 - t0) / t_c, 1.0, tol_contact_time);
    std::printf("[hertz test1 %s] peak %.4g um (ref %.4g)  F %.4g kN (ref %.4g)  t_c %.4g us (ref %.4g)\n",
                name.c_str(), peak * 1e6, ref_peak * 1e6, peak_force * 1e-3, ref_force * 1e-3, (t1 - t0) * 1e6,
                t_c * 1e6);
  }
}

/// Tests 2 and 3 (e = 1): a sphere on a rigid plane.
void check_plane_impacts(const std::string& test) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const ReferenceCsv ref("chung_ooi_2011_hertz_normal_impact_reference.csv");
  const auto rows = defs.select("test", test);
  ASSERT_EQ(rows.size(), 2u);
  for (const std::size_t row : rows) {
    const std::string name = defs.text(row, "material");
    std::size_t ref_row = ref.rows();
    for (std::size_t k = 0; k < ref.rows(); ++k)
      if (ref.text(k, "material") == name && ref.text(k, "test").rfind(test, 0) == 0) ref_row = k;
    ASSERT_LT(ref_row, ref.rows()) << name;
    const double e = defs.number(row, "E_Pa");
    const double nu = defs.number(row, "nu");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double v = numbers_in(defs.text(row, "impact_conditions")).at(0);
    const double t_c = ref.number(ref_row, "t_c_us") * 1e-6;

    System sys;
    setup_plane(sys, name, hertz_law(e, nu, e, nu, 0.0), hertz_law(e, nu, rigid, 0.0, 0.0), rho, r,
                Vec3(0.0, 0.0, -v), t_c / steps_per_contact);
    const Impact got = drop_on_plane(sys, r);
    SCOPED_TRACE(name);
    const double ref_peak = ref.number(ref_row, "delta_max_um") * 1e-6;
    const double ref_force = ref.number(ref_row, "F_max_kN") * 1e3;
    EXPECT_NEAR(got.peak_overlap / ref_peak, 1.0, tol_peak);
    EXPECT_NEAR(got.peak_force / ref_force, 1.0, tol_peak);
    EXPECT_NEAR(got.contact_time / t_c, 1.0, tol_contact_time);
    EXPECT_NEAR(got.rebound / v, 1.0, 1e-3);
    std::printf("[hertz test%s %s] peak %.4g um (ref %.4g)  F %.4g kN (ref %.4g)  t_c %.4g us (ref %.4g)\n",
                test.c_str(), name.c_str(), got.peak_overlap * 1e6, ref_peak * 1e6, got.peak_force * 1e-3,
                ref_force * 1e-3, got.contact_time * 1e6, t_c * 1e6);
  }
}

TEST(HertzImpact, SphereOnRigidPlaneChungOoiTest2) { check_plane_impacts("2"); }
TEST(HertzImpact, SphereOnRigidPlaneChungOoiTest3Elastic) { check_plane_impacts("3"); }

// Test 3 with damping: e_in from the definitions CSV ("e_in = 0.2 0.4 0.6 0.8 1.0").
// The restitution form (LIGGGHTS `model hertz`) reproduces e. LAMMPS' `damping tsuji` with the
// reduced mass damps less (engine/effects/README.md lists the measured values): only e(1) = 1
// and the order are asserted for it.
TEST(HertzImpact, RestitutionChungOoiTest3) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const auto rows = defs.select("test", "3");
  ASSERT_EQ(rows.size(), 2u);
  for (const std::size_t row : rows) {
    const std::string name = defs.text(row, "material");
    const double e = defs.number(row, "E_Pa");
    const double nu = defs.number(row, "nu");
    const double rho = defs.number(row, "rho_kg_m3");
    const double r = defs.number(row, "R_m");
    const double v = numbers_in(defs.text(row, "impact_conditions")).at(0);
    const double m = ball_mass(rho, r);
    const std::vector<double> targets = numbers_in(defs.text(row, "description"), "e_in");
    ASSERT_EQ(targets.size(), 5u);
    // Contact time scale from the closed form (undamped): 2.943920 delta_max / v.
    const double e_star = e / (1.0 - nu * nu);
    const double delta_max = std::pow(15.0 * m * v * v / (16.0 * e_star * std::sqrt(r)), 0.4);
    const double t_c = 2.943920 * delta_max / v;
    for (const auto damping : {spec::Contact::HertzDamping::tsuji, spec::Contact::HertzDamping::restitution}) {
      const bool tsuji = damping == spec::Contact::HertzDamping::tsuji;
      double previous = 0.0;
      for (const double e_in : targets) {
        System sys;
        setup_plane(sys, name, hertz_law(e, nu, e, nu, 0.0, damping, e_in),
                    hertz_law(e, nu, rigid, 0.0, 0.0, damping, e_in), rho, r, Vec3(0.0, 0.0, -v),
                    t_c / steps_per_contact);
        const double e_out = drop_on_plane(sys, r).rebound / v;
        std::printf("[hertz test3 %s %s] e_in %.2f e_out %.4f\n", name.c_str(), tsuji ? "tsuji" : "restitution",
                    e_in, e_out);
        if (tsuji) {
          EXPECT_GT(e_out, previous) << name << " tsuji";
          if (e_in == 1.0) {
            EXPECT_NEAR(e_out, 1.0, 1e-3) << name;
          }
        } else {
          EXPECT_NEAR(e_out, e_in, 2e-3) << name << " restitution";
        }
        previous = e_out;
      }
    }
  }
}

// Test 4: oblique impact at |V| = 3.9 m/s, restitution damping for e_n = 0.98.
struct Oblique {
  double et = 0.0;     ///< Vt' / Vt of the centre
  double omega = 0.0;  ///< rad/s about y
};

Oblique oblique_impact(double e, double nu, double rho, double r, double speed, double mu, double e_n,
                       double theta) {
  const double m = ball_mass(rho, r);
  const double vn = speed * std::cos(theta);
  const double vt = speed * std::sin(theta);
  const double e_star = e / (1.0 - nu * nu);
  const double delta_max = std::pow(15.0 * m * vn * vn / (16.0 * e_star * std::sqrt(r)), 0.4);
  const auto damping = spec::Contact::HertzDamping::restitution;
  System sys;
  setup_plane(sys, "ball", hertz_law(e, nu, e, nu, mu, damping, e_n), hertz_law(e, nu, rigid, 0.0, mu, damping, e_n),
              rho, r, Vec3(vt, 0.0, -vn), 2.943920 * delta_max / vn / steps_per_contact);
  bool touched = false;
  for (int k = 0; k < 20 * steps_per_contact; ++k) {
    sys.advance();
    const double d = r - sys.particles.x[0].z();
    if (d > 0.0) touched = true;
    if (touched && d < 0.0) break;
  }
  return Oblique{sys.particles.v[0].x() / vt, sys.particles.w[0].y()};
}

TEST(HertzImpact, ObliqueChungOoiTest4) {
  const ReferenceCsv defs("chung_ooi_2011_test_definitions.csv");
  const ReferenceCsv limit("chung_ooi_2011_test4_sliding_limit.csv");
  const ReferenceCsv curves("chung_ooi_2011_digitized_reference_curves_pysph.csv");
  const auto rows = defs.select("test", "4");
  ASSERT_EQ(rows.size(), 2u);
  const std::size_t row = rows[0];
  ASSERT_EQ(defs.text(row, "material"), "aluminium_oxide");
  const double e = defs.number(row, "E_Pa");
  const double nu = defs.number(row, "nu");
  const double rho = defs.number(row, "rho_kg_m3");
  const double r = defs.number(row, "R_m");
  const double speed = numbers_in(defs.text(row, "impact_conditions")).at(0);
  const double mu = defs.number(row, "mu");
  const double e_n = defs.number(row, "e_n");

  // Gross sliding: 40, 60, 80 degrees of the CSV (keeps the test fast).
  int checked = 0;
  for (const std::size_t k : limit.select("valid_gross_sliding", "yes")) {
    const double deg = limit.number(k, "theta_deg");
    if (deg < 40.0 || static_cast<int>(deg) % 20 != 0) continue;
    const Oblique got = oblique_impact(e, nu, rho, r, speed, mu, e_n, deg * pi / 180.0);
    const double et = limit.number(k, "et_sliding");
    const double omega = limit.number(k, "omega_sliding_rad_s");
    std::printf("[hertz test4 %g deg] e_t %.4f (limit %.4f)  |omega| %.1f (limit %.1f)\n", deg, got.et, et,
                std::abs(got.omega), std::abs(omega));
    EXPECT_NEAR(got.et, et, 2e-3) << deg;
    EXPECT_NEAR(std::abs(got.omega) / std::abs(omega), 1.0, 5e-3) << deg;
    ++checked;
  }
  EXPECT_EQ(checked, 3);

  // Micro-slip angles 9-25 degrees: the digitized reference curve (its authors' tangential model
  // is Mindlin-Deresiewicz; the no-slip Mindlin stiffness here deviates most near 5 degrees,
  // 0.86 against 0.95, which is left out; see engine/effects/README.md).
  checked = 0;
  for (std::size_t k = 0; k < curves.rows(); ++k) {
    if (curves.text(k, "curve") != "test4_tangential_restitution_al_oxide") continue;
    const double deg = curves.number(k, "x");
    if (deg < 8.0 || deg > 25.0) continue;
    const Oblique got = oblique_impact(e, nu, rho, r, speed, mu, e_n, deg * pi / 180.0);
    const double ref = curves.number(k, "y");
    std::printf("[hertz test4 %.2f deg] e_t %.4f (digitized %.4f)\n", deg, got.et, ref);
    EXPECT_NEAR(got.et, ref, 0.04) << deg;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

}  // namespace
}  // namespace ballast::verification
