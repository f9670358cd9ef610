#include "engine/scenario/stage_particles.hpp"

#include "engine/generate/sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace ballast {
namespace {

/// One sphere in place, as every rank sees it after the gather.
struct PlacedRecord {
  ParticleId id;
  BodyId body;
  std::int64_t material;
  double x, y, z, r;
};

/// Every rank's owned spheres on every rank, sorted by ID (so the list does not depend on the
/// rank count or the order of the spheres in memory).
std::vector<PlacedRecord> gather_in_place(const System& sys) {
  const Particles& p = sys.particles;
  std::vector<PlacedRecord> mine(p.n_owned);
  for (std::size_t i = 0; i < p.n_owned; ++i)
    mine[i] = {p.id[i], p.body[i], p.material[i], p.x[i].x(), p.x[i].y(), p.x[i].z(), p.radius[i]};
  std::vector<char> bytes = sys.reducer().gather_to_root(
      std::span<const char>(reinterpret_cast<const char*>(mine.data()), mine.size() * sizeof(PlacedRecord)));
  sys.reducer().broadcast(bytes);
  std::vector<PlacedRecord> all(bytes.size() / sizeof(PlacedRecord));
  if (!all.empty()) std::memcpy(all.data(), bytes.data(), all.size() * sizeof(PlacedRecord));
  std::sort(all.begin(), all.end(), [](const PlacedRecord& a, const PlacedRecord& b) { return a.id < b.id; });
  return all;
}

/// Number of `spheres` that overlap one of `obstacles`.
std::size_t count_overlapping(std::span<const SourceSphere> spheres, std::span<const SphereSeed> obstacles) {
  double rmax = 0.0;
  for (const auto& s : spheres) rmax = std::max(rmax, s.radius);
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.x - Vec3::Constant(s.radius));
    hi = hi.cwiseMax(s.x + Vec3::Constant(s.radius));
  }
  if (spheres.empty()) return 0;
  const std::vector<SphereSeed> near = obstacles_in_box(obstacles, lo, hi);
  for (const auto& o : near) rmax = std::max(rmax, o.radius);
  SphereGrid grid(lo, std::max(2.0 * rmax, 1e-12));
  for (std::size_t k = 0; k < near.size(); ++k) grid.insert(k, near[k].x);
  std::size_t n = 0;
  for (const auto& s : spheres) n += grid.overlaps(near, SphereSeed{s.x, s.radius}) ? 1 : 0;
  return n;
}

std::string point_text(const Vec3& x) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", x.x(), x.y(), x.z());
  return buf;
}

}  // namespace

double clearance_lift(std::span<const SourceSphere> spheres, std::span<const SphereSeed> obstacles) {
  if (spheres.empty() || obstacles.empty()) return 0.0;
  double rn = 0.0, ro = 0.0;
  for (const auto& s : spheres) rn = std::max(rn, s.radius);
  for (const auto& o : obstacles) ro = std::max(ro, o.radius);
  // Obstacles hashed by plan position in columns at least one radius sum wide.
  const double cell = std::max(rn + ro, 1e-12);
  const auto column = [cell](double x, double y, int dx, int dy) {
    const auto cx = static_cast<std::int64_t>(std::floor(x / cell)) + dx;
    const auto cy = static_cast<std::int64_t>(std::floor(y / cell)) + dy;
    return cy * 1073741824LL + cx;
  };
  std::unordered_multimap<std::int64_t, std::size_t> columns;
  for (std::size_t k = 0; k < obstacles.size(); ++k)
    columns.emplace(column(obstacles[k].x.x(), obstacles[k].x.y(), 0, 0), k);
  // A pair at plan distance h < R = rn + ro overlaps for dz in the open interval
  // (zo - zn - s, zo - zn + s), s = sqrt(R^2 - h^2): the shifts to avoid.
  std::vector<std::pair<double, double>> forbidden;
  for (const auto& s : spheres) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const auto range = columns.equal_range(column(s.x.x(), s.x.y(), dx, dy));
        for (auto it = range.first; it != range.second; ++it) {
          const SphereSeed& o = obstacles[it->second];
          const double R = s.radius + o.radius;
          const double h2 = (o.x.x() - s.x.x()) * (o.x.x() - s.x.x()) + (o.x.y() - s.x.y()) * (o.x.y() - s.x.y());
          if (h2 >= R * R) continue;
          const double half = std::sqrt(R * R - h2);
          const double c = o.x.z() - s.x.z();
          if (c + half > 0.0) forbidden.emplace_back(c - half, c + half);
        }
      }
  }
  // The smallest dz >= 0 in no interval: sweep the intervals by their lower end.
  std::sort(forbidden.begin(), forbidden.end());
  double dz = 0.0;
  for (const auto& [lo, hi] : forbidden) {
    if (lo >= dz) break;
    dz = std::max(dz, hi);
  }
  return dz;
}

