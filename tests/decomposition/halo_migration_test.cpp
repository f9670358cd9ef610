// Migration and ghosts of the MPI halo with hand-placed spheres whose motion is prescribed
// (fixity fix_all, no gravity), so where every sphere must be is known exactly without the
// engine: a sphere must exist once globally at x0 + v t (wrapped on the periodic axes), be owned
// by the rank whose cells hold it, and appear as a ghost wherever it is within the ghost cutoff
// of another rank's cells or of a periodic face. A shear-loaded contact pair that migrates must
// keep its shear force, because its contact history travels with the lower-ID sphere.
#include "decomposition/mpi_halo.hpp"
#include "engine/scenario/builder.hpp"
#include "tests/decomposition/gather.hpp"
#include "tests/decomposition/mpi_expect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <utility>

namespace ballast::mpi {
namespace {

using testing::world_rank;
using testing::world_size;

using testing::gather_owned;
using testing::SphereSample;

constexpr double radius = 0.01;  // m, of the contact pair
constexpr double skin = 0.005;   // m, of the contact pair
// The 26 driven spheres are smaller so that none meets another's periodic image in the run.
constexpr double small_radius = 0.004;
constexpr double small_skin = 0.002;
// The halo's ghost cutoff by its definition (2 r_max + skin, no bonds), not read from the engine.
constexpr double ghost_cutoff = 2.0 * small_radius + small_skin;
constexpr double box = 1.0;   // m, periodic in x and y, open in z
constexpr double dt = 2e-4;   // s; the spheres are driven, so any step is stable


spec::Scenario scenario(const std::vector<spec::ExplicitSphere>& spheres, double sphere_skin) {
  spec::Scenario sc;
  sc.materials = {spec::Material{"rock", 2600.0}};
  spec::Contact c;
  c.material_a = c.material_b = "rock";
  c.kn = 1e5;
  c.ks = 1e4;
  c.friction = 1.0;
  sc.contacts = {c};
  sc.domain_lo = Vec3::Zero();
  sc.domain_hi = Vec3::Constant(box);
  sc.periodic = {true, true, false};
  sc.skin = sphere_skin;
  spec::ParticleSource src;
  src.material = "rock";
  src.kind = spec::ExplicitSource{spheres};
  sc.particles = {src};
  return sc;
}

/// Bisection pinned to x at 2 ranks and to x and y beyond: the run below needs rank boundaries
/// its spheres cross, and a balance-driven cut of 26 spheres could fall anywhere.
DecompositionSettings pinned_cuts(MPI_Comm comm) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  DecompositionSettings settings;
  settings.cut_axes = {true, size > 2, false};
  return settings;
}

/// A system with its halo (the halo must outlive every use of the system).
struct Model {
  explicit Model(const spec::Scenario& sc, MPI_Comm comm) : halo(comm, pinned_cuts(comm)) {
    build_system(sc, sys);
    sys.set_halo(&halo);
    sys.settings.dt = dt;
    sys.initialize();
  }
  MpiHalo halo;
  System sys;
};

/// Forces an exchange in the next step. advance() drifts before it rebuilds, so afterwards the
/// owned positions are exactly those the exchange wrapped and the ghosts were built from.
void step_with_exchange(System& sys) {
  sys.request_rebuild();
  sys.advance();
}

/// x wrapped into [0, box) on x and y the way a periodic box must wrap it.
Vec3 wrapped(Vec3 x) {
  for (int k = 0; k < 2; ++k) {
    while (x[k] >= box) x[k] -= box;
    while (x[k] < 0.0) x[k] += box;
  }
  return x;
}

/// Distance from x to cell c of the partition; outer cells of the open z axis reach to infinity.
double distance_to_cell(const CellPartition& part, const std::array<int, 3>& c, const Vec3& x) {
  const Vec3 size = part.cell_size();
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    double lo = c[static_cast<std::size_t>(k)] * size[k];
    double hi = lo + size[k];
    if (k == 2 && c[2] == 0) lo = -INFINITY;
    if (k == 2 && c[2] == part.dims()[2] - 1) hi = INFINITY;
    const double gap = x[k] < lo ? lo - x[k] : (x[k] > hi ? x[k] - hi : 0.0);
    d2 += gap * gap;
  }
  return std::sqrt(d2);
}

