#include "engine/scenario/builder.hpp"

#include "engine/generate/cluster_assembly.hpp"
#include "engine/generate/cluster_template.hpp"
#include "engine/generate/geocell_pocket.hpp"
#include "engine/generate/packing.hpp"
#include "engine/walls/stl_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <stdexcept>

namespace ballast {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw std::invalid_argument("key '" + key + "': " + problem);
}

MaterialIndex material_index(const System& sys, const std::string& name, const std::string& key) {
  const auto m = sys.laws.find_material(name);
  if (!m) fail(key, "unknown material '" + name + "'");
  return *m;
}

// Both laws take stiffness directly (kn, ks = kn / kratio unless given) or by deformability
// (emod, kratio); the spec and law types share those field names.
template <class Law, class Spec>
void resolve_stiffness(Law& law, const Spec& spec, const std::string& key) {
  if (spec.emod) {
    law.deformability = true;
    law.emod = *spec.emod;
    law.kratio = spec.kratio;
  } else if (spec.kn) {
    law.kn = *spec.kn;
    law.ks = spec.ks ? *spec.ks : *spec.kn / spec.kratio;
  } else {
    fail(key, "needs either kn or emod");
  }
}

}  // namespace

// The effects of a contact (engine/contact/contact_effects.hpp). Hertz-Mindlin effective moduli
// (Johnson 1985): 1/E* = sum (1 - nu^2)/E, 1/G* = sum 2 (2 - nu)(1 + nu)/E; a rigid side adds 0.
ContactEffects make_contact_effects(const spec::Contact& c, const std::string& key) {
  ContactEffects fx;
  if (c.model == spec::Contact::Model::hertz_mindlin) {
    fx.model = ContactModel::hertz_mindlin;
    double inv_e = 0.0, inv_g = 0.0;
    for (int s = 0; s < 2; ++s) {
      const double e = c.youngs_modulus[static_cast<std::size_t>(s)];
      const double nu = c.poisson[static_cast<std::size_t>(s)];
      if (!(e > 0.0)) fail(key, "hertz_mindlin needs a positive youngs_modulus");
      if (std::isinf(e)) continue;
      inv_e += (1.0 - nu * nu) / e;
      inv_g += 2.0 * (2.0 - nu) * (1.0 + nu) / e;
    }
    if (!(inv_e > 0.0)) fail(key, "hertz_mindlin with both materials rigid");
    fx.hertz.e_star = 1.0 / inv_e;
    fx.hertz.g_star = 1.0 / inv_g;
    fx.hertz.restitution = c.restitution;
    switch (c.hertz_damping) {
      case spec::Contact::HertzDamping::none: fx.hertz.damping = HertzDamping::none; break;
      case spec::Contact::HertzDamping::tsuji:
        fx.hertz.damping = HertzDamping::tsuji;
        fx.hertz.damping_factor = tsuji_alpha(c.restitution);
        break;
      case spec::Contact::HertzDamping::restitution:
        fx.hertz.damping = HertzDamping::restitution;
        fx.hertz.damping_factor = restitution_damping_factor(c.restitution);
        break;
    }
  }
  fx.rolling.mu_roll = c.rolling_friction;
  fx.rolling.mu_twist = c.twisting_friction;
  fx.fouling.adhesion = c.adhesion;
  fx.fouling.fouling_index = c.fouling_index;
  fx.fouling.friction_loss = c.fouling_friction_loss;
  return fx;
}

LinearContactLaw make_contact_law(const spec::Contact& c, const std::string& key) {
  LinearContactLaw law;
  law.effects = make_contact_effects(c, key);
  if (c.model == spec::Contact::Model::linear) resolve_stiffness(law, c, key);
  law.beta_n = c.damping_normal;
  law.beta_s = c.damping_shear;
  law.gamma_n = c.gamma_normal;
  law.gamma_s = c.gamma_shear;
  law.mu = c.friction;
  law.no_tension = c.no_tension;
  law.same_body = c.same_body;
  return law;
}

