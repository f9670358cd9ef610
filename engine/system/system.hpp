#pragma once
// The running model: spheres, laws, bonds, walls, and the time step that ties them together.

#include "engine/bond/bond_store.hpp"
#include "engine/contact/contact_history.hpp"
#include "engine/core/body_record.hpp"
#include "engine/contact/effect_contact.hpp"
#include "engine/contact/linear_contact.hpp"
#include "engine/core/comm.hpp"
#include "engine/core/domain.hpp"
#include "engine/core/id_map.hpp"
#include "engine/core/particles.hpp"
#include "engine/neighbor/neighbor_list.hpp"
#include "engine/system/bond_batch.hpp"
#include "engine/system/contact_batch.hpp"
#include "engine/system/serial_halo.hpp"
#include "engine/system/sphere_group.hpp"
#include "engine/system/timers.hpp"
#include "engine/walls/wall.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ballast {

struct RestoredState;  // engine/system/system_state.hpp

/// Energy bookkeeping. Cumulative terms only grow; the rest are evaluated on demand.
struct EnergyLedger {
  double slip = 0.0;           ///< dissipated by Coulomb slip, J
  double dashpot = 0.0;        ///< dissipated by contact dashpots, J
  double local_damping = 0.0;  ///< dissipated by local damping, J
  double wall_work = 0.0;      ///< work done on the spheres by moving walls, J
  double bond_released = 0.0;  ///< strain energy lost when bonds broke, J
};

/// A snapshot of global quantities (reduced over ranks).
struct SystemStats {
  double kinetic = 0.0;        ///< translational + rotational kinetic energy (gravitational mass), J
  double potential = 0.0;      ///< gravitational potential energy relative to the origin, J
  double contact_strain = 0.0;  ///< strain energy in contact springs, J
  double bond_strain = 0.0;    ///< strain energy in intact bonds, J
  std::int64_t spheres = 0;
  std::int64_t contacts = 0;   ///< touching sphere-sphere pairs
  std::int64_t wall_contacts = 0;
  std::int64_t bonds_intact = 0;
  std::int64_t bonds_broken = 0;
  double max_overlap_ratio = 0.0;  ///< largest overlap / smaller radius
};

/// Material names and which contact and bond law applies to each material pair.
struct LawTable {
  std::vector<std::string> material_names;
  std::vector<double> material_density;
  std::vector<LinearContactLaw> contact_laws;
  std::vector<int> contact_of_pair;  ///< nmat x nmat, -1 = no law
  std::vector<ParallelBondLaw> bond_laws;
  std::vector<int> bond_of_pair;     ///< nmat x nmat, -1 = no bond

  [[nodiscard]] std::size_t material_count() const { return material_names.size(); }
  /// Adds a material and returns its index.
  MaterialIndex add_material(const std::string& name, double density);
  [[nodiscard]] std::optional<MaterialIndex> find_material(const std::string& name) const;
  void set_contact(MaterialIndex a, MaterialIndex b, const LinearContactLaw& law);
  void set_bond(MaterialIndex a, MaterialIndex b, const ParallelBondLaw& law);
  [[nodiscard]] const LinearContactLaw* contact(MaterialIndex a, MaterialIndex b) const {
    const int k = contact_of_pair[static_cast<std::size_t>(a) * material_count() + static_cast<std::size_t>(b)];
    return k < 0 ? nullptr : &contact_laws[static_cast<std::size_t>(k)];
  }
  [[nodiscard]] const ParallelBondLaw* bond(MaterialIndex a, MaterialIndex b) const {
    const int k = bond_of_pair[static_cast<std::size_t>(a) * material_count() + static_cast<std::size_t>(b)];
    return k < 0 ? nullptr : &bond_laws[static_cast<std::size_t>(k)];
  }
};

/// Settings of the time integration.
struct StepSettings {
  double dt = 0.0;              ///< s
  Vec3 gravity = Vec3::Zero();  ///< m/s^2
  double local_damping = 0.0;   ///< alpha
  /// Viscous (absolute-velocity) damping rate, 1/s: F = -rate m v, T = -rate I w with the
  /// inertial masses. Local damping leaves steady motion alone (a cluster rolling on a floor,
  /// a pile creeping at constant speed); this settling aid stops it. 0 = off.
  double viscous_damping = 0.0;
  double skin = 0.0;            ///< m
  double sort_every = 1;       ///< reorder spheres by cell every this many rebuilds (0 = never)
};

