#include "engine/scenario/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ballast {
namespace {

const char* test_name(spec::Measure::Test t) {
  switch (t) {
    case spec::Measure::Test::compression: return "compression";
    case spec::Measure::Test::tension: return "tension";
    case spec::Measure::Test::point_load: return "point_load";
    case spec::Measure::Test::cyclic: return "cyclic";
  }
  return "?";
}

// Extent [lo, hi] of a wall's loading part along `axis`, as the scenario places it: a cone loads
// with its apex, a plane and a disc with their point and centre, a box or polygon with all of it.
std::pair<double, double> extent_along(const spec::WallGeometry& g, const Vec3& axis, const std::string& name) {
  auto point = [&](const Vec3& p) { return std::pair{p.dot(axis), p.dot(axis)}; };
  if (const auto* plane = std::get_if<spec::PlaneGeometry>(&g)) return point(plane->point);
  if (const auto* cone = std::get_if<spec::ConeGeometry>(&g)) return point(cone->apex);
  if (const auto* disc = std::get_if<spec::DiscGeometry>(&g)) return point(disc->center);
  auto range = [&](const std::vector<Vec3>& pts) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : pts) {
      lo = std::min(lo, p.dot(axis));
      hi = std::max(hi, p.dot(axis));
    }
    return std::pair{lo, hi};
  };
  if (const auto* box = std::get_if<spec::BoxGeometry>(&g)) {
    std::vector<Vec3> corners;
    for (int c = 0; c < 8; ++c)
      corners.emplace_back((c & 1) ? box->hi.x() : box->lo.x(), (c & 2) ? box->hi.y() : box->lo.y(),
                           (c & 4) ? box->hi.z() : box->lo.z());
    return range(corners);
  }
  if (const auto* poly = std::get_if<spec::PolygonGeometry>(&g)) return range(poly->vertices);
  if (const auto* cyl = std::get_if<spec::CylinderGeometry>(&g))
    return range({cyl->base, cyl->base + cyl->height * cyl->axis});
  throw std::invalid_argument("measure: the gauge wall '" + name +
                              "' is a mesh; give the gauge length explicitly (measure.length)");
}