ParallelBondLaw make_bond_law(const spec::Bond& b, const std::string& key) {
  ParallelBondLaw law;
  resolve_stiffness(law, b, key);
  law.gap = b.gap;
  law.radius_multiplier = b.radius_multiplier;
  law.tensile_strength = b.tensile_strength;
  law.cohesion = b.cohesion;
  law.friction_angle = b.friction_angle;
  law.moment_factor = b.moment_factor;
  law.same_body_only = b.same_body_only;
  law.psc_rate = b.psc_rate;
  law.psc_exponent = b.psc_exponent;
  law.psc_threshold = b.psc_threshold;
  law.incremental_contact = b.incremental_contact;
  law.damping_normal = b.damping_normal;
  law.damping_shear = b.damping_shear;
  law.yield_stress = b.yield_stress;
  law.hardening_ratio = b.hardening_ratio;
  law.crack_density = b.crack_density;
  law.closure_strain = b.closure_strain;
  return law;
}

namespace {

std::vector<GradingPoint> grading_of(const spec::RandomSource& r) {
  std::vector<GradingPoint> g;
  for (const auto& p : r.psd) g.push_back({p.size, p.percent_passing});
  return g;
}

ClusterAssembly build_assembly(const spec::ClusterAssemblySource& s, std::mt19937_64& rng, const std::string& key,
                               std::span<const SphereSeed> obstacles) {
  ClusterAssemblyRequest req;
  for (std::size_t k = 0; k < s.template_files.size(); ++k) {
    try {
      req.templates.push_back(read_template_csv(s.template_files[k]));
    } catch (const std::exception& e) {
      fail(key + ".templates[" + std::to_string(k) + "]", e.what());
    }
  }
  req.shares = s.shares;
  for (const auto& p : s.psd) req.grading.push_back({p.size, p.percent_passing});
  req.measure = static_cast<ClusterSizeMeasure>(s.size_measure);
  req.lo = s.lo;
  req.hi = s.hi;
  req.porosity = s.porosity;
  req.count = s.count;
  req.max_attempts = s.max_attempts;
  req.obstacles = obstacles;
  try {
    return generate_cluster_assembly(req, rng);
  } catch (const std::exception& e) {
    fail(key, e.what());
  }
}

GeocellPocket build_pocket(const spec::GeocellPocketSource& s, const std::string& key) {
  GeocellPocketRequest req;
  req.center = s.center;
  req.length = s.length;
  req.width = s.width;
  req.height = s.height;
  req.sphere_radius = s.sphere_radius;
  req.wall_thickness = s.wall_thickness;
  req.junction_length = s.junction_length;
  req.junction_thickness = s.junction_thickness;
  req.shape_exponent = s.shape_exponent;
  req.spacing = s.spacing;
  try {
    return generate_geocell_pocket(req);
  } catch (const std::exception& e) {
    fail(key, e.what());
  }
}

}  // namespace

WallGeometry make_geometry(const spec::WallGeometry& geometry) {
  return std::visit(
      [](const auto& g) -> WallGeometry {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, spec::PlaneGeometry>) {
          return WallGeometry::plane(g.point, g.normal);
        } else if constexpr (std::is_same_v<G, spec::PolygonGeometry>) {
          return WallGeometry::polygon(g.vertices);
        } else if constexpr (std::is_same_v<G, spec::MeshGeometry>) {
          return WallGeometry::mesh(read_stl(g.file, g.scale, g.offset));
        } else if constexpr (std::is_same_v<G, spec::BoxGeometry>) {
          return WallGeometry::box(g.lo, g.hi);
        } else if constexpr (std::is_same_v<G, spec::DiscGeometry>) {
          return WallGeometry::disc(g.center, g.axis, g.radius);
        } else if constexpr (std::is_same_v<G, spec::ConeGeometry>) {
          return WallGeometry::cone(g.apex, g.axis, g.radius, g.height, g.capped, g.tip_radius);
        } else {
          return WallGeometry::cylinder(g.base, g.axis, g.radius, g.height);
        }
      },
      geometry);
}