/// The running model. Call initialize() after filling particles, laws, bonds and walls.
class System {
 public:
  System();

  Particles particles;
  Domain domain;
  LawTable laws;
  BondStore bonds;
  std::vector<Wall> walls;
  StepSettings settings;
  std::int64_t step = 0;
  double time = 0.0;
  EnergyLedger energy;
  PhaseTimers timers;
  /// Template and sizes of each generated cluster body (filled by the builder; not per sphere).
  std::vector<BodyRecord> body_records;

  /// Uses `halo` for migration, ghosts and reductions (the serial halo by default). Not owned.
  void set_halo(Halo* halo) { halo_ = halo; }
  [[nodiscard]] const Reducer& reducer() const { return halo_->reducer(); }

  /// Validates the model and builds the first neighbour list (no forces yet, so the time step
  /// can be chosen from the contacts found).
  void prepare();
  /// prepare() if needed, then computes the initial forces. Needs a positive time step.
  void initialize();
  [[nodiscard]] bool initialized() const { return initialized_; }
  /// Advances one time step (velocity Verlet).
  void advance();
  /// Advances n steps.
  void run(std::int64_t n) {
    for (std::int64_t k = 0; k < n; ++k) advance();
  }

  /// Installs parallel bonds between sphere pairs whose surface gap is within the bond gap of
  /// their material pair's bond law; returns how many were added (over all ranks).
  std::int64_t install_bonds();

  /// Critical time step of the current model (reduced minimum), s.
  [[nodiscard]] double critical_timestep() const;
  /// Mean unbalanced force over free spheres divided by mean contact force (PFC's ratio).
  [[nodiscard]] double solve_ratio() const;
  /// Energies and counts, reduced over ranks.
  [[nodiscard]] SystemStats stats() const;
  /// Scales inertial masses uniformly by `factor` (1 = physical).
  void scale_inertia(double factor);
  /// PFC-style density scaling: inertial mass and inertia of each sphere raised so that its own
  /// critical step is at least dt / safety, from the stiffness of its current contacts and bonds.
  void scale_inertia_for_step(double dt, double safety);

  /// Sphere groups (sphere_groups.cpp), in the order they were defined.
  [[nodiscard]] const std::vector<SphereGroup>& groups() const { return groups_; }
  /// The group named `name`, or nullptr.
  [[nodiscard]] const SphereGroup* find_group(const std::string& name) const;
  /// Defines group `name` as the owned spheres whose centre lies in the box [lo, hi] now (PFC
  /// `ball group ... range`); returns its member count over all ranks. Redefining a name
  /// reselects its members and keeps its bit. Throws std::invalid_argument beyond max_groups.
  std::int64_t define_group(const std::string& name, const Vec3& lo, const Vec3& hi);
  /// Registers a group whose members already carry its bit (a restart); no selection.
  void register_group(const std::string& name);
  /// Prescribes the motion of a group's members (PFC `ball fix` + `ball attribute velocity`):
  /// the components in `fixity` are no longer integrated; fixed translation components move at
  /// `velocity`, fixed rotation components are held at rest. The group's previous fixity is
  /// released first; `fixity` 0 frees the group. Throws std::invalid_argument for an unknown name.
  /// With `apply` false only the group's record changes (a restart, whose spheres already carry
  /// their fixity and velocity), so the neighbour list stays as restored.
  void set_group_motion(const std::string& name, std::uint8_t fixity, const Vec3& velocity, bool apply = true);
  /// Holds the rotation of every sphere fixed (the seed's geocell specimens); `apply` as above.
  void fix_rotation_of_all(bool apply = true);
  /// Deletes the owned spheres for which `outside(x)` is true (trimming a generated packing to
  /// its surface) and rebuilds; returns how many went, over all ranks. Only before bonds exist.
  template <class Predicate>
  std::int64_t remove_spheres(const Predicate& outside);

  /// Adds owned spheres to a running model (a stage's `add_particles`): `fill(particles)` appends
  /// them with Particles::add (no ghosts exist while it runs); then the neighbour list is rebuilt,
  /// spheres migrate to their owners, and forces are computed at the current positions, so the
  /// next step integrates the new spheres with their weight and contacts. Collective: call on
  /// every rank (a rank may add none). Returns how many were added, over all ranks.
  template <class Fill>
  std::int64_t add_spheres(const Fill& fill);