/// Whether x is within the ghost cutoff of a cell this rank owns.
bool near_my_cells(const CellPartition& part, const Vec3& x, int me) {
  std::array<int, 3> lo{}, hi{};
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const int last = part.dims()[kk] - 1;
    lo[kk] = std::clamp(static_cast<int>(std::floor((x[k] - ghost_cutoff) / part.cell_size()[k])), 0, last);
    hi[kk] = std::clamp(static_cast<int>(std::floor((x[k] + ghost_cutoff) / part.cell_size()[k])), 0, last);
  }
  for (int cz = lo[2]; cz <= hi[2]; ++cz)
    for (int cy = lo[1]; cy <= hi[1]; ++cy)
      for (int cx = lo[0]; cx <= hi[0]; ++cx) {
        if (part.owner(part.index(cx, cy, cz)) != me) continue;
        // 1e-9 m below the cutoff: a sphere exactly one cell from a cell is at distance
        // cutoff, and roundoff in the cell bounds must not decide whether it needs a ghost.
        if (distance_to_cell(part, {cx, cy, cz}, x) < ghost_cutoff - 1e-9) return true;
      }
  return false;
}

/// Checks this rank's ghosts against the gathered owned spheres; returns the number of problems.
/// Required: every image (periodic shifts in x, y) of every sphere within the cutoff of this
/// rank's cells, other than the owned original itself. Allowed: only exact images, no duplicates.
int check_ghosts(const Particles& p, const CellPartition& part, const std::vector<SphereSample>& all, int me,
                 std::int64_t& required_count) {
  int problems = 0;
  std::set<std::pair<ParticleId, std::pair<int, int>>> present;
  for (std::size_t g = p.n_owned; g < p.size(); ++g) {
    const auto owner = std::lower_bound(all.begin(), all.end(), p.id[g],
                                        [](const SphereSample& s, ParticleId id) { return s.id < id; });
    bool matched = false;
    for (int m = -1; m <= 1 && !matched && owner != all.end(); ++m)
      for (int n = -1; n <= 1 && !matched; ++n) {
        const Vec3 image = Vec3(owner->x[0], owner->x[1], owner->x[2]) + Vec3(m * box, n * box, 0.0);
        if ((p.x[g] - image).cwiseAbs().maxCoeff() > 1e-12) continue;
        matched = true;
        if (!present.insert({p.id[g], {m, n}}).second) ++problems;  // the same image twice
      }
    if (!matched) ++problems;  // a ghost that is no image of any sphere
  }
  for (const SphereSample& s : all) {
    for (int m = -1; m <= 1; ++m)
      for (int n = -1; n <= 1; ++n) {
        if (s.rank == me && m == 0 && n == 0) continue;
        const Vec3 image = Vec3(s.x[0], s.x[1], s.x[2]) + Vec3(m * box, n * box, 0.0);
        if (!near_my_cells(part, image, me)) continue;
        ++required_count;
        if (present.count({s.id, {m, n}}) == 0) ++problems;
      }
  }
  return problems;
}