WallDrive make_drive(const spec::WallMotion& m, double area, double time) {
  WallDrive d;
  d.velocity = m.velocity;
  d.direction = m.direction.normalized();
  d.amplitude = m.amplitude;
  d.frequency = m.frequency;
  d.phase = m.phase;
  d.start_time = time;
  d.gain = m.gain;
  d.max_speed = m.max_speed;
  d.cyclic_frequency = m.cyclic_frequency;
  d.travel_amplitude = m.travel_amplitude;
  switch (m.kind) {
    case spec::WallMotion::Kind::fixed: d.kind = WallDrive::Kind::fixed; break;
    case spec::WallMotion::Kind::velocity: d.kind = WallDrive::Kind::velocity; break;
    case spec::WallMotion::Kind::sinusoid: d.kind = WallDrive::Kind::sinusoid; break;
    case spec::WallMotion::Kind::servo:
    case spec::WallMotion::Kind::cycle_servo: {
      d.kind = m.kind == spec::WallMotion::Kind::servo ? WallDrive::Kind::servo : WallDrive::Kind::cycle_servo;
      const double a = m.area > 0.0 ? m.area : area;
      if (m.target_force) {
        d.target_force = *m.target_force;
        d.cyclic_amplitude = m.cyclic_amplitude;
      } else {
        if (!(a > 0.0)) throw std::invalid_argument("a servo with a target stress needs an area");
        d.target_force = *m.target_stress * a;
        d.cyclic_amplitude = m.cyclic_amplitude * a;
      }
      break;
    }
  }
  return d;
}

BodyId first_free_body(const std::vector<spec::ParticleSource>& sources, BodyId start) {
  BodyId next = start;
  for (const auto& src : sources) {
    if (const auto* e = std::get_if<spec::ExplicitSource>(&src.kind))
      for (const auto& sphere : e->spheres) next = std::max(next, sphere.body + 1);
    if (const auto* c = std::get_if<spec::ClusterSource>(&src.kind)) next = std::max(next, c->body + 1);
    if (const auto* g = std::get_if<spec::GeocellPocketSource>(&src.kind)) next = std::max(next, g->body + 1);
  }
  return next;
}

bool places_around_obstacles(const spec::ParticleSource& src) {
  if (const auto* r = std::get_if<spec::RandomSource>(&src.kind)) return !r->allow_overlap;
  return std::holds_alternative<spec::ClusterAssemblySource>(src.kind);
}

void add_source_sphere(System& sys, const SourceSphere& s, ParticleId id) {
  Particles& p = sys.particles;
  const std::size_t i = p.add(id, s.x, s.radius, s.mass, s.material, s.body);
  p.v[i] = s.state.velocity;
  p.w[i] = s.state.angular_velocity;
  p.fixity[i] = s.state.fixity;
}

void check_contact_laws(const System& sys, const std::set<MaterialIndex>& sphere_materials) {
  for (MaterialIndex a : sphere_materials) {
    for (MaterialIndex b : sphere_materials) {
      if (b < a || sys.laws.contact(a, b)) continue;
      fail("contacts", "no contact law between materials '" + sys.laws.material_names[static_cast<std::size_t>(a)] +
                           "' and '" + sys.laws.material_names[static_cast<std::size_t>(b)] + "'");
    }
    for (const auto& w : sys.walls) {
      if (sys.laws.contact(w.material(), a)) continue;
      fail("contacts", "no contact law between wall '" + w.name() + "' (material '" +
                           sys.laws.material_names[static_cast<std::size_t>(w.material())] + "') and material '" +
                           sys.laws.material_names[static_cast<std::size_t>(a)] + "'");
    }
  }
}