// Linear interpolation of the strain where the stress first reaches `level` on the rising branch
// [0, peak]; NaN if never.
double strain_at_level(const std::vector<CurvePoint>& c, std::size_t peak, double level) {
  for (std::size_t k = 0; k <= peak; ++k) {
    if (c[k].stress < level) continue;
    if (k == 0) return c[0].strain;
    const double s0 = c[k - 1].stress, s1 = c[k].stress;
    const double f = s1 > s0 ? (level - s0) / (s1 - s0) : 1.0;
    return c[k - 1].strain + f * (c[k].strain - c[k - 1].strain);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::vector<std::pair<std::string, double>> SpecimenResult::metrics() const {
  return {{"gauge_length", gauge_length},
          {"peak_force", peak_force},
          {"peak_stress", peak_stress},
          {"strain_at_peak", strain_at_peak},
          {"displacement_at_peak", displacement_at_peak},
          {"modulus", modulus},
          {"point_load_index", point_load_index},
          {"final_stress", final_stress},
          {"final_force", final_force},
          {"final_strain", final_strain},
          {"cycles", static_cast<double>(cycles)},
          {"bonds_broken_at_peak", static_cast<double>(bonds_broken_at_peak)},
          {"bonds_broken_total", static_cast<double>(bonds_broken_total)},
          {"points", static_cast<double>(points)}};
}

SpecimenResult analyse_curve(const spec::Measure& m, const std::vector<CurvePoint>& curve) {
  SpecimenResult r;
  r.test = test_name(m.test);
  r.points = static_cast<std::int64_t>(curve.size());
  if (curve.empty()) return r;
  // The peak of the force (identical to the peak of the stress when an area is given).
  std::size_t peak = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve[k].force > curve[peak].force) peak = k;
  const CurvePoint& p = curve[peak];
  r.peak_force = p.force;
  r.peak_stress = p.stress;
  r.strain_at_peak = p.strain;
  r.displacement_at_peak = p.displacement;
  r.bonds_broken_at_peak = p.bonds_broken - curve.front().bonds_broken;
  r.bonds_broken_total = curve.back().bonds_broken - curve.front().bonds_broken;
  r.final_stress = curve.back().stress;
  r.final_force = curve.back().force;
  r.final_strain = curve.back().strain;
  r.cycles = curve.back().cycle;
  if (m.test == spec::Measure::Test::point_load && m.diameter > 0.0)
    r.point_load_index = p.force / (m.diameter * m.diameter);
  if (m.area > 0.0 && p.stress > 0.0 && m.test != spec::Measure::Test::cyclic) {
    const double e_lo = strain_at_level(curve, peak, m.modulus_lo * p.stress);
    const double e_hi = strain_at_level(curve, peak, m.modulus_hi * p.stress);
    if (std::isfinite(e_lo) && std::isfinite(e_hi) && e_hi > e_lo)
      r.modulus = (m.modulus_hi - m.modulus_lo) * p.stress / (e_hi - e_lo);
  }
  return r;
}

SpecimenProbe::SpecimenProbe(const spec::Scenario& scenario, const System& system)
    : measure_(scenario.measure.value()) {
  const auto& m = measure_;
  if (std::none_of(scenario.stages.begin(), scenario.stages.end(),
                   [&](const spec::Stage& s) { return s.name == m.stage; }))
    throw std::invalid_argument("measure: no stage named '" + m.stage + "'");
  // A member is a wall, or else a sphere group that one of the stages defines.
  auto member = [&](const std::string& name) {
    Member out;
    out.name = name;
    for (std::size_t k = 0; k < system.walls.size(); ++k)
      if (system.walls[k].name() == name) {
        out.index = k;
        return out;
      }
    for (const auto& st : scenario.stages)
      for (const auto& g : st.groups)
        if (g.name == name) {
          out.group = true;
          return out;
        }
    throw std::invalid_argument("measure: no wall or sphere group named '" + name + "'");
  };
  for (const auto& name : m.force) force_.push_back(member(name));
  for (std::size_t g = 0; g < 2; ++g) {
    gauge_[g] = member(m.gauge[g]);
    if (m.length || gauge_[g].group) continue;  // wall extents only serve the automatic gauge length
    const auto it = std::find_if(scenario.walls.begin(), scenario.walls.end(),
                                 [&](const spec::Wall& w) { return w.name == m.gauge[g]; });
    std::tie(gauge_[g].lo, gauge_[g].hi) = extent_along(it->geometry, m.axis, m.gauge[g]);
  }
  // Every step of the measured stage is kept; reserving here keeps the step loop allocation-free
  // for curves of up to this many points.
  curve_.reserve(1 << 18);
}

void SpecimenProbe::resolve_groups(const System& system) {
  auto resolve = [&](Member& mem) {
    if (!mem.group) return;
    const auto& groups = system.groups();
    const auto it = std::find_if(groups.begin(), groups.end(), [&](const SphereGroup& g) { return g.name == mem.name; });
    if (it == groups.end())
      throw std::invalid_argument("measure: sphere group '" + mem.name + "' is not defined when stage '" +
                                  measure_.stage + "' starts");
    mem.index = static_cast<std::size_t>(it - groups.begin());
  };
  for (auto& mem : force_) resolve(mem);
  for (auto& mem : gauge_) {
    resolve(mem);
    if (!mem.group) continue;
    // The extent of the group's sphere centres along the axis now (collective).
    const Vec3& axis = measure_.axis;
    const Particles& p = system.particles;
    const std::uint32_t mask = system.groups()[mem.index].mask();
    double lo = std::numeric_limits<double>::infinity(), neg_hi = lo;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if ((p.group[i] & mask) == 0) continue;
      lo = std::min(lo, p.x[i].dot(axis));
      neg_hi = std::min(neg_hi, -p.x[i].dot(axis));
    }
    double ext[2] = {lo, neg_hi};
    system.reducer().min(ext);
    if (!std::isfinite(ext[0]))
      throw std::invalid_argument("measure: sphere group '" + mem.name + "' has no spheres");
    mem.lo = ext[0];
    mem.hi = -ext[1];
    mem.at = member_displacement(system, mem);
  }
}