  /// Forces a neighbour rebuild at the next step (after adding or removing spheres).
  void request_rebuild() { rebuild_requested_ = true; }
  [[nodiscard]] std::int64_t rebuild_count() const { return rebuilds_; }
  /// Spheres deleted because they left the domain (Domain::delete_outside), over all ranks.
  [[nodiscard]] std::int64_t lost_spheres() const { return lost_spheres_; }
  /// Their bonds, deleted with them (not failures: they are not in the break log).
  [[nodiscard]] std::int64_t lost_bonds() const { return lost_bonds_; }
  [[nodiscard]] const NeighborList& neighbors() const { return neighbors_; }
  /// Normal force of pair k of the neighbour list, N (0 if not touching).
  [[nodiscard]] double pair_normal_force(std::size_t k) const { return pair_fn_[k]; }
  /// Shear force history of pair k, N.
  [[nodiscard]] const Vec3& pair_shear(std::size_t k) const { return pair_shear_[k]; }
  /// Effect history of pair k (ContactEffects slots), or nullptr when no effect is on.
  [[nodiscard]] const double* pair_effect_history(std::size_t k) const {
    return effect_width_ > 0 ? pair_extra_.data() + k * static_cast<std::size_t>(effect_width_) : nullptr;
  }
  /// Doubles of saved history per contact: 3 (shear) plus the effect history when an effect is on.
  [[nodiscard]] int history_width() const { return 3 + effect_width_; }
  /// Saves live contact history into `history` by key (used by snapshots and migration).
  void save_contact_history(ContactHistory& history) const;
  /// Saves live wall-contact history (key: sphere ID, wall index, feature) into `history`.
  void save_wall_contact_history(ContactHistory& history) const;  // system_state.cpp
  /// Replaces the dynamic state by a snapshot's (restart) and rebuilds the neighbour list as the
  /// original run did at that step; forces come from the snapshot. system_state.cpp.
  void restore(const RestoredState& state);

 private:
  struct WallSlot {
    std::uint32_t feature = 0;
    bool used = false;
    Vec3 shear = Vec3::Zero();
    std::array<double, ContactEffects::history_size> extra{};  ///< effect history
    double normal_force = 0.0;  ///< of this step, N (compression positive); not history
  };
  static constexpr int wall_slots = 4;
  /// The contact law of one sphere pair with its stiffnesses (law nullptr: no interaction).
  struct PairLaw {
    const LinearContactLaw* law = nullptr;
    double kn = 0.0;
    double ks = 0.0;
  };
  /// A sphere near a wall, with a few history slots keyed by wall feature.
  struct WallCandidate {
    std::uint32_t sphere = 0;
    std::uint32_t wall = 0;
    std::array<WallSlot, wall_slots> slots{};
  };