std::vector<SourceSphere> generate_source(const System& sys, const spec::ParticleSource& src, const std::string& key,
                                          SourceContext& ctx) {
  std::vector<SourceSphere> out;
  std::mt19937_64& rng = ctx.rng;
  BodyId& next_body = ctx.next_body;
  auto add_sphere = [&](const Vec3& x, double r, MaterialIndex mat, BodyId body, const spec::SphereState& st,
                        const std::string& where, double mass_factor = 1.0) {
    const double rho = sys.laws.material_density[static_cast<std::size_t>(mat)];
    if (!(rho > 0.0)) fail(where, "material '" + sys.laws.material_names[static_cast<std::size_t>(mat)] +
                                      "' has no density, so it cannot make spheres");
    out.push_back({x, r, mat, body, mass_factor * sphere_mass(rho, r), st});
  };
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, spec::LammpsDataSource>) {
          fail(key, "LAMMPS data sources must be read by the io layer before building");
        } else {
          const MaterialIndex mat = material_index(sys, src.material, key + ".material");
          if constexpr (std::is_same_v<S, spec::ExplicitSource>) {
            for (const auto& e : s.spheres) {
              spec::SphereState st = src.state;
              st.velocity += e.velocity;
              st.angular_velocity += e.angular_velocity;
              st.fixity |= e.fixity;
              add_sphere(e.position, e.radius, mat, e.body, st, key);
            }
          } else if constexpr (std::is_same_v<S, spec::ClusterSource>) {
            ClusterTemplate t;
            try {
              t = read_template_csv(s.template_file);
            } catch (const std::exception& e) {
              fail(key + ".template", e.what());
            }
            const Quat pose = s.orientation == spec::ClusterSource::Orientation::rest ? rest_orientation(t)
                                                                                      : Quat::Identity();
            const Quat q = Eigen::AngleAxisd(s.rotation.z(), Vec3::UnitZ()) *
                           Eigen::AngleAxisd(s.rotation.y(), Vec3::UnitY()) *
                           Eigen::AngleAxisd(s.rotation.x(), Vec3::UnitX()) * pose;
            const BodyId body = s.body >= 0 ? s.body : next_body++;
            if (ctx.bodies != nullptr)
              ctx.bodies->push_back({body, 0, std::filesystem::path(s.template_file).stem().string(), s.size, s.size});
            for (const auto& seed : place_cluster(t, s.size, s.center, q))
              add_sphere(seed.x, seed.radius, mat, body, src.state, key);
          } else if constexpr (std::is_same_v<S, spec::ClusterAssemblySource>) {
            const ClusterAssembly a = build_assembly(s, rng, key, ctx.obstacles);
            for (const auto& c : a.clusters) {
              const BodyId body = next_body++;
              if (ctx.bodies != nullptr)
                ctx.bodies->push_back({body, c.template_index,
                                       std::filesystem::path(s.template_files[static_cast<std::size_t>(c.template_index)]).stem().string(),
                                       c.size, c.graded_size});
              for (std::size_t i = c.first_sphere; i < c.first_sphere + c.sphere_count; ++i)
                add_sphere(a.spheres[i].x, a.spheres[i].radius, mat, body, src.state, key,
                           s.union_mass ? c.fill : 1.0);
            }
          } else if constexpr (std::is_same_v<S, spec::GeocellPocketSource>) {
            const MaterialIndex seam = material_index(sys, s.junction_material, key + ".junction_material");
            const GeocellPocket pocket = build_pocket(s, key);
            // One body: the pocket's bonds install under same_body_only and are told apart by it.
            const BodyId body = s.body >= 0 ? s.body : next_body++;
            for (std::size_t i = 0; i < pocket.spheres.size(); ++i)
              add_sphere(pocket.spheres[i].x, pocket.spheres[i].radius, pocket.junction[i] ? seam : mat, body,
                         src.state, key);
          } else if constexpr (std::is_same_v<S, spec::LatticeSource>) {
            const auto seeds = s.kind == spec::LatticeSource::Kind::cubic
                                   ? cubic_lattice(s.lo, s.hi, s.radius, s.spacing)
                                   : hexagonal_lattice(s.lo, s.hi, s.radius, s.spacing);
            for (const auto& seed : seeds) add_sphere(seed.x, seed.radius, mat, -1, src.state, key);
          } else {
            const Vec3 span = s.hi - s.lo;
            const double box_volume = span.x() * span.y() * span.z();
            std::vector<double> radii;
            if (!s.psd.empty()) {
              const double solid = s.porosity ? (1.0 - *s.porosity) * box_volume : 0.0;
              if (!s.porosity) fail(key, "a size distribution needs a target porosity");
              for (double d : sample_grading(grading_of(s), solid, rng)) radii.push_back(0.5 * d);
            } else {
              std::uniform_real_distribution<double> uni(s.radius_min, s.radius_max);
              if (s.count) {
                for (std::int64_t n = 0; n < *s.count; ++n) radii.push_back(uni(rng));
              } else {
                const double solid = (1.0 - s.porosity.value_or(0.5)) * box_volume;
                double v = 0.0;
                while (v < solid) {
                  radii.push_back(uni(rng));
                  v += 4.0 / 3.0 * pi * std::pow(radii.back(), 3);
                }
              }
              std::sort(radii.begin(), radii.end(), std::greater<>());
            }
            try {
              for (const auto& seed : random_packing(s.lo, s.hi, radii, s.allow_overlap, s.max_attempts, rng, ctx.obstacles))
                add_sphere(seed.x, seed.radius, mat, -1, src.state, key);
            } catch (const std::runtime_error& e) {
              fail(key, e.what());
            }
          }
        }
      },
      src.kind);
  return out;
}