std::int64_t add_stage_particles(const spec::Scenario& sc, std::size_t index, System& sys) {
  const spec::Stage& stage = sc.stages.at(index);
  if (stage.add_particles.empty()) return 0;
  const std::vector<PlacedRecord> in_place = gather_in_place(sys);
  ParticleId next_id = 1;
  BodyId max_body = -1;
  std::set<MaterialIndex> materials;
  std::vector<SphereSeed> obstacles;
  obstacles.reserve(in_place.size());
  for (const auto& r : in_place) {
    next_id = std::max(next_id, r.id + 1);
    max_body = std::max(max_body, r.body);
    materials.insert(static_cast<MaterialIndex>(r.material));
    obstacles.push_back({Vec3(r.x, r.y, r.z), r.r});
  }
  BodyId next_body = first_free_body(stage.add_particles, max_body + 1);

  // Its own stream per stage: a restart that resumes before this stage draws the same numbers.
  std::seed_seq seq{static_cast<std::uint32_t>(sc.seed & 0xffffffffu), static_cast<std::uint32_t>(sc.seed >> 32),
                    0x53544147u, static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  std::vector<SourceSphere> added;
  const std::string stage_key = "stages[" + std::to_string(index) + "].add_particles";
  try {
    for (std::size_t k = 0; k < stage.add_particles.size(); ++k) {
      const spec::ParticleSource& src = stage.add_particles[k];
      const std::string key = stage_key + "[" + std::to_string(k) + "]";
      SourceContext ctx{rng, next_body, obstacles, &sys.body_records};
      std::vector<SourceSphere> spheres = generate_source(sys, src, key, ctx);
      if (!places_around_obstacles(src)) {
        if (stage.add_lift) {
          const double dz = clearance_lift(spheres, obstacles);
          for (auto& s : spheres) s.x.z() += dz;
        } else if (const std::size_t n = count_overlapping(spheres, obstacles); n > 0) {
          throw std::invalid_argument("key '" + key + "': " + std::to_string(n) + " of its " +
                                      std::to_string(spheres.size()) +
                                      " spheres overlap spheres already in place; move it, or set the stage's "
                                      "add_lift: true to raise it clear of them");
        }
      }
      for (const auto& s : spheres) {
        for (int a = 0; a < 3; ++a) {
          if (sys.domain.periodic[static_cast<std::size_t>(a)]) continue;
          if (s.x[a] < sys.domain.lo[a] || s.x[a] > sys.domain.hi[a])
            throw std::invalid_argument("key '" + key + "': a sphere at " + point_text(s.x) +
                                        " m lies outside the domain");
        }
        obstacles.push_back({s.x, s.radius});
        materials.insert(s.material);
      }
      added.insert(added.end(), spheres.begin(), spheres.end());
    }
    check_contact_laws(sys, materials);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(sc.source_file + ": stage '" + stage.name + "': " + e.what());
  }

  // Rank 0 appends; the rebuild sends every sphere to the rank that owns its cell.
  const bool appends = sys.reducer().rank() == 0;
  const double factor = sc.mass_scaling.factor;
  return sys.add_spheres([&](Particles& p) {
    if (!appends) return;
    for (const auto& s : added) {
      add_source_sphere(sys, s, next_id++);
      const std::size_t i = p.n_owned - 1;
      p.inv_mass[i] = 1.0 / (p.mass[i] * factor);
      p.inv_inertia[i] = 1.0 / (p.inertia[i] * factor);
    }
  });
}

}  // namespace ballast