  void rebuild();
  /// Migration, ghosts and a new list from the saved histories (steps 2-3 of rebuild()).
  void rebuild_from_saved(bool sort);
  [[nodiscard]] bool rebuild_needed() const;
  /// How the contact laws treat a pair of materials a, b in the neighbour list.
  [[nodiscard]] PairExclusion::Rule exclusion_rule(std::size_t a, std::size_t b) const;
  /// The pairs the current laws never evaluate (for the next list).
  [[nodiscard]] PairExclusion contact_exclusion() const;
  /// Whether the list was built for the current laws (checked every step, without allocating).
  [[nodiscard]] bool exclusion_current() const;
  /// Forces at the current positions; `dt` is the step over which the incremental laws (shear
  /// springs, bonds) advance their history: settings.dt in advance(), 0 in initialize().
  void compute_forces(double dt);
  void compute_contacts(double dt);
  /// The sphere-sphere pair loop; `law_of(i, j)` gives the PairLaw of a touching pair.
  template <class LawOf>
  void sphere_contacts(double dt, const LawOf& law_of);
  /// A law whose dashpot settings every pair of local materials shares, when all of their laws
  /// are plain linear ones (no effects), or nullptr. The batch takes kn, ks and mu per entry.
  [[nodiscard]] const LinearContactLaw* batchable_contact_laws();
  /// The pair loop for plain linear laws: touching pairs are gathered into batches evaluated in
  /// SIMD lanes (see contact_batch.hpp); `dashpots` gives the shared dashpot settings.
  void batched_contacts(double dt, const LinearContactLaw& dashpots);
  /// Appends the touching pairs among list entries [k0, k1) of sphere i to `b` (partner and
  /// list index); clears the history of the pairs that came apart.
  void gather_touching(std::size_t i, std::uint32_t k0, std::uint32_t k1, ContactBatch& b);
  /// Fills offsets, radii, velocities, masses, shear, stiffnesses and friction of batch entries
  /// [start, b.count) of sphere i.
  void gather_state(std::size_t i, std::size_t start, ContactBatch& b) const;
  /// Evaluates the gathered batch and adds its forces, in batch order; empties the batch.
  void flush_batch(double dt, const LinearContactLaw& law, double& slip, double& dash);
  /// Sizes the pair scratch and marks the pairs that carry history (once per rebuild).
  void refresh_history_flags();
  /// Writes the list positions k of sphere i's touching pairs into `touching` and returns how
  /// many; clears the history of listed pairs that came apart.
  std::uint32_t touching_partners(std::size_t i, std::uint32_t* touching);
  /// True if a contact law of the table has an effect switched on (effects.any()).
  [[nodiscard]] bool contact_effects_on() const;
  /// The scalar pair loop for laws with effects (effect_contact.hpp); plain linear pairs among
  /// them are evaluated by the same function.
  void effect_contacts(double dt);
  void compute_bonds(double dt);
  /// The bond loop for the linear bond without dashpot or corrosion: acting bonds are gathered
  /// into batches evaluated in SIMD lanes (bond_batch.hpp) and scattered back in bond order.
  void batched_bonds(double dt);
  void flush_bond_batch(double dt);
  /// Logs bond k's failure (`res`: mode and stresses; `centre`: the bond's centre), books the
  /// strain energy it released and marks it broken.
  void break_bond(std::size_t k, const Vec3& centre, const BondResult& res, double dt, double released);
  /// Shrinks bond k by stress corrosion at stress sigma over dt (bond_effects.cpp).
  void corrode_bond(std::size_t k, double sigma, double dt);
  /// Dashpot force on j of bond k (viscous bond, bond_effects.cpp); books its dissipation.
  [[nodiscard]] Vec3 bond_dashpot(std::size_t k, const Vec3& n, const Vec3& v_rel, double dt);
  /// Bond k's update under its own law: the non-linear normal response when that law has one
  /// (nonlinear_bond.hpp), else the linear bond (bond_effects.cpp).
  [[nodiscard]] BondResult evaluate_bond_law(std::size_t k, const Vec3& n, const Vec3& v_rel, const Vec3& w_rel,
                                             double dt);
  /// Strain energy of intact bond k under its own law (crack closure: the integral of its
  /// non-linear normal force), J.
  [[nodiscard]] double bond_energy(std::size_t k) const;
  void compute_wall_contacts(double dt);
  /// True on every rank if some rank logged a break since `breaks_before_` (read from the wall
  /// reduction's count where there are walls).
  [[nodiscard]] bool breaks_anywhere() const;
  /// Sets BreakEvent::body_load of the breaks logged since `breaks_before_` (break_loads.cpp).
  /// Collective; runs only on steps with a break.
  void record_break_loads();
  void first_half_kick_and_drift();
  /// Sums the unbalanced force, applies local damping and the second half kick in one pass.
  void damp_and_second_half_kick();
  void restore_history();
  void measure_work();
  void find_wall_candidates();
  void map_ids();
  [[nodiscard]] double ghost_cutoff() const;
  /// Contact effective mass from the summed contact inverse masses of spheres i and j.
  [[nodiscard]] double effective_mass(double inv_sum, std::size_t i, std::size_t j) const;