// 26 spheres leave the box centre along every face, edge and corner direction of a cell (the
// 26 neighbours of the 3 x 3 x 3 stencil) at slightly different speeds and, in the x-y plane,
// in different z lanes, so none meets another or another's periodic image during the run
// (checked: no contact ever). They travel more than
// half the box along each axis they move on, so each crosses the periodic faces in x and y, the
// open z faces of the box, and at 2 or more ranks the subdomain boundaries: at 2 ranks the cut
// is a plane in x, so every sphere with an x velocity crosses it or the periodic x face, which
// is also a rank boundary; at 4 ranks the corner directions pass the corner where cuts meet.
TEST(HaloMigration, DrivenSpheresExistOnceAtTheirExactPositionAndAreGhostedWhereNeeded) {
  const int me = world_rank();
  std::vector<spec::ExplicitSphere> spheres;
  std::vector<Vec3> x0, v;
  const Vec3 centre = Vec3::Constant(0.5 * box);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const Vec3 u = Vec3(dx, dy, dz).normalized();
        const double speed = 2.2 + 0.047 * static_cast<double>(spheres.size());
        spec::ExplicitSphere e;
        // Opposite directions in the x-y plane would meet head-on at a periodic face (both travel
        // half the box); different z lanes keep them apart.
        e.position = centre + 0.12 * u + Vec3(0.0, 0.0, dz == 0 ? 0.02 * (dx + 3 * dy) : 0.0);
        e.radius = small_radius;
        e.velocity = speed * u;
        e.fixity = fix_all;
        spheres.push_back(e);
        x0.push_back(e.position);
        v.push_back(e.velocity);
      }
  const auto n_spheres = static_cast<std::int64_t>(spheres.size());
  Model model(scenario(spheres, small_skin), MPI_COMM_WORLD);
  System& sys = model.sys;

  constexpr int samples = 120;
  constexpr int steps_between = 15;  // plus the exchange step: 1920 steps, 0.384 s, >= 0.84 m
  std::vector<int> last_owner(spheres.size(), -1);
  std::vector<int> owner_changes(spheres.size(), 0);
  int ghost_problems = 0, position_problems = 0, owner_problems = 0;
  std::int64_t required = 0, max_contacts = 0;
  double worst = 0.0;
  for (int s = 0; s < samples; ++s) {
    sys.run(steps_between);
    step_with_exchange(sys);
    const std::vector<SphereSample> all = gather_owned(sys.particles, MPI_COMM_WORLD);
    ASSERT_ALL_RANKS(static_cast<std::int64_t>(all.size()) == n_spheres);
    ASSERT_ALL_RANKS(sys.stats().spheres == n_spheres);
    max_contacts = std::max(max_contacts, sys.stats().contacts);
    const double t = static_cast<double>(sys.step) * dt;
    for (std::size_t k = 0; k < all.size(); ++k) {
      // IDs are 1..26 in creation order, so sorted entry k must be sphere k exactly once.
      ASSERT_ALL_RANKS(all[k].id == static_cast<ParticleId>(k + 1));
      const Vec3 expect = wrapped(x0[k] + v[k] * t);
      const Vec3 got(all[k].x[0], all[k].x[1], all[k].x[2]);
      const double err = (got - expect).cwiseAbs().maxCoeff();
      worst = std::max(worst, err);
      if (err > 1e-12) ++position_problems;
      // The owner is the rank of the cell that holds the sphere.
      if (model.halo.partition().rank_of(got) != all[k].rank) ++owner_problems;
      if (last_owner[k] >= 0 && last_owner[k] != all[k].rank) ++owner_changes[k];
      last_owner[k] = all[k].rank;
    }
    ghost_problems += check_ghosts(sys.particles, model.halo.partition(), all, me, required);
  }
  EXPECT_ALL_RANKS(max_contacts == 0);  // the set-up is contact-free, else positions would differ
  EXPECT_ALL_RANKS(position_problems == 0);
  EXPECT_ALL_RANKS(owner_problems == 0);
  EXPECT_ALL_RANKS(ghost_problems == 0);
  required = sys.reducer().sum(required);
  EXPECT_ALL_RANKS(required > 0);  // periodic images alone need ghosts at any rank count
  int changes = 0, x_movers_without_change = 0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    changes += owner_changes[k];
    if (v[k].x() != 0.0 && owner_changes[k] == 0) ++x_movers_without_change;
  }
  if (world_size() >= 2) {
    EXPECT_ALL_RANKS(changes > 0);
  }
  if (world_size() == 2) {
    EXPECT_ALL_RANKS(x_movers_without_change == 0);
  }
  if (me == 0) {
    std::printf("[halo] np=%d worst |x - (x0 + v t)| = %.3e (tol 1e-12), owner changes %d, "
                "required ghosts checked %lld, migrated here %lld\n",
                world_size(), worst, changes, static_cast<long long>(required),
                static_cast<long long>(model.halo.stats().migrated));
  }
}

// A sphere just below the low periodic face wraps to lo - 1e-17 + L, which rounds to exactly hi:
// the same point as lo, but if stored as hi the sphere is owned and imaged as one of cell 0 while
// sitting a box length away from it, and its contacts across the periodic face are lost (they
// were, before the fix in MpiHalo::exchange). Sphere 2 near hi and sphere 3 near lo are each
// 0.015 m from it (overlap 5 mm): both contacts must be found, and its images must be where the
// cells near hi (other ranks' or its own) need them. Checked right after the first exchange.
TEST(HaloMigration, SphereWrappedOntoTheUpperPeriodicFaceKeepsItsContactsAndGhosts) {
  std::vector<spec::ExplicitSphere> spheres(3);
  spheres[0].position = Vec3(-1e-17, 0.5, 0.5);
  spheres[1].position = Vec3(box - 0.015, 0.5, 0.5);
  spheres[2].position = Vec3(0.015, 0.5, 0.5);
  for (auto& e : spheres) {
    e.radius = 0.01;
    e.fixity = fix_all;
  }
  ASSERT_EQ(-1e-17 + box, box);  // the premise: wrapping rounds onto the upper face
  Model model(scenario(spheres, small_skin), MPI_COMM_WORLD);
  const auto all = gather_owned(model.sys.particles, MPI_COMM_WORLD);
  ASSERT_ALL_RANKS(all.size() == 3);
  EXPECT_ALL_RANKS(all[0].x[0] >= 0.0 && all[0].x[0] < box);  // stored inside [lo, hi)
  EXPECT_ALL_RANKS(model.sys.stats().contacts == 2);
  std::int64_t required = 0;
  EXPECT_ALL_RANKS(check_ghosts(model.sys.particles, model.halo.partition(), all, world_rank(), required) == 0);
  // Sphere 1 at x = 0 must be imaged at x = box on every rank owning cells next to that point
  // (sphere 2's rank among them); check_ghosts covers it too, this names the case.
  const Particles& p = model.sys.particles;
  const bool needs_high_image = near_my_cells(model.halo.partition(), Vec3(box, 0.5, 0.5), world_rank());
  bool has_high_image = false;
  for (std::size_t g = p.n_owned; g < p.size(); ++g)
    has_high_image = has_high_image || (p.id[g] == 1 && std::abs(p.x[g][0] - box) <= 1e-12);
  EXPECT_ALL_RANKS(!needs_high_image || has_high_image);
}