void build_system(const spec::Scenario& sc, System& sys) {
  for (const auto& m : sc.materials) sys.laws.add_material(m.name, m.density);
  for (std::size_t k = 0; k < sc.contacts.size(); ++k) {
    const auto& c = sc.contacts[k];
    const std::string key = "contacts[" + std::to_string(k) + "]";
    sys.laws.set_contact(material_index(sys, c.material_a, key), material_index(sys, c.material_b, key),
                         make_contact_law(c, key));
  }
  for (std::size_t k = 0; k < sc.bonds.size(); ++k) {
    const auto& b = sc.bonds[k];
    const std::string key = "bonds[" + std::to_string(k) + "]";
    sys.laws.set_bond(material_index(sys, b.material_a, key), material_index(sys, b.material_b, key),
                      make_bond_law(b, key));
  }

  std::mt19937_64 rng(sc.seed);
  ParticleId next_id = 1;
  // Clusters without a body ID get new ones after every ID the scenario names itself.
  BodyId next_body = first_free_body(sc.particles, 0);
  SourceContext ctx{rng, next_body, {}, &sys.body_records};
  for (std::size_t k = 0; k < sc.particles.size(); ++k) {
    for (const auto& s : generate_source(sys, sc.particles[k], "particles[" + std::to_string(k) + "]", ctx))
      add_source_sphere(sys, s, next_id++);
  }

  for (std::size_t k = 0; k < sc.walls.size(); ++k) {
    const auto& w = sc.walls[k];
    const std::string key = "walls[" + std::to_string(k) + "]";
    WallGeometry g = [&] {
      try {
        return make_geometry(w.geometry);
      } catch (const std::exception& e) {
        fail(key, e.what());
      }
    }();
    sys.walls.emplace_back(w.name, material_index(sys, w.material, key + ".material"), std::move(g), w.area);
    sys.walls.back().set_enabled(w.enabled);
    if (const auto* plane = std::get_if<spec::PlaneGeometry>(&w.geometry)) {
      sys.walls.back().set_axis(plane->normal);
    } else if (w.motion.kind == spec::WallMotion::Kind::velocity && w.motion.velocity.norm() > 0.0) {
      sys.walls.back().set_axis(w.motion.velocity);
    } else {
      sys.walls.back().set_axis(w.motion.direction);
    }
    try {
      sys.walls.back().set_drive(make_drive(w.motion, w.area, 0.0));
    } catch (const std::exception& e) {
      fail(key + ".motion", e.what());
    }
  }

  // Domain: as given, or the bounding box of the spheres (non-periodic).
  sys.domain.periodic = sc.periodic;
  sys.domain.delete_outside = sc.delete_outside;
  if ((sc.domain_hi - sc.domain_lo).minCoeff() > 0.0) {
    sys.domain.lo = sc.domain_lo;
    sys.domain.hi = sc.domain_hi;
  } else {
    if (sc.periodic[0] || sc.periodic[1] || sc.periodic[2]) fail("domain", "periodic axes need lo and hi");
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    for (std::size_t i = 0; i < sys.particles.n_owned; ++i) {
      lo = i == 0 ? sys.particles.x[i] : lo.cwiseMin(sys.particles.x[i]);
      hi = i == 0 ? sys.particles.x[i] : hi.cwiseMax(sys.particles.x[i]);
    }
    sys.domain.lo = lo;
    sys.domain.hi = hi;
  }

  // Every material pair that can meet needs a contact law.
  check_contact_laws(sys, std::set<MaterialIndex>(sys.particles.material.begin(), sys.particles.material.end()));

  sys.settings.gravity = sc.gravity;
  sys.settings.local_damping = sc.local_damping;
  double skin = sc.skin;
  if (skin <= 0.0) {
    double rmin = std::numeric_limits<double>::infinity();
    for (double r : sys.particles.radius) rmin = std::min(rmin, r);
    skin = std::isfinite(rmin) ? 0.2 * rmin : 1e-3;
  }
  sys.settings.skin = skin;
  if (sc.mass_scaling.factor != 1.0) sys.scale_inertia(sc.mass_scaling.factor);
}

}  // namespace ballast
