#pragma once
// Typed, validated description of a scenario: what the YAML schema parses into (io/) and what the
// builder turns into a running System (engine/scenario/builder). No YAML here.
//
// Every number is SI. Angles are radians here; the YAML schema names the keys that take degrees.

#include "engine/core/types.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ballast::spec {

/// A named material (spheres and walls both refer to materials).
struct Material {
  std::string name;
  double density = 0.0;  ///< kg/m^3; 0 for wall-only materials
};

/// Linear (PFC) contact law between two materials.
/// Stiffness is set either directly (kn, ks) or by the deformability method (emod, kratio):
/// kn = pi rmin^2 E* / L with L = R1 + R2 (L = R against a wall), ks = kn / kratio.
struct Contact {
  std::string material_a, material_b;
  std::optional<double> kn;    ///< normal stiffness, N/m
  std::optional<double> ks;    ///< shear stiffness, N/m (default kn / kratio)
  std::optional<double> emod;  ///< effective modulus E*, Pa
  double kratio = 1.0;         ///< kn / ks
  double damping_normal = 0.0;  ///< normal dashpot, fraction of critical damping
  double damping_shear = 0.0;   ///< shear dashpot, fraction of critical damping
  double gamma_normal = 0.0;    ///< normal dashpot as damping rate per effective mass, 1/s
  double gamma_shear = 0.0;     ///< shear dashpot as damping rate per effective mass, 1/s
  double friction = 0.0;        ///< Coulomb coefficient mu
  bool no_tension = false;      ///< clamp the total normal force at zero (PFC dp_mode 1)

  // Effects (engine/contact/contact_effects.hpp, engine/effects/README.md); all off by default.
  enum class Model { linear, hertz_mindlin };
  enum class HertzDamping { none, tsuji, restitution };
  Model model = Model::linear;
  /// Hertz-Mindlin: Young's modulus of material_a and material_b, Pa (infinity = rigid).
  std::array<double, 2> youngs_modulus{0.0, 0.0};
  std::array<double, 2> poisson{0.0, 0.0};  ///< Hertz-Mindlin: Poisson's ratios
  HertzDamping hertz_damping = HertzDamping::none;
  double restitution = 1.0;         ///< Hertz-Mindlin damping target e, (0, 1]
  double rolling_friction = 0.0;    ///< mu_r (PFC rrlinear), 0 = off
  double twisting_friction = 0.0;   ///< twisting coefficient, 0 = off
  double adhesion = 0.0;            ///< constant adhesive force while touching, N
  double fouling_index = 0.0;       ///< FI in [0, 1]
  double fouling_friction_loss = 0.0;  ///< mu_eff = mu (1 - loss FI)
  bool same_body = true;        ///< false: spheres of one body (cluster) never touch each other
};

/// Linear parallel bond (Potyondy & Cundall 2004, PFC5 form) between two materials.
struct Bond {
  std::string material_a, material_b;
  double gap = 0.0;                ///< install between spheres whose surface gap <= gap, m
  double radius_multiplier = 1.0;  ///< lambda: rbar = lambda min(R1, R2)
  std::optional<double> kn;        ///< normal stiffness per area, Pa/m
  std::optional<double> ks;        ///< shear stiffness per area, Pa/m
  std::optional<double> emod;      ///< bond effective modulus E*_bar, Pa: kbar_n = E*_bar / L
  double kratio = 1.0;             ///< kbar_n / kbar_s
  double tensile_strength = 0.0;   ///< sigma_c, Pa
  double cohesion = 0.0;           ///< c, Pa
  double friction_angle = 0.0;     ///< phi, rad
  double moment_factor = 1.0;      ///< beta
  bool same_body_only = true;      ///< bond only spheres of the same body (cluster)
  // Stress corrosion (Potyondy 2007; engine/bond/stress_corrosion.hpp), off when psc_rate = 0.
  double psc_rate = 0.0;       ///< beta1, m/s
  double psc_exponent = 0.0;   ///< beta2
  double psc_threshold = 1.0;  ///< sigma_a / sigma_c
  bool incremental_contact = false;  ///< contact overlap counted from installation (PFC lin_mode 1)
  double damping_normal = 0.0;  ///< viscous bond: normal dashpot, fraction of critical
  double damping_shear = 0.0;   ///< viscous bond: shear dashpot, fraction of critical
  // Non-linear normal response (engine/bond/nonlinear_bond.hpp); all zero: the linear bond.
  double yield_stress = 0.0;     ///< elasto-plastic bond: axial yield stress, Pa (0 = elastic)
  double hardening_ratio = 0.0;  ///< post-yield / elastic tangent (0 = perfectly plastic, 1 = elastic)
  double crack_density = 0.0;    ///< crack closure: compressive stiffness fraction lost when open
  double closure_strain = 0.0;   ///< crack closure: strain scale of closure (0 = closed)
};