double SpecimenProbe::member_displacement(const System& system, const Member& m) const {
  const Vec3 d = m.group ? system.groups()[m.index].displacement : system.walls[m.index].displacement();
  return d.dot(measure_.axis) - m.at;
}

double SpecimenProbe::member_force(const System& system, const Member& m) const {
  const Vec3& f = m.group ? system.groups()[m.index].force : system.walls[m.index].force;
  return std::abs(f.dot(measure_.axis));
}

double SpecimenProbe::separation(const System& system) const {
  const double da = member_displacement(system, gauge_[0]);
  const double db = member_displacement(system, gauge_[1]);
  const double a_lo = gauge_[0].lo + da, a_hi = gauge_[0].hi + da;
  const double b_lo = gauge_[1].lo + db, b_hi = gauge_[1].hi + db;
  // The gap between the two extents, whichever side each one is on.
  return a_lo >= b_hi ? a_lo - b_hi : b_lo - a_hi;
}

std::int64_t cycles_completed(const spec::Measure& measure, double time, double stage_start) {
  return static_cast<std::int64_t>(std::floor((time - stage_start) * measure.frequency + 0.25 + 1e-9));
}

std::int64_t cycles_completed(const spec::Scenario& scenario, const StageProgress& progress, double time) {
  const std::optional<spec::Measure>& m = scenario.measure;
  if (!m || m->test != spec::Measure::Test::cyclic || progress.stage == nullptr || progress.stage->name != m->stage)
    return 0;
  return std::max<std::int64_t>(0, cycles_completed(*m, time, progress.start_time));
}

void SpecimenProbe::stage_started(const System& system, const StageProgress& progress) {
  recording_ = progress.stage->name == measure_.stage;
  if (!recording_) return;
  resolve_groups(system);
  curve_.clear();
  finished_ = false;
  last_cycle_ = 0;
  start_separation_ = separation(system);
  length_ = measure_.length ? *measure_.length : std::abs(start_separation_);
  if (!(length_ > 0.0))
    throw std::invalid_argument("measure: the gauge members '" + measure_.gauge[0] + "' and '" +
                                measure_.gauge[1] + "' have no separation along the axis; give measure.length");
}

void SpecimenProbe::step_done(const System& system, const StageProgress& progress) {
  if (!recording_) return;
  std::int64_t cycle = 0;
  if (measure_.test == spec::Measure::Test::cyclic) {
    // One point per cycle, at its load minimum, where the deformation is the permanent part.
    cycle = cycles_completed(measure_, system.time, progress.start_time);
    if (cycle <= last_cycle_) return;
    last_cycle_ = cycle;
  }
  CurvePoint p;
  p.cycle = cycle;
  p.step = system.step;
  p.time = system.time;
  const double change = separation(system) - start_separation_;
  p.displacement = measure_.test == spec::Measure::Test::tension ? change : -change;
  p.strain = p.displacement / length_;
  double f = 0.0;
  for (const Member& m : force_) f += member_force(system, m);
  p.force = force_.empty() ? 0.0 : f / static_cast<double>(force_.size());
  p.stress = measure_.area > 0.0 ? p.force / measure_.area : 0.0;
  // This rank's break events; summed over ranks when the stage ends (each bond breaks on one rank).
  p.bonds_broken = static_cast<std::int64_t>(system.bonds.breaks.size());
  curve_.push_back(p);
}

void SpecimenProbe::finish(const System& system) {
  recording_ = false;
  finished_ = true;
  std::vector<std::int64_t> broken(curve_.size());
  for (std::size_t k = 0; k < curve_.size(); ++k) broken[k] = curve_[k].bonds_broken;
  system.reducer().sum(broken);
  for (std::size_t k = 0; k < curve_.size(); ++k) curve_[k].bonds_broken = broken[k];
  result_ = analyse_curve(measure_, curve_);
  result_.gauge_length = length_;
}

void SpecimenProbe::stage_finished(const System& system, const StageProgress&, bool) {
  if (recording_) finish(system);
}

void SpecimenProbe::run_interrupted(const System& system, const StageProgress&) {
  if (recording_) finish(system);
}

}  // namespace ballast
