// A geocell pocket built and bonded on any number of ranks is the serial one: every sphere once,
// at the position the generator gives it, and as many bonds as the serial system installs.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "io/geocell_log.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ballast::mpi {
namespace {

// A small pocket (80 x 50 x 12 mm, about 1,300 spheres) with the seed's wall and junction.
spec::GeocellPocketSource small_pocket() {
  spec::GeocellPocketSource g;
  g.junction_material = "seam";
  g.center = Vec3(0.05, 0.035, 0.0);
  g.length = 0.08;
  g.width = 0.05;
  g.height = 0.012;
  g.sphere_radius = 1.0e-3;
  g.wall_thickness = 2.1e-3;
  g.junction_length = 10.5e-3;
  g.junction_thickness = 4.0e-3;
  return g;
}

spec::Scenario scenario() {
  spec::Scenario sc;
  sc.domain_lo = Vec3(0.0, 0.0, -0.005);
  sc.domain_hi = Vec3(0.1, 0.07, 0.02);
  sc.materials = {{"wall", 950.0}, {"seam", 950.0}};
  const std::pair<const char*, const char*> pairs[] = {{"wall", "wall"}, {"wall", "seam"}, {"seam", "seam"}};
  for (const auto& [ma, mb] : pairs) {
    spec::Contact c;
    c.material_a = ma;
    c.material_b = mb;
    c.emod = 1.5e6;
    c.friction = 0.18;
    sc.contacts.push_back(c);
    spec::Bond b;
    b.material_a = ma;
    b.material_b = mb;
    b.emod = 5.3e7;
    b.tensile_strength = 8.7e6;
    b.cohesion = 3.98e7;
    sc.bonds.push_back(b);
  }
  spec::ParticleSource src;
  src.material = "wall";
  src.kind = small_pocket();
  sc.particles = {src};
  return sc;
}

TEST(GeocellPocketRanks, EverySphereOnceAndTheSerialBonds) {
  System serial;
  build_system(scenario(), serial);
  serial.settings.dt = 1e-7;
  const std::int64_t serial_bonds = serial.install_bonds();

  MpiHalo halo(MPI_COMM_WORLD);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = 1e-7;
  const std::int64_t bonds = sys.install_bonds();
  EXPECT_ALL_RANKS(bonds == serial_bonds);
  EXPECT_ALL_RANKS(serial_bonds > 0);

  const auto all = testing::gather_owned(sys.particles, MPI_COMM_WORLD);
  ASSERT_ALL_RANKS(all.size() == serial.particles.n_owned);
  // The serial spheres by ID (a rebuild may have reordered them), against the sorted gather.
  std::vector<std::size_t> order(serial.particles.n_owned);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return serial.particles.id[i] < serial.particles.id[j]; });
  bool same = true;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::size_t i = order[k];
    same = same && all[k].id == serial.particles.id[i];
    for (int c = 0; c < 3; ++c) same = same && all[k].x[c] == serial.particles.x[i][c];
  }
  EXPECT_ALL_RANKS(same);
}

// Every sphere moving away from the pocket's centre at 200 /s stretches every bond, and some
// spheres change rank on the way: geocell.csv's strain, reduced over the ranks, is the serial one.
TEST(GeocellPocketRanks, TheStrainOfAStretchedPocketIsTheSerialOne) {
  const Vec3 center = small_pocket().center;
  auto stretch = [&](System& s) {
    s.settings.dt = 1e-7;
    s.install_bonds();
    for (std::size_t i = 0; i < s.particles.n_owned; ++i) s.particles.v[i] = 200.0 * (s.particles.x[i] - center);
    s.run(50);
  };
  System serial;
  build_system(scenario(), serial);
  stretch(serial);
  MpiHalo halo(MPI_COMM_WORLD);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  stretch(sys);

  const std::vector<bool> geocell = {true, true};
  const io::report::GeocellStrain want = io::live_geocell_strain(serial, geocell);
  const io::report::GeocellStrain got = io::live_geocell_strain(sys, geocell);
  EXPECT_ALL_RANKS(want.bonds_intact > 1000 && want.bonds_broken == 0);
  EXPECT_ALL_RANKS(want.in_tension == want.bonds_intact);
  EXPECT_ALL_RANKS(want.mean_tensile_strain > 1e-4);
  EXPECT_ALL_RANKS(got.spheres == want.spheres);
  EXPECT_ALL_RANKS(got.bonds_intact == want.bonds_intact && got.bonds_broken == want.bonds_broken);
  EXPECT_ALL_RANKS(got.in_tension == want.in_tension);
  EXPECT_ALL_RANKS(std::abs(got.mean_tensile_strain - want.mean_tensile_strain) <= 1e-9 * want.mean_tensile_strain);
  EXPECT_ALL_RANKS(std::abs(got.max_strain - want.max_strain) <= 1e-9 * want.max_strain);
}

}  // namespace
}  // namespace ballast::mpi