/// Fixity and initial motion applied to the spheres of a source.
struct SphereState {
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  std::uint8_t fixity = 0;  ///< FixityBits
};

/// One sphere given by hand.
struct ExplicitSphere {
  Vec3 position = Vec3::Zero();
  double radius = 0.0;
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  BodyId body = -1;
  std::uint8_t fixity = 0;
};

/// Spheres listed explicitly.
struct ExplicitSource {
  std::vector<ExplicitSphere> spheres;
};

/// A regular lattice of equal spheres filling a box.
struct LatticeSource {
  enum class Kind { cubic, hexagonal };
  Kind kind = Kind::cubic;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  double radius = 0.0;
  double spacing = 0.0;  ///< centre distance; 0 means 2 * radius
};

/// One point of a particle size distribution: sieve size and percent passing.
struct SievePoint {
  double size = 0.0;            ///< diameter, m
  double percent_passing = 0.0;  ///< 0..100
};

/// Non-overlapping random spheres in a box, sizes from a distribution, to a target porosity or
/// count. Placement is random sequential addition with a seeded generator.
struct RandomSource {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  double radius_min = 0.0, radius_max = 0.0;  ///< uniform in radius if no PSD is given
  std::vector<SievePoint> psd;                ///< by mass, linear between points
  std::optional<double> porosity;             ///< target porosity of the box
  std::optional<std::int64_t> count;          ///< or a number of spheres
  std::int64_t max_attempts = 1000000;
  /// Place spheres at random without the overlap check (PFC's "ball distribute"): reaches any
  /// porosity; the overlaps are then relaxed by a settling stage.
  bool allow_overlap = false;
};

/// Spheres from a LAMMPS data file (atom_style sphere): diameter, density and position per atom.
struct LammpsDataSource {
  std::string file;
  /// LAMMPS atom type -> material name; every type in the file must be mapped.
  std::vector<std::pair<int, std::string>> type_material;
  /// LAMMPS atom types whose spheres are frozen (all degrees of freedom fixed).
  std::vector<int> frozen_types;
  bool read_velocities = true;
};

/// One breakable cluster from a sphere-cluster template (scenarios/templates/*.csv), scaled so
/// its enclosing sphere has diameter `size`, turned to `orientation`, then rotated by `rotation`
/// (x, then y, then z, rad) and centred (enclosing sphere) at `center`. Its spheres share one body ID (a new one unless `body` is given).
struct ClusterSource {
  /// Pose before `rotation`: the template's own frame, or its rest pose (principal axes long,
  /// intermediate, short along x, y, z: lying on its broadest side under gravity along -z).
  enum class Orientation { template_frame, rest };
  std::string template_file;
  double size = 0.0;  ///< m
  Vec3 center = Vec3::Zero();
  Orientation orientation = Orientation::template_frame;
  Vec3 rotation = Vec3::Zero();
  BodyId body = -1;
};

/// Many breakable clusters (002's 960-stone assembly): templates in shares, sizes by mass from a
/// grading, random orientations, placed without overlap in a box (engine/generate/cluster_assembly).
struct ClusterAssemblySource {
  enum class SizeMeasure { enclosing, volume, sieve };
  std::vector<std::string> template_files;
  std::vector<double> shares;            ///< by number, one per template; empty = equal
  std::vector<SievePoint> psd;           ///< by mass, in the measure `size_measure`
  SizeMeasure size_measure = SizeMeasure::sieve;  ///< what a sieve size means on a cluster
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  std::optional<double> porosity;        ///< 1 - union volume of the clusters / box volume
  std::optional<std::int64_t> count;     ///< or a number of clusters
  std::int64_t max_attempts = 100000;    ///< placement tries per cluster
  /// true: a cluster weighs density x its union volume (each sphere's mass scaled by the template's
  /// union / summed sphere volume); false: every sphere has its full mass (overlaps count twice).
  bool union_mass = true;
};

