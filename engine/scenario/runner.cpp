#include "engine/scenario/runner.hpp"

#include "engine/generate/specimen.hpp"
#include "engine/scenario/builder.hpp"
#include "engine/scenario/stage_particles.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace ballast {
namespace {

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g s", s);
  return buf;
}

SpecimenRegion make_region(const spec::TrimRegion& r) {
  switch (r.kind) {
    case spec::TrimRegion::Kind::box: return SpecimenRegion::box(r.lo, r.hi);
    case spec::TrimRegion::Kind::cylinder: return SpecimenRegion::cylinder(r.base, r.axis, r.radius, r.height);
    case spec::TrimRegion::Kind::mesh: return SpecimenRegion::stl(r.file, r.scale, r.offset);
  }
  return SpecimenRegion::box(r.lo, r.hi);
}

std::uint8_t motion_fixity(const spec::GroupMotion& m) {
  if (m.kind == spec::GroupMotion::Kind::free) return 0;
  return m.fixity != 0 ? m.fixity : static_cast<std::uint8_t>(fix_all);
}

}  // namespace

void ScenarioRunner::prepare() {
  system_.prepare();
  choose_timestep(nullptr);
  system_.initialize();
}

void ScenarioRunner::choose_timestep(const spec::Stage* stage) {
  const auto& ts = scenario_.timestep;
  const auto& ms = scenario_.mass_scaling;
  if (ms.target_step) {
    // Density scaling: the step is given, the inertial masses follow.
    system_.settings.dt = *ms.target_step;
    system_.scale_inertia_for_step(*ms.target_step, ts.safety);
    return;
  }
  const double critical = system_.critical_timestep();
  if (ts.fixed) {
    if (*ts.fixed > critical && !ts.allow_above_critical) {
      throw UnsafeTimestep("timestep.fixed = " + seconds_text(*ts.fixed) + " exceeds the critical time step " +
                           seconds_text(critical) + (stage ? " at the start of stage '" + stage->name + "'" : "") +
                           "; lower it, use timestep.safety, or set timestep.allow_above_critical: true");
    }
    system_.settings.dt = *ts.fixed;
  } else {
    system_.settings.dt = ts.safety * critical;
  }
}

Wall& ScenarioRunner::wall_named(const std::string& name, const std::string& stage_name) {
  for (auto& w : system_.walls)
    if (w.name() == name) return w;
  throw std::invalid_argument("stage '" + stage_name + "': no wall named '" + name + "'");
}

void ScenarioRunner::start_stage(const spec::Stage& stage, std::size_t index) {
  // First: bonds installed below take their incremental contacts' stiffness from these laws.
  apply_stage_settings(stage);
  if (stage.zero_velocities) {
    auto& p = system_.particles;
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      if (p.fixity[i] == 0) {
        p.v[i].setZero();
        p.w[i].setZero();
      }
    }
  }
  if (stage.trim) trim_to_region(system_, make_region(*stage.trim));
  if (!stage.add_particles.empty()) add_stage_particles(scenario_, index, system_);
  if (stage.install_bonds) system_.install_bonds();
  apply_group_actions(stage, true);
  for (const auto& [name, motion] : stage.wall_motion) {
    Wall& w = wall_named(name, stage.name);
    w.set_drive(make_drive(motion, w.area(), system_.time));
  }
  // PFC's wall delete / wall create: the contact search must see the new set of walls.
  for (const auto& name : stage.disable_walls) wall_named(name, stage.name).set_enabled(false);
  for (const auto& name : stage.enable_walls) wall_named(name, stage.name).set_enabled(true);
  if (!stage.disable_walls.empty() || !stage.enable_walls.empty()) system_.request_rebuild();
  // New bonds, contacts or spheres change the stiffness: the step is checked again (with a target
  // step this gives new spheres their inertial masses before they move).
  if (stage.install_bonds || !stage.add_particles.empty() || !scenario_.timestep.fixed) choose_timestep(&stage);
}

void ScenarioRunner::apply_stage_settings(const spec::Stage& stage) {
  system_.settings.local_damping = stage.local_damping.value_or(scenario_.local_damping);
  system_.settings.viscous_damping = stage.viscous_damping;
  system_.settings.gravity = stage.gravity.value_or(scenario_.gravity);
  LawTable& laws = system_.laws;
  laws.contact_laws = top_level_contact_laws_;
  for (const auto& change : stage.contacts) {
    const auto a = laws.find_material(change.material_a);
    const auto b = laws.find_material(change.material_b);
    const LinearContactLaw* found = a && b ? laws.contact(*a, *b) : nullptr;
    if (found == nullptr)
      throw std::invalid_argument("stage '" + stage.name + "': no contact law for [" + change.material_a + ", " +
                                  change.material_b + "] to change");
    auto& law = laws.contact_laws[static_cast<std::size_t>(found - laws.contact_laws.data())];
    if (change.friction) law.mu = *change.friction;
    if (change.emod) {
      if (!law.deformability)
        throw std::invalid_argument("stage '" + stage.name + "': the law for [" + change.material_a + ", " +
                                    change.material_b + "] is not given by emod");
      law.emod = *change.emod;
    }
  }
}

