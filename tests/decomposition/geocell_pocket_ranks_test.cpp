// A geocell pocket built and bonded on any number of ranks is the serial one: every sphere once,
// at the position the generator gives it, and as many bonds as the serial system installs.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

}  // namespace
}  // namespace ballast::mpi