/// A single geocell pocket (seed 002): a closed wall of bonded spheres around a superellipse plan
/// outline, with four junction zones of a second material (engine/generate/geocell_pocket.hpp).
/// All its spheres share one body ID (a new one unless `body` is given).
struct GeocellPocketSource {
  std::string junction_material;   ///< material of the spheres in the junction zones
  Vec3 center = Vec3::Zero();      ///< plan centre x, y; z = bottom edge of the wall, m
  double length = 0.0;             ///< along x, m
  double width = 0.0;              ///< along y, m
  double height = 0.0;             ///< along z, m
  double sphere_radius = 0.0;      ///< m
  double wall_thickness = 0.0;     ///< m
  double junction_length = 0.0;    ///< extent of a junction zone along the wall, m
  double junction_thickness = 0.0; ///< m
  double shape_exponent = 1.5;     ///< p of |x/a|^p + |y/b|^p = 1
  double spacing = 0.0;            ///< centre distance in the wall, m (0: 1.9 sphere_radius)
  BodyId body = -1;
};

/// A source of spheres of one material.
struct ParticleSource {
  std::string material;  ///< ignored by LammpsDataSource (it maps types)
  SphereState state;
  std::variant<ExplicitSource, LatticeSource, RandomSource, LammpsDataSource, ClusterSource,
               ClusterAssemblySource, GeocellPocketSource>
      kind;
};

/// Infinite plane through `point`; spheres live on the side `normal` points to.
struct PlaneGeometry {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};
/// Planar convex polygon, vertices in order; two-sided.
struct PolygonGeometry {
  std::vector<Vec3> vertices;
};
/// Triangle mesh from an STL file (ASCII or binary); two-sided facets.
struct MeshGeometry {
  std::string file;
  double scale = 1.0;  ///< multiplies the file's coordinates (e.g. 1e-3 for mm)
  Vec3 offset = Vec3::Zero();
};
/// Axis-aligned box made of six polygons (sleepers, platens); spheres contact its outside.
struct BoxGeometry {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
};
/// Disc of radius `radius` centred at `center` with normal `axis`.
struct DiscGeometry {
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.0;
};
/// Cone surface with its apex at `apex` opening along `axis` to `radius` at `height`.
struct ConeGeometry {
  Vec3 apex = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.0;
  double height = 0.0;
  bool capped = true;  ///< close the base with a disc
  double tip_radius = 0.0;  ///< spherical tip tangent to the side, m (0: sharp)
};
/// Open cylinder surface of radius `radius` from `base` along `axis` for `height`.
struct CylinderGeometry {
  Vec3 base = Vec3::Zero();
  Vec3 axis = Vec3::UnitZ();
  double radius = 0.0;
  double height = 0.0;
};

using WallGeometry = std::variant<PlaneGeometry, PolygonGeometry, MeshGeometry, BoxGeometry,
                                  DiscGeometry, ConeGeometry, CylinderGeometry>;

/// How a wall moves.
struct WallMotion {
  enum class Kind { fixed, velocity, sinusoid, servo, cycle_servo };
  Kind kind = Kind::fixed;
  Vec3 velocity = Vec3::Zero();  ///< velocity, and the mean velocity of a sinusoid, m/s
  // Sinusoid: v(t) = velocity + amplitude * direction * sin(2 pi frequency (t - t0) + phase)
  Vec3 direction = Vec3::UnitZ();
  double amplitude = 0.0;  ///< m/s
  double frequency = 0.0;  ///< Hz
  double phase = 0.0;      ///< rad
  // Servo: drive the wall along `direction` so that the contact force on it along -direction
  // (the push of the spheres) reaches the target; target_stress uses `area`.
  std::optional<double> target_force;   ///< N
  std::optional<double> target_stress;  ///< Pa
  double area = 0.0;                    ///< m^2, for stress targets and reports
  double gain = 0.0;                    ///< m/(N s); 0 = derived from contact stiffness (PFC)
  double max_speed = 0.0;               ///< m/s; 0 = unlimited
  /// Time-varying target: stress(t) = target + cyclic_amplitude sin(2 pi cyclic_frequency t)
  double cyclic_amplitude = 0.0;
  double cyclic_frequency = 0.0;
  /// Cycle servo (engine/walls/cycle_servo.hpp): the same cyclic target, met by a sinusoidal
  /// travel corrected once per cycle; the first cycle's travel amplitude, m.
  double travel_amplitude = 0.0;
};