/// Shear force of the contact (1, 2) and the rank holding its history (-1 if none does).
std::pair<Vec3, int> pair_shear(const System& sys, MPI_Comm comm) {
  ContactHistory h(3);
  sys.save_contact_history(h);
  double values[4] = {0.0, 0.0, 0.0, 0.0};
  double found[3] = {0.0, 0.0, 0.0};
  if (h.size() > 0 && h.load(ContactKey{1, 2, 0}, std::span<double>(found, 3))) {
    int r = 0;
    MPI_Comm_rank(comm, &r);
    values[0] = found[0];
    values[1] = found[1];
    values[2] = found[2];
    values[3] = 1.0 + r;
  }
  // Exactly one rank holds it, so the sum is that rank's value (adding zeros is exact).
  MPI_Allreduce(MPI_IN_PLACE, values, 4, MPI_DOUBLE, MPI_SUM, comm);
  return {Vec3(values[0], values[1], values[2]), static_cast<int>(values[3]) - 1};
}

// Sphere 1 and sphere 2 touch (overlap 1 mm) along a normal tilted 45 degrees in x-z, both are
// carried along +x at 2 m/s across the rank boundaries and the periodic x face, and sphere 2
// slides in y at 5 mm/s relative to sphere 1, loading the shear spring linearly:
// |fs| = ks |v_t| t (v_t shrinks by cos(tilt) as the normal turns; below 2 % over the run).
// The spring stays below the friction limit (ks * 3 mm = 30 N < mu kn * 1 mm = 100 N), so the
// shear force is pure history: if it did not travel, the force would restart from zero.
TEST(HaloMigration, ShearHistoryOfAMigratingContactIsContinuous) {
  const Vec3 carry(2.0, 0.0, 0.0);
  const Vec3 slide(0.0, 0.005, 0.0);
  const Vec3 a0(0.3, 0.5, 0.5);
  const Vec3 normal = Vec3(1.0, 0.0, 1.0).normalized();
  std::vector<spec::ExplicitSphere> spheres(2);
  spheres[0].position = a0;
  spheres[0].velocity = carry;
  spheres[1].position = a0 + (2.0 * radius - 1e-3) * normal;
  spheres[1].velocity = carry + slide;
  for (auto& s : spheres) {
    s.radius = radius;
    s.fixity = fix_all;
  }
  const spec::Scenario sc = scenario(spheres, skin);
  constexpr int samples = 100;
  constexpr int steps_between = 30;  // 3000 steps: 1.2 m carried, 3 mm slid

  // Reference on one rank (every rank runs its own copy), then the decomposed run.
  std::vector<Vec3> reference;
  {
    Model one(sc, MPI_COMM_SELF);
    for (int s = 0; s < samples; ++s) {
      one.sys.run(steps_between);
      reference.push_back(pair_shear(one.sys, MPI_COMM_SELF).first);
    }
  }
  Model many(sc, MPI_COMM_WORLD);
  const double ks = 1e4;
  double worst_rel = 0.0, worst_analytic = 0.0;
  int holder_changes = 0, missing = 0;
  int last_holder = -1;
  for (int s = 0; s < samples; ++s) {
    many.sys.run(steps_between);
    const auto [fs, holder] = pair_shear(many.sys, MPI_COMM_WORLD);
    if (holder < 0) ++missing;
    if (last_holder >= 0 && holder != last_holder) ++holder_changes;
    last_holder = holder;
    const Vec3& ref = reference[static_cast<std::size_t>(s)];
    worst_rel = std::max(worst_rel, (fs - ref).norm() / ref.norm());
    const double t = static_cast<double>(many.sys.step) * dt;
    worst_analytic = std::max(worst_analytic, std::abs(fs.norm() / (ks * slide.norm() * t) - 1.0));
  }
  EXPECT_ALL_RANKS(missing == 0);
  EXPECT_ALL_RANKS(worst_rel <= 1e-12);
  EXPECT_ALL_RANKS(worst_analytic < 0.02);
  if (world_size() >= 2) {
    EXPECT_ALL_RANKS(holder_changes > 0);  // the history did migrate
  }
  if (world_rank() == 0)
    std::printf("[halo] np=%d shear vs 1 rank: max rel diff %.3e (tol 1e-12); vs ks v t: %.3e (tol 2e-2); "
                "history changed rank %d times\n",
                world_size(), worst_rel, worst_analytic, holder_changes);
}

}  // namespace
}  // namespace ballast::mpi
