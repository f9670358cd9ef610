// Bonded bodies pulled to failure across rank boundaries: which bonds break, and at which step,
// must not depend on the decomposition. A bonded cluster (a block on a cubic lattice) and a
// geocell-like strip (a long thin lattice) straddle the middle of the box, where the cuts fall at
// 2 to 4 ranks, and their end layers are grips driven apart at a constant speed.
//
// The reference runs on every rank with MpiHalo(MPI_COMM_SELF) before the decomposed run. The
// runs differ only in floating-point summation order (reverse-communicated ghost forces), so the
// stresses differ by a few ulps. Bond strengths vary from bond to bond (a fixed hash of the two
// IDs, up to +50 %), so no two bonds of a cross-section reach their strength together and the
// failure order is set by the strengths, not by roundoff; the load rises by ~1e-3 of a
// strength per step, so a roundoff difference of ~1e-13 cannot move a failure to another step.
// The break steps are therefore compared exactly.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <tuple>

namespace ballast::mpi {
namespace {

constexpr double radius = 0.005;       // m
constexpr double spacing = 2.0 * radius;  // touching spheres
constexpr double dt = 5e-6;            // s; ~0.3 of the critical step of the bond springs
constexpr double sigma_c = 2e5;        // Pa, weakest bond
constexpr std::int64_t steps = 4000;

/// A bond failure as compared between runs.
struct Break {
  ParticleId a = 0, b = 0;
  std::int64_t step = 0;
  BodyId body = -1;
  friend bool operator==(const Break&, const Break&) = default;
};

/// Strength factor of bond (a, b) in [1, 1.5): a fixed integer hash of the IDs, the same on
/// every decomposition.
double strength_factor(ParticleId a, ParticleId b) {
  const auto h = (static_cast<std::uint64_t>(a) * 2654435761ULL) ^ (static_cast<std::uint64_t>(b) * 40503ULL + 97ULL);
  return 1.0 + 0.5 * static_cast<double>(h % 100003ULL) / 100003.0;
}

/// Adds an nx x ny x nz block of touching spheres of body `body` from `lo` (first sphere centre);
/// the x-end layers are grips moving apart along x at `pull_speed` each.
void add_block(std::vector<spec::ExplicitSphere>& out, const Vec3& lo, int nx, int ny, int nz, BodyId body,
               double pull_speed) {
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        spec::ExplicitSphere e;
        e.position = lo + spacing * Vec3(i, j, k);
        e.radius = radius;
        e.body = body;
        if (i == 0 || i == nx - 1) {
          e.fixity = fix_all;
          e.velocity = Vec3((i == 0 ? -1.0 : 1.0) * pull_speed, 0.0, 0.0);
        }
        out.push_back(e);
      }
}

spec::Scenario scenario() {
  spec::Scenario sc;
  sc.materials = {spec::Material{"rock", 2600.0}};
  spec::Contact c;
  c.material_a = c.material_b = "rock";
  c.kn = 1e5;
  c.ks = 5e4;
  c.friction = 0.5;
  c.damping_normal = 0.2;
  sc.contacts = {c};
  spec::Bond b;
  b.material_a = b.material_b = "rock";
  b.gap = 0.1 * radius;
  b.kn = 1e10;  // Pa/m
  b.ks = 5e9;
  b.tensile_strength = sigma_c;
  b.cohesion = 10.0 * sigma_c;  // tension governs; shear only if something goes badly wrong
  b.friction_angle = 0.5;
  b.same_body_only = true;
  sc.bonds = {b};
  std::vector<spec::ExplicitSphere> spheres;
  // Grip speeds in proportion to the bonds in series (11 and 39), so both bodies strain alike
  // (~2e-6 of a spacing per step per bond) and fail within the run.
  add_block(spheres, Vec3(0.145, 0.0, 0.0), 12, 5, 5, 1, 0.01);           // cluster: 300 spheres
  add_block(spheres, Vec3(0.005, 0.0, 0.08), 40, 3, 1, 2, 0.01 * 39 / 11);  // strip: 120 spheres
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = spec::ExplicitSource{spheres};
  sc.particles = {src};
  sc.domain_lo = Vec3(-0.05, -0.05, -0.05);
  sc.domain_hi = Vec3(0.45, 0.1, 0.15);
  sc.skin = 0.2 * radius;
  return sc;
}

struct Outcome {
  std::vector<Break> breaks;  ///< every rank's, sorted by (step, a, b)
  std::int64_t installed = 0;
  std::int64_t cross_rank_bonds = 0;  ///< bonds whose partner was a ghost, summed over steps
  SystemStats stats;
};

Outcome run(MPI_Comm comm, PartitionMethod method) {
  DecompositionSettings settings;
  settings.method = method;
  MpiHalo halo(comm, settings);
  System sys;
  build_system(scenario(), sys);
  sys.set_halo(&halo);
  sys.settings.dt = dt;
  Outcome out;
  out.installed = sys.install_bonds();
  // Each rank holds the bonds of its spheres; the hash gives every copy the same strength.
  for (std::size_t k = 0; k < sys.bonds.size(); ++k) {
    const BondSection& s = sys.bonds.section[k];
    sys.bonds.section[k] = BondSection::make(s.radius, s.kn, s.ks, s.sigma_c * strength_factor(sys.bonds.a[k], sys.bonds.b[k]),
                                             s.cohesion, s.tan_phi, s.beta);
  }
  sys.initialize();
  for (std::int64_t n = 0; n < steps; n += 100) {
    sys.run(100);
    for (std::size_t k = 0; k < sys.bonds.size(); ++k)
      if (!sys.bonds.broken[k] && sys.bonds.ib[k] >= static_cast<std::int64_t>(sys.particles.n_owned))
        ++out.cross_rank_bonds;
  }
  out.cross_rank_bonds = sys.reducer().sum(out.cross_rank_bonds);
  std::vector<Break> local;
  for (const BreakEvent& e : sys.bonds.breaks) local.push_back(Break{e.a, e.b, e.step, e.body});
  out.breaks = testing::allgather(std::span<const Break>(local), comm);
  std::sort(out.breaks.begin(), out.breaks.end(),
            [](const Break& x, const Break& y) { return std::tie(x.step, x.a, x.b) < std::tie(y.step, y.a, y.b); });
  out.stats = sys.stats();
  return out;
}

void check_against_reference(PartitionMethod method, const char* name) {
  const Outcome ref = run(MPI_COMM_SELF, PartitionMethod::bisection);
  const Outcome par = run(MPI_COMM_WORLD, method);

  // The reference itself: bonds did break, but not all (the loading is not a blow-up).
  // Bonds of a touching cubic lattice nx x ny x nz: (nx-1) ny nz + nx (ny-1) nz + nx ny (nz-1).
  constexpr std::int64_t cluster_bonds = 11 * 5 * 5 + 12 * 4 * 5 + 12 * 5 * 4;  // 755
  constexpr std::int64_t strip_bonds = 39 * 3 * 1 + 40 * 2 * 1;                 // 197
  ASSERT_ALL_RANKS(ref.installed == cluster_bonds + strip_bonds);
  // The reference: both bodies failed through a cross-section at least (25 bonds in the
  // cluster, 3 in the strip), but not everything broke (the loading is not a blow-up).
  std::int64_t cluster_breaks = 0, strip_breaks = 0;
  for (const Break& b : ref.breaks) (b.body == 1 ? cluster_breaks : strip_breaks) += 1;
  EXPECT_ALL_RANKS(cluster_breaks >= 25);
  EXPECT_ALL_RANKS(strip_breaks >= 3);
  EXPECT_ALL_RANKS(static_cast<std::int64_t>(ref.breaks.size()) < ref.installed);

  // Conservation on the decomposed run.
  EXPECT_ALL_RANKS(par.stats.spheres == 420);
  EXPECT_ALL_RANKS(par.installed == ref.installed);
  EXPECT_ALL_RANKS(par.stats.bonds_intact + par.stats.bonds_broken == par.installed);
  EXPECT_ALL_RANKS(par.stats.bonds_broken == static_cast<std::int64_t>(par.breaks.size()));
  EXPECT_ALL_RANKS(ref.stats.bonds_broken == static_cast<std::int64_t>(ref.breaks.size()));

  // Identical failures: same pairs, same steps.
  std::size_t first_difference = 0;
  while (first_difference < std::min(ref.breaks.size(), par.breaks.size()) &&
         ref.breaks[first_difference] == par.breaks[first_difference])
    ++first_difference;
  EXPECT_ALL_RANKS(par.breaks.size() == ref.breaks.size());
  EXPECT_ALL_RANKS(first_difference == ref.breaks.size());
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // The bodies did straddle a rank boundary: some bonds were evaluated with a ghost partner.
  if (size >= 2) {
    EXPECT_ALL_RANKS(par.cross_rank_bonds > 0);
  }
  if (rank == 0) {
    std::printf("[bonds] np=%d %s: installed %lld, broken %zu (reference %zu: cluster %lld, strip %lld), first at step "
                "%lld, last at %lld, identical prefix %zu, cross-rank bond samples %lld\n",
                size, name, static_cast<long long>(par.installed), par.breaks.size(), ref.breaks.size(),
                static_cast<long long>(cluster_breaks), static_cast<long long>(strip_breaks),
                ref.breaks.empty() ? -1LL : static_cast<long long>(ref.breaks.front().step),
                ref.breaks.empty() ? -1LL : static_cast<long long>(ref.breaks.back().step), first_difference,
                static_cast<long long>(par.cross_rank_bonds));
    if (first_difference < std::min(ref.breaks.size(), par.breaks.size())) {
      const Break& r = ref.breaks[first_difference];
      const Break& q = par.breaks[first_difference];
      std::printf("[bonds] first difference: reference (%lld,%lld)@%lld, decomposed (%lld,%lld)@%lld\n",
                  static_cast<long long>(r.a), static_cast<long long>(r.b), static_cast<long long>(r.step),
                  static_cast<long long>(q.a), static_cast<long long>(q.b), static_cast<long long>(q.step));
    }
  }
}

TEST(BondedFailure, SameBondsBreakAtTheSameStepsWithBisection) {
  check_against_reference(PartitionMethod::bisection, "bisection");
}

TEST(BondedFailure, SameBondsBreakAtTheSameStepsWithMetis) { check_against_reference(PartitionMethod::metis, "metis"); }

}  // namespace
}  // namespace ballast::mpi