/// A wall: a rigid surface that moves as prescribed.
struct Wall {
  std::string name;
  std::string material;
  WallGeometry geometry;
  WallMotion motion;
  double area = 0.0;  ///< m^2, for the stress the time series reports (0: force only)
  bool enabled = true;  ///< false: not in contact with anything until a stage enables it
};

/// Stop condition on the displacement of a wall from the start of the stage.
struct WallTravel {
  std::string wall;
  double distance = 0.0;  ///< m, magnitude of displacement
};

/// A sphere group selected when a stage starts: the spheres whose centre lies in [lo, hi].
struct GroupDefinition {
  std::string name;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
};

/// Prescribed motion of a sphere group (PFC `ball fix` with `ball attribute velocity`).
struct GroupMotion {
  enum class Kind { fixed, velocity, free };
  Kind kind = Kind::fixed;
  Vec3 velocity = Vec3::Zero();  ///< m/s, for Kind::velocity
  std::uint8_t fixity = 0;       ///< FixityBits held; fixed and velocity default to all six
};

/// A closed region for trimming a generated packing: a box, a cylinder or a closed STL mesh.
struct TrimRegion {
  enum class Kind { box, cylinder, mesh };
  Kind kind = Kind::box;
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< box
  Vec3 base = Vec3::Zero();                   ///< cylinder: centre of the base disc
  Vec3 axis = Vec3::UnitZ();                  ///< cylinder axis (unit)
  double radius = 0.0, height = 0.0;          ///< cylinder, m
  std::string file;                           ///< mesh: STL file
  double scale = 1.0;                         ///< mesh: multiplies the file's coordinates
  Vec3 offset = Vec3::Zero();                 ///< mesh: added after scaling
};

/// A contact law changed while one stage runs (PFC's `contact property`, LIGGGHTS' fix adapt), e.g.
/// high friction while a pile is poured so that it rests looser. Every stage starts from the
/// top-level laws, so the change ends with its stage.
struct ContactChange {
  std::string material_a, material_b;
  std::optional<double> friction;  ///< Coulomb coefficient mu
  std::optional<double> emod;      ///< effective modulus E*, Pa (a law given by emod)
};

/// One stage of a scenario: a number of steps, a settling criterion or a wall travel, with wall
/// motions and actions applied when it starts.
struct Stage {
  std::string name;
  std::optional<std::int64_t> steps;   ///< run exactly this many steps
  std::optional<double> duration;      ///< or this much simulated time, s
  std::optional<double> solve_ratio;   ///< or until mean unbalanced / mean contact force <= this
  std::optional<WallTravel> travel;    ///< or until a wall has travelled this far
  std::int64_t max_steps = 0;          ///< hard limit for the open-ended criteria (0 = none)
  std::vector<std::pair<std::string, WallMotion>> wall_motion;  ///< set when the stage starts
  std::vector<std::string> enable_walls;   ///< walls switched on when the stage starts
  std::vector<std::string> disable_walls;  ///< walls switched off when the stage starts
  /// Particle sources generated when the stage starts (engine/scenario/stage_particles.hpp):
  /// placed around the spheres already in place, with new IDs and body IDs.
  std::vector<ParticleSource> add_particles;
  /// Raise each fixed-position source of add_particles along +z by the least distance that clears
  /// the spheres in place (false: an overlap is an error).
  bool add_lift = false;
  bool install_bonds = false;          ///< install parallel bonds when the stage starts
  bool zero_velocities = false;        ///< zero sphere velocities when the stage starts
  std::optional<double> local_damping;  ///< overrides the global value for this stage
  double viscous_damping = 0.0;         ///< settling aid for this stage, 1/s (StepSettings)
  std::optional<Vec3> gravity;          ///< overrides gravity for this stage
  std::vector<ContactChange> contacts;  ///< contact laws changed for this stage only
  /// Start actions, in this order: trim, add particles, install bonds, define groups, fix
  /// rotation, group motions.
  std::optional<TrimRegion> trim;       ///< delete spheres whose centre lies outside (before bonds)
  std::vector<GroupDefinition> groups;  ///< (re)select these groups
  bool rotation_fixed = false;          ///< hold the rotation of every sphere from now on
  std::vector<std::pair<std::string, GroupMotion>> group_motion;  ///< set when the stage starts
};

