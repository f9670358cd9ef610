// An elasto-plastic bond that migrates: a bonded pair carried along +x at 2 m/s across the rank
// boundaries and the periodic x face while its upper sphere first pulls away (to 3 u_y, past
// yield) and then comes back (to u_y / 2). Coming back, the bond yields in reverse at
// F_1 - 2 F_y only if its plastic displacement (the back force Q = H u_p) travelled with it; a
// bond that lost it would yield at -F_y. The force must match the one-rank run and the
// closed-form kinematic hardening path of tests/engine/verification/nonlinear_bond_test.cpp:
// F = F_y (1 + 2 h) - 2 F_y - h k (u_y - u) at u < u_y on the way back.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <mpi.h>

#include <cmath>
#include <cstdio>

namespace ballast::mpi {
namespace {

constexpr double radius = 0.01;    // m
constexpr double kbar = 1e11;      // Pa/m
constexpr double sigma_y = 1e6;    // Pa
constexpr double h = 0.2;          // hardening ratio
constexpr double dt = 2e-4;        // s; the spheres are driven
constexpr double box = 1.0;        // m, periodic in x and y
constexpr int pull_steps = 1500;   // to 3 u_y
constexpr int push_steps = 1250;   // back to u_y / 2; 2750 steps carry the pair 1.1 m

const double area = pi * radius * radius;
const double k = kbar * area;
const double f_y = sigma_y * area;
const double u_y = sigma_y / kbar;

spec::Scenario scenario() {
  spec::Scenario sc;
  sc.materials = {spec::Material{"hdpe", 950.0}};
  spec::Contact c;
  c.material_a = c.material_b = "hdpe";
  c.kn = 1e5;
  c.friction = 0.5;
  sc.contacts = {c};
  spec::Bond b;
  b.material_a = b.material_b = "hdpe";
  b.gap = 1e-6;
  b.kn = kbar;
  b.ks = kbar;
  b.tensile_strength = 1e12;
  b.cohesion = 1e12;
  b.same_body_only = false;
  b.yield_stress = sigma_y;
  b.hardening_ratio = h;
  sc.bonds = {b};
  std::vector<spec::ExplicitSphere> spheres(2);
  spheres[0].position = Vec3(0.3, 0.5, 0.5);
  spheres[1].position = Vec3(0.3, 0.5, 0.5 + 2.0 * radius);
  for (auto& s : spheres) {
    s.radius = radius;
    s.fixity = fix_all;
  }
  spec::ParticleSource src;
  src.material = "hdpe";
  src.kind = spec::ExplicitSource{spheres};
  sc.particles = {src};
  sc.domain_lo = Vec3::Zero();
  sc.domain_hi = Vec3::Constant(box);
  sc.periodic = {true, true, false};
  sc.skin = 0.005;
  return sc;
}

/// Sets the velocities of the owned spheres: both carried, sphere 2 also moving along z.
void drive(System& sys, double vz) {
  for (std::size_t i = 0; i < sys.particles.n_owned; ++i)
    sys.particles.v[i] = Vec3(2.0, 0.0, sys.particles.id[i] == 2 ? vz : 0.0);
}

struct BondReading {
  double fn = 0.0;
  int holder = -1;  ///< the rank that evaluates the bond
  int copies = 0;   ///< ranks that evaluate it (must be 1)
};

BondReading read_bond(const System& sys, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  double fn = 0.0;
  int mine = 0;
  for (std::size_t q = 0; q < sys.bonds.size(); ++q)
    if (!sys.bonds.broken[q] && sys.bonds.ia[q] >= 0 &&
        static_cast<std::size_t>(sys.bonds.ia[q]) < sys.particles.n_owned) {
      fn += sys.bonds.state[q].fn;
      ++mine;
    }
  BondReading out;
  MPI_Allreduce(&fn, &out.fn, 1, MPI_DOUBLE, MPI_SUM, comm);
  MPI_Allreduce(&mine, &out.copies, 1, MPI_INT, MPI_SUM, comm);
  const int candidate = mine > 0 ? rank : -1;
  MPI_Allreduce(&candidate, &out.holder, 1, MPI_INT, MPI_MAX, comm);
  return out;
}

/// Runs the path; returns the bond force after each block of 50 steps and counts holder changes.
std::vector<double> run(MPI_Comm comm, int& holder_changes, int& bad_copies) {
  // Ranks in slabs along x, the direction the pair is carried, so that it changes rank. With two
  // spheres in one cell, bisection leaves the first slab of cells to rank 0; cutoff-wide cells
  // keep the pair there for ~60 steps, longer than the 50-step samples that find its holder.
  DecompositionSettings settings;
  settings.cut_axes = {true, false, false};
  settings.cells_per_cutoff = 1;
  MpiHalo halo(comm, settings);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = dt;
  sys.install_bonds();
  sys.initialize();
  std::vector<double> forces;
  int last = -1;
  holder_changes = 0;
  bad_copies = 0;
  const double vs = 3.0 * u_y / (pull_steps * dt);
  for (int s = 0; s < pull_steps + push_steps; s += 50) {
    drive(sys, s < pull_steps ? vs : -vs);
    sys.run(50);
    const BondReading b = read_bond(sys, comm);
    if (b.copies != 1) ++bad_copies;
    if (last >= 0 && b.holder != last) ++holder_changes;
    last = b.holder;
    forces.push_back(b.fn);
  }
  return forces;
}

TEST(PlasticBondMigration, BackForceTravelsWithTheBond) {
  int changes_one = 0, bad_one = 0, changes = 0, bad = 0;
  const std::vector<double> reference = run(MPI_COMM_SELF, changes_one, bad_one);
  const std::vector<double> many = run(MPI_COMM_WORLD, changes, bad);
  ASSERT_ALL_RANKS(many.size() == reference.size());
  double worst = 0.0;
  for (std::size_t s = 0; s < many.size(); ++s) worst = std::max(worst, std::abs(many[s] - reference[s]) / f_y);
  // End of the path: u = u_y / 2 on the reverse hardening line.
  const double f1 = f_y * (1.0 + 2.0 * h);
  const double expected = f1 - 2.0 * f_y - h * k * (u_y - 0.5 * u_y);
  const double end = many.back();
  EXPECT_ALL_RANKS(bad == 0);
  EXPECT_ALL_RANKS(worst <= 1e-12);
  EXPECT_ALL_RANKS(std::abs(end - expected) <= 1e-6 * f_y);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size >= 2) {
    EXPECT_ALL_RANKS(changes > 0);  // the bond did change rank
  }
  if (testing::world_rank() == 0)
    std::printf("[plastic bond] np=%d final force %.9g N (closed form %.9g); vs 1 rank max |dF| / F_y %.3e; "
                "bond changed rank %d times\n",
                size, end, expected, worst, changes);
}

}  // namespace
}  // namespace ballast::mpi
