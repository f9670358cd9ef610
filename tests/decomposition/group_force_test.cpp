// The force on a sphere group is the same on any number of ranks: a bonded strip (a lattice,
// long along x, so the cuts at 2 to 4 ranks cross it) is pulled by its end layers as groups, and
// the reaction of the loading group, reduced over ranks each step, is compared with a reference
// run on every rank alone (MPI_COMM_SELF). The runs differ only in summation order, so the
// forces agree to roundoff; the prescribed displacement agrees exactly.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace ballast::mpi {
namespace {

constexpr double radius = 0.001;  // m
constexpr int nx = 40, ny = 4, nz = 2;
constexpr std::int64_t steps = 3000;

spec::Scenario strip() {
  spec::Scenario sc;
  sc.materials = {spec::Material{"hdpe", 950.0}};
  spec::Contact c;
  c.material_a = c.material_b = "hdpe";
  c.emod = 1.5e6;
  c.friction = 0.18;
  sc.contacts = {c};
  spec::Bond b;
  b.material_a = b.material_b = "hdpe";
  b.gap = 1e-9;
  b.emod = 5.3e7;
  b.tensile_strength = 8.7e6;
  b.cohesion = 3.98e7;
  b.same_body_only = false;
  sc.bonds = {b};
  spec::LatticeSource lat;
  lat.lo = Vec3::Zero();
  lat.hi = Vec3(2 * radius * nx, 2 * radius * ny, 2 * radius * nz);
  lat.radius = radius;
  spec::ParticleSource src;
  src.material = "hdpe";
  src.kind = lat;
  sc.particles = {src};
  sc.domain_lo = Vec3(-0.005, -0.005, -0.005);
  sc.domain_hi = Vec3(2 * radius * nx + 0.02, 0.013, 0.009);
  sc.skin = 0.2 * radius;
  sc.local_damping = 0.5;
  return sc;
}

struct History {
  std::vector<double> load_force, grip_force;
  double displacement = 0.0;
  std::int64_t load_count = 0, broken = 0;
  std::size_t owned = 0;  ///< spheres this rank owns at the end
};

History run(MPI_Comm comm) {
  MpiHalo halo(comm, DecompositionSettings{});
  System sys;
  build_system(strip(), sys);
  sys.set_halo(&halo);
  sys.settings.local_damping = 0.5;
  sys.prepare();
  sys.settings.dt = 0.5 * sys.critical_timestep();
  sys.install_bonds();
  sys.settings.dt = 0.5 * sys.critical_timestep();
  History h;
  sys.fix_rotation_of_all();
  sys.define_group("grip", Vec3::Constant(-1.0), Vec3(1.5 * radius, 1.0, 1.0));
  h.load_count = sys.define_group("load", Vec3((2 * nx - 1.5) * radius, -1.0, -1.0), Vec3::Constant(1.0));
  sys.set_group_motion("grip", fix_all, Vec3::Zero());
  // A few per cent of strain by the end, well below the bond strain at failure (16 %): no bond
  // breaks, so no tie between equal bonds can let roundoff pick a different failure.
  sys.set_group_motion("load", fix_all, Vec3(0.5, 0.0, 0.0));
  sys.initialize();
  for (std::int64_t n = 0; n < steps; ++n) {
    sys.advance();
    h.load_force.push_back(sys.find_group("load")->force.x());
    h.grip_force.push_back(sys.find_group("grip")->force.x());
  }
  h.displacement = sys.find_group("load")->displacement.x();
  h.broken = sys.stats().bonds_broken;
  h.owned = sys.particles.n_owned;
  return h;
}

TEST(GroupForce, SameOnAnyRankCount) {
  const History ref = run(MPI_COMM_SELF);
  const History par = run(MPI_COMM_WORLD);
  ASSERT_ALL_RANKS(ref.load_count == ny * nz);
  ASSERT_ALL_RANKS(par.load_count == ref.load_count);
  EXPECT_ALL_RANKS(par.displacement == ref.displacement);
  double peak = 0.0, worst = 0.0;
  std::size_t worst_step = 0;
  for (double f : ref.load_force) peak = std::max(peak, std::abs(f));
  ASSERT_ALL_RANKS(peak > 0.0);
  ASSERT_ALL_RANKS(ref.broken == 0 && par.broken == 0);
  // The decomposition did split the strip: every rank owns a part of it.
  EXPECT_ALL_RANKS(par.owned > 0 && (testing::world_size() == 1 || par.owned < ref.owned));
  for (std::size_t k = 0; k < ref.load_force.size(); ++k) {
    const double d = std::abs(par.load_force[k] - ref.load_force[k]);
    if (d > worst) {
      worst = d;
      worst_step = k;
    }
  }
  EXPECT_ALL_RANKS(worst <= 1e-9 * peak);
  // The strip pulls the loading group back (-x) and the grip forward.
  EXPECT_ALL_RANKS(ref.load_force.back() < 0.0);
  EXPECT_ALL_RANKS(ref.grip_force[steps / 2] > 0.0);
  if (testing::world_rank() == 0)
    std::printf("[groups] np=%d: load %lld spheres, peak reaction %.6g N, worst difference %.3g N at step %zu, "
                "bonds broken %lld (reference %lld)\n",
                testing::world_size(), static_cast<long long>(par.load_count), peak, worst, worst_step,
                static_cast<long long>(par.broken), static_cast<long long>(ref.broken));
}

}  // namespace
}  // namespace ballast::mpi