/// The laboratory test a scenario performs, so a run reports its curve and its numbers (UCS,
/// tensile strip, point load). The force and gauge members name walls (or sphere groups).
struct Measure {
  enum class Test { compression, tension, point_load, cyclic };
  Test test = Test::compression;
  std::string stage;                  ///< the stage whose curve is recorded
  Vec3 axis = Vec3::UnitZ();          ///< loading axis (unit; its sign does not matter)
  std::vector<std::string> force;     ///< members whose axial force magnitudes are averaged
  std::array<std::string, 2> gauge;   ///< two members whose separation along the axis is the gauge
  std::optional<double> length;       ///< gauge length, m (unset: separation at the stage start)
  double area = 0.0;                  ///< cross-section for stress, m^2 (compression, tension)
  double diameter = 0.0;              ///< point load: equivalent diameter De, m (Is = P / De^2)
  double modulus_lo = 0.1, modulus_hi = 0.5;  ///< secant modulus between these fractions of the peak
  double frequency = 0.0;  ///< cyclic: load frequency, Hz; one point is kept at the end of each cycle
};

/// Time-step control: the step comes from the model unless fixed.
struct Timestep {
  std::optional<double> fixed;   ///< s
  double safety = 0.8;           ///< dt = safety * critical when not fixed
  bool allow_above_critical = false;
};

/// Density (mass) scaling for quasi-static runs: inertial masses are scaled, gravity is not.
struct MassScaling {
  double factor = 1.0;                ///< uniform multiplier of inertial mass and inertia
  std::optional<double> target_step;  ///< or: scale each sphere so its critical step is this, s
  /// Steps between re-scalings with target_step: new contacts stiffen a sphere in between.
  std::int64_t rescale_every = 1000;
};

/// A porosity measurement sphere (PFC `measure`).
struct PorositySphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;  ///< m
};

/// Output files and progress.
struct Output {
  std::string directory = "out";
  std::int64_t timeseries_every = 1000;  ///< steps between time-series rows
  bool breaks = true;                    ///< write the bond-break event log
  double progress_seconds = 10.0;        ///< wall-clock seconds between progress lines
  std::int64_t snapshot_every = 0;       ///< steps between per-rank HDF5 snapshots (0 = none)
  /// Porosity measured in these spheres at every stage end (porosity.csv) and in the time series.
  std::vector<PorositySphere> porosity_spheres;
};

/// How the domain is split among MPI ranks (ignored on one rank).
struct Decomposition {
  enum class Method { bisection, metis };
  Method method = Method::bisection;
  double rebalance_threshold = 1.1;  ///< repartition when max/mean rank work exceeds this
  std::int64_t rebalance_every = 10;  ///< check every this many neighbour rebuilds (0 = never)
  std::array<bool, 3> cut_axes = {true, true, true};  ///< axes bisection may cut (x, y, z)
  std::int64_t cells_per_cutoff = 2;  ///< partition cells per ghost cutoff (ghost stencil reach)
};

/// The whole scenario.
struct Scenario {
  std::string name;
  std::string source_file;  ///< where it came from (for messages and snapshots)
  std::string source_text;  ///< the full text it was parsed from
  std::vector<std::string> overrides;  ///< `key.path=value` overrides applied on top, in order
  std::uint64_t seed = 1;

  Vec3 domain_lo = Vec3::Zero(), domain_hi = Vec3::Zero();
  std::array<bool, 3> periodic{false, false, false};
  bool delete_outside = false;  ///< domain.delete_outside
  Vec3 gravity = Vec3::Zero();
  Timestep timestep;
  MassScaling mass_scaling;
  double local_damping = 0.0;  ///< PFC local damping coefficient alpha
  double skin = 0.0;           ///< Verlet skin, m; 0 = 0.1 * smallest diameter

  std::vector<Material> materials;
  std::vector<Contact> contacts;
  std::vector<Bond> bonds;
  std::vector<ParticleSource> particles;
  std::vector<Wall> walls;
  std::vector<Stage> stages;
  Output output;
  Decomposition decomposition;
  std::optional<Measure> measure;
};

}  // namespace ballast::spec