  SerialHalo serial_halo_;
  Halo* halo_ = nullptr;
  NeighborList neighbors_;
  std::vector<Vec3> pair_shear_;
  std::vector<double> pair_fn_;
  std::size_t breaks_before_ = 0;     ///< bonds.breaks.size() when this step's bonds began
  double breaks_counted_by_walls_ = -1.0;  ///< this step's global break count, from the wall sum
  /// Unit axis (i to j) and centre distance of each bond this step, scratch of compute_bonds().
  struct BondAxis {
    Vec3 n = Vec3::Zero();
    double r = 0.0;
  };
  std::vector<BondAxis> bond_axis_;
  std::vector<BodyId> broken_bodies_;  ///< scratch of record_break_loads()
  std::vector<double> body_loads_;     ///< scratch of record_break_loads()
  int effect_width_ = 0;            ///< ContactEffects::history_size when an effect is on, else 0
  std::vector<double> pair_extra_;  ///< effect history, effect_width_ per pair
  std::vector<WallCandidate> wall_candidates_;
  ContactHistory saved_contacts_{3};
  ContactHistory saved_wall_contacts_{3};
  IdMap ids_;
  std::vector<Vec3> x_at_rebuild_;
  std::vector<double> work_;  ///< per owned sphere, for load balancing
  std::vector<double> work_scratch_;
  /// Inverse inertial mass for contact effective masses: 0 for spheres fixed in translation, so
  /// m_eff = 1 / (a_i + a_j) is the free partner's mass (LAMMPS' rule for frozen spheres).
  std::vector<double> contact_inv_mass_;
  std::vector<std::size_t> order_;
  Particles sort_scratch_;
  std::int64_t rebuilds_ = 0;
  std::int64_t lost_spheres_ = 0;
  std::int64_t lost_bonds_ = 0;
  bool rebuild_requested_ = true;
  bool initialized_ = false;
  bool prepared_ = false;
  std::vector<double> wall_reduce_;
  /// Largest squared displacement of an owned sphere since the last rebuild, tracked by the
  /// drift so that rebuild_needed() does not sweep the positions again.
  double max_drift2_ = 0.0;
  /// Rebuild count at which the drift reset the owned forces to the weight (-1: not reset).
  std::int64_t forces_reset_at_ = -1;
  std::unique_ptr<ContactBatch> batch_;      ///< gathered touching pairs (allocated once)
  std::unique_ptr<BondBatch> bond_batch_;    ///< gathered acting bonds (allocated once)
  std::vector<std::uint32_t> touching_;     ///< scratch of touching_partners()
  std::vector<std::uint8_t> has_history_;   ///< per pair: shear or normal force may be nonzero
  std::int64_t history_flags_at_ = -1;      ///< rebuild count has_history_ is for
  std::vector<std::uint8_t> material_present_;  ///< per material: used by a local sphere
  std::int64_t materials_seen_at_ = -1;         ///< rebuild count material_present_ is for
  double unbalanced_sum_ = 0.0;      ///< sum of |net force| over free owned spheres, last step
  std::int64_t unbalanced_count_ = 0;
  void sphere_stiffness(std::vector<double>& k_tran, std::vector<double>& k_rot) const;
  /// Sums the force on every group from the current forces (before damping), over ranks.
  void measure_groups();
  /// Advances the prescribed displacement of the groups by one step.
  void advance_groups();
  /// Compacts the owned spheres to those with keep[i] != 0 and rebuilds (sphere_groups.cpp).
  std::int64_t remove_marked(const std::vector<std::uint8_t>& keep);
  /// After spheres were removed or added: a fresh list (contact history kept) and forces.
  void rebuild_after_sphere_change();
  /// Deletes the owned spheres beyond the domain (delete_outside) and every bond to them, on any
  /// rank. Collective; called by a rebuild after the histories are saved by key.
  void delete_spheres_outside();
  /// Saves the contact histories by key and drops the ghosts, so spheres can be appended.
  void begin_adding();
  /// Rebuilds after spheres [owned_before, n_owned) were appended; returns the count over ranks.
  std::int64_t finish_adding(std::size_t owned_before);

  std::vector<SphereGroup> groups_;
  std::vector<double> group_reduce_;
  bool rotation_fixed_all_ = false;
};

template <class Predicate>
std::int64_t System::remove_spheres(const Predicate& outside) {
  std::vector<std::uint8_t> keep(particles.n_owned, 1);
  for (std::size_t i = 0; i < particles.n_owned; ++i) keep[i] = outside(particles.x[i]) ? 0 : 1;
  return remove_marked(keep);
}

template <class Fill>
std::int64_t System::add_spheres(const Fill& fill) {
  begin_adding();
  const std::size_t before = particles.n_owned;
  fill(particles);
  return finish_adding(before);
}

}  // namespace ballast
