// Domain::delete_outside across ranks: a bonded strip straddling the rank cut flies out of the
// top of the box, its right end first, so spheres are deleted on one rank while the bonds to them
// are kept by the other (a bond lives with its lower-ID sphere). After every stretch of the flight
// the decomposed run has deleted the same spheres and bonds as a one-rank reference, and it never
// finds a bond whose sphere is missing.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace ballast::mpi {
namespace {

constexpr double radius = 0.005;  // m
constexpr double spacing = 2.0 * radius;
constexpr int length = 40;  // spheres along x

spec::Scenario scenario() {
  spec::Scenario sc;
  sc.materials = {spec::Material{"rock", 2600.0}};
  spec::Contact c;
  c.material_a = c.material_b = "rock";
  c.kn = 1e5;
  c.ks = 5e4;
  c.friction = 0.5;
  sc.contacts = {c};
  spec::Bond b;
  b.material_a = b.material_b = "rock";
  b.gap = 0.1 * radius;
  b.kn = 1e10;
  b.ks = 5e9;
  b.tensile_strength = 1e9;  // a rigid flight loads no bond; none may fail
  b.cohesion = 1e9;
  b.same_body_only = true;
  sc.bonds = {b};
  // A 40 x 2 strip along x, rising 0.5 mm per sphere to the right, all flying up at 1 m/s.
  std::vector<spec::ExplicitSphere> spheres;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < length; ++i) {
      spec::ExplicitSphere e;
      e.position = Vec3(0.005 + spacing * i, 0.005 + spacing * j, 0.05 + 5e-4 * i);
      e.radius = radius;
      e.body = 1;
      e.velocity = Vec3(0.0, 0.0, 1.0);
      spheres.push_back(e);
    }
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = spec::ExplicitSource{spheres};
  sc.particles = {src};
  sc.domain_lo = Vec3(0.0, 0.0, 0.0);
  sc.domain_hi = Vec3(0.4, 0.02, 0.1);
  sc.delete_outside = true;
  sc.skin = 0.2 * radius;
  return sc;
}

struct Count {
  std::int64_t spheres = 0, lost = 0, lost_bonds = 0, bonds_intact = 0, bonds_broken = 0;
  friend bool operator==(const Count&, const Count&) = default;
};

/// Bonds whose second sphere is a ghost here (kept by this rank, the sphere owned by another).
std::int64_t cross_rank_bonds(const System& sys) {
  std::int64_t n = 0;
  for (std::size_t k = 0; k < sys.bonds.size(); ++k)
    n += sys.bonds.ib[k] >= static_cast<std::int64_t>(sys.particles.n_owned) ? 1 : 0;
  return sys.reducer().sum(n);
}

/// The counts after each of `stretches` flights of 2,000 steps (2 mm each); `crossing` gets the
/// cross-rank bonds just before the first sphere is deleted.
std::vector<Count> fly(MPI_Comm comm, int stretches, std::int64_t& crossing) {
  MpiHalo halo(comm, DecompositionSettings{});
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = 1e-6;
  sys.install_bonds();
  sys.initialize();
  std::vector<Count> out;
  for (int s = 0; s < stretches; ++s) {
    if (sys.lost_spheres() == 0) crossing = cross_rank_bonds(sys);
    sys.run(2000);
    const SystemStats st = sys.stats();
    out.push_back({st.spheres, sys.lost_spheres(), sys.lost_bonds(), st.bonds_intact, st.bonds_broken});
  }
  return out;
}

TEST(DeleteOutsideRanks, SameSpheresAndBondsGoOnEveryDecomposition) {
  // z rises 19.5 mm along the strip; the top is 50 mm above its left end: the right end leaves
  // after ~30 mm of flight, the left end after ~50 mm.
  constexpr int stretches = 28;
  std::int64_t crossing_ref = 0, crossing = 0;
  const std::vector<Count> ref = fly(MPI_COMM_SELF, stretches, crossing_ref);
  const std::vector<Count> par = fly(MPI_COMM_WORLD, stretches, crossing);
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // On 2 or more ranks the strip straddles a cut while its spheres are deleted.
  if (size >= 2) {
    EXPECT_ALL_RANKS(crossing > 0);
  }
  // The reference: 80 spheres and 118 bonds (39 x 2 along, 40 across); some but not all gone
  // halfway, all gone at the end, none failed.
  ASSERT_ALL_RANKS(ref.front().spheres == 80 && ref.front().bonds_intact == 118);
  const Count& half = ref[stretches * 2 / 3];
  EXPECT_ALL_RANKS(half.lost > 0 && half.lost < 80);
  EXPECT_ALL_RANKS(ref.back().lost == 80 && ref.back().spheres == 0 && ref.back().lost_bonds == 118);
  bool same = true;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    EXPECT_ALL_RANKS(ref[k].bonds_broken == 0);
    same = same && par[k] == ref[k];
  }
  EXPECT_ALL_RANKS(same);
}

}  // namespace
}  // namespace ballast::mpi