void ScenarioRunner::apply_group_actions(const spec::Stage& stage, bool select) {
  for (const auto& g : stage.groups) {
    if (select) {
      system_.define_group(g.name, g.lo, g.hi);
    } else {
      system_.register_group(g.name);
    }
  }
  if (stage.rotation_fixed) system_.fix_rotation_of_all(select);
  for (const auto& [name, motion] : stage.group_motion) {
    if (system_.find_group(name) == nullptr)
      throw std::invalid_argument("stage '" + stage.name + "': no sphere group named '" + name + "'");
    const Vec3 v = motion.kind == spec::GroupMotion::Kind::velocity ? motion.velocity : Vec3::Zero();
    system_.set_group_motion(name, motion_fixity(motion), v, select);
  }
}

void ScenarioRunner::run(RunObserver& observer, std::size_t first_stage) { run_from(observer, first_stage, nullptr); }

void ScenarioRunner::resume(RunObserver& observer, const ResumePoint& at) {
  if (at.progress.index >= scenario_.stages.size())
    throw std::invalid_argument("resume: stage " + std::to_string(at.progress.index) + " is not in the scenario");
  run_from(observer, at.progress.index, &at);
}

void ScenarioRunner::run_from(RunObserver& observer, std::size_t first_stage, const ResumePoint* at) {
  if (!system_.initialized()) prepare();
  observer.run_started(system_);
  for (std::size_t s = first_stage; s < scenario_.stages.size() && !stop_requested_; ++s) {
    const spec::Stage& stage = scenario_.stages[s];
    const bool resumed = at != nullptr && s == first_stage;
    StageProgress prog;
    prog.index = s;
    prog.stage = &stage;
    const Wall* travel_wall = stage.travel ? &wall_named(stage.travel->wall, stage.name) : nullptr;
    if (resumed) {
      // Group membership and fixity came back with the spheres; names, bits and prescribed
      // velocities are replayed from the stages so far (prescribed displacements restart at 0).
      for (std::size_t k = 0; k <= s; ++k) apply_group_actions(scenario_.stages[k], false);
      apply_stage_settings(stage);
      prog.steps = at->progress.steps;
      prog.start_time = at->progress.start_time;
      prog.travel_start = at->progress.travel_start;
    } else {
      start_stage(stage, s);
      prog.start_time = system_.time;
      prog.travel_start = travel_wall ? travel_wall->displacement() : Vec3::Zero();
    }
    const double t0 = prog.start_time;
    const Vec3 travel_start = prog.travel_start;
    // The fraction done by whichever of the stage's criteria is furthest along (-1 when unknown).
    auto fraction_done = [&] {
      double fraction = -1.0;
      if (stage.steps) fraction = static_cast<double>(prog.steps) / static_cast<double>(std::max<std::int64_t>(*stage.steps, 1));
      if (stage.duration) fraction = std::max(fraction, (system_.time - t0) / *stage.duration);
      if (travel_wall)
        fraction = std::max(fraction, (travel_wall->displacement() - travel_start).norm() / stage.travel->distance);
      if (fraction < 0.0 && stage.max_steps > 0)
        fraction = static_cast<double>(prog.steps) / static_cast<double>(stage.max_steps);
      return std::min(fraction, 1.0);
    };
    // A resumed stage starts part-done; observers see how far (the ETA counts only what is left).
    if (resumed) prog.fraction = fraction_done();
    observer.stage_started(system_, prog);

    bool met = false;
    while (!stop_requested_) {
      if (stage.steps && prog.steps >= *stage.steps) met = true;
      if (stage.duration && system_.time - t0 >= *stage.duration - 0.5 * system_.settings.dt) met = true;
      if (travel_wall && (travel_wall->displacement() - travel_start).norm() >= stage.travel->distance) met = true;
      if (stage.solve_ratio && prog.steps > 0 && prog.steps % ratio_interval == 0) {
        prog.solve_ratio = system_.solve_ratio();
        if (prog.solve_ratio <= *stage.solve_ratio) met = true;
      }
      if (met) break;
      if (stage.max_steps > 0 && prog.steps >= stage.max_steps) break;

      if (scenario_.mass_scaling.target_step && prog.steps > 0 && prog.steps % scenario_.mass_scaling.rescale_every == 0)
        choose_timestep(&stage);
      // Snapshots follow a forced neighbour rebuild, so a restart (which must rebuild) continues
      // with the same list as the original run: bit-identical at the same rank count.
      const auto every = scenario_.output.snapshot_every;
      if (every > 0 && (system_.step + 1) % every == 0) system_.request_rebuild();
      system_.advance();
      ++prog.steps;
      if (stop_flag_ != nullptr && prog.steps % 16 == 0 && system_.reducer().any(*stop_flag_ != 0))
        stop_requested_ = true;

      prog.fraction = fraction_done();
      observer.step_done(system_, prog);
    }
    if (stop_requested_) observer.run_interrupted(system_, prog);
    observer.stage_finished(system_, prog, met);
  }
  observer.run_finished(system_);
}

}  // namespace ballast
