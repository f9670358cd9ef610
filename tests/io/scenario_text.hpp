#pragma once
// A valid scenario using every section of the schema, shared by the reader and fuzz tests.

#include <string>

namespace ballast::io::test {

/// The scenario text; tests parse it as "<dir>/scen/chute.yaml".
inline const std::string full_scenario = R"(# Every section of the schema.
name: chute
seed: 42
domain: {lo: [0, 0, 0], hi: [1, 0.5, 2], periodic: [true, false, false]}
gravity: [0, 0, -9.81]
timestep: {fixed: 1.0e-6}
mass_scaling: {factor: 10}
local_damping: 0.7
skin: 0.001
materials:
  - {name: ballast, density: 2500}
  - {name: steel, density: 0}
contacts:
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.5, damping_normal: 0.5, damping_shear: 0.25, friction: 0.28}
  - {materials: [ballast, steel], kn: 1e6, ks: 5e5, gamma_normal: 50, friction: 0.5, no_tension: true}
bonds:
  - materials: [ballast, ballast]
    gap: 2e-8
    radius_multiplier: 0.9
    emod: 1.2e8
    kratio: 2.0
    tensile_strength: 1.7e7
    cohesion: 1.65e7
    friction_angle_deg: 45
    moment_factor: 0.5
    same_body_only: false
particles:
  - type: explicit
    material: ballast
    fixity: rotation
    spheres:
      - {position: [0.5, 0.25, 0.1], radius: 0.01, velocity: [1, 0, 0], body: 3, fixity: "vx vz"}
      - {position: [0.5, 0.25, 0.2], radius: 0.02}
  - {type: lattice, material: ballast, kind: hexagonal, lo: [0, 0, 0.5], hi: [1, 0.5, 1], radius: 0.005, spacing: 0.0101}
  - type: random
    material: ballast
    lo: [0, 0, 1]
    hi: [1, 0.5, 1.5]
    psd: [{size: 0.0224, passing: 0}, {size: 0.04, passing: 50}, {size: 0.063, passing: 100}]
    porosity: 0.4
    max_attempts: 5000
  - {type: lammps_data, file: data/data.chute, types: {1: ballast, 2: steel}, frozen_types: [2], read_velocities: false, velocity: [0, 0, -1]}
walls:
  - {name: floor, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 2], area: 0.5}
  - name: top
    material: steel
    type: box
    lo: [0, 0, 1.9]
    hi: [1, 0.5, 2]
    area: 0.5
    motion: {type: velocity, velocity: [0, 0, -0.02]}
  - {name: shaker, material: steel, type: polygon, vertices: [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], motion: {type: sinusoid, direction: [0, 0, 1], amplitude: 0.1, frequency: 20, phase_deg: 90}}
  - {name: sleeper, material: steel, type: mesh, file: ../meshes/sleeper.stl, scale: 1e-3, offset: [0, 0, 0.3]}
  - {name: plate, material: steel, type: disc, center: [0.5, 0.25, 2], axis: [0, 0, -1], radius: 0.15}
  - {name: hopper, material: steel, type: cone, apex: [0.5, 0.25, 0], axis: [0, 0, 1], radius: 0.3, height: 0.4, capped: false}
  - {name: tube, material: steel, type: cylinder, base: [0.5, 0.25, 0], axis: [0, 3, 4], radius: 0.2, height: 1}
stages:
  - {name: settle, solve_ratio: 1e-4, max_steps: 200000, install_bonds: true, zero_velocities: true, local_damping: 0.5, gravity: [0, 0, -19.62]}
  - name: load
    travel: {wall: top, distance: 0.045}
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 2e5, max_speed: 0.1, cyclic_amplitude: 5e4, cyclic_frequency: 5}
  - {name: run, steps: 1000, duration: 0.5}
output: {directory: results, timeseries_every: 500, breaks: false, progress_seconds: 2.5}
)";

}  // namespace ballast::io::test
