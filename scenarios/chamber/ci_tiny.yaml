# Tiny ballast chamber for CI (tests/io/chamber_tiny_slow_test.cpp): 24 clusters of the Table 8
# grading times 0.6 in an 80 x 64 mm box, a 45 mm sleeper; a few hundred steps of monotonic push
# and one cycle. A smoke test of the whole chain, not a physical result.
name: chamber_ci_tiny
seed: 3
domain: {lo: [-0.003, -0.003, -0.003], hi: [0.083, 0.067, 0.19]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
mass_scaling: {target_step: 6.0e-6}
local_damping: 0.5
skin: 6.0e-4
materials:
  - {name: ballast, density: 2500}
  - {name: chamber, density: 0}
  - {name: sleeper, density: 0}
contacts:
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.0, friction: 0.28, same_body: false}
  - {materials: [ballast, chamber], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [ballast, sleeper], emod: 1.2e9, kratio: 1.0, friction: 0.28}
bonds:
  - {materials: [ballast, ballast], gap: 2.0e-8, radius_multiplier: 1.0, emod: 1.2e8, kratio: 1.0,
     tensile_strength: 1.7e7, cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: true}
particles:
  - type: clusters
    material: ballast
    templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                ../templates/template_4.csv]
    psd: [{size: 0.0159, passing: 0}, {size: 0.0225, passing: 25}, {size: 0.0318, passing: 90},
          {size: 0.0348, passing: 100}]
    lo: [0, 0, 0]
    hi: [0.08, 0.064, 0.13]
    count: 24
    velocity: [0, 0, -0.5]
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.00512}
  - {name: west, material: chamber, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: chamber, type: plane, point: [0.08, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: chamber, type: plane, point: [0, 0.064, 0], normal: [0, -1, 0]}
  - {name: sleeper, material: sleeper, type: box, lo: [0.0178, 0.0, 0.133], hi: [0.0622, 0.064, 0.18],
     area: 0.00284}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Poured at 50 g (the scaled masses fall slowly; a smoke test, not physics), relaxed at 1 g.
  # Preparation with viscous damping, not local damping (test1_unreinforced.yaml, README "Settling").
  - name: pour
    solve_ratio: 1.0e-2
    max_steps: 4000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -490.5]
  # The sleeper comes down onto the settled pile under a 2 kPa servo (about its weight): seated
  # before the push, whatever the pile's height.
  - name: seat
    steps: 7000
    local_damping: 0.0
    viscous_damping: 20.0
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    solve_ratio: 2.0e-3
    max_steps: 1000
    local_damping: 0.0
    viscous_damping: 20.0
  # 12 mm at 0.5 m/s: the loose pile of two dozen stones needs that much to carry load.
  - name: monotonic
    steps: 4000
    wall_motion:
      sleeper: {type: velocity, velocity: [0, 0, -0.5]}
  - name: preload
    steps: 300
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.1}
  # One cycle of 150 / 10 kPa in 600 steps.
  - name: cyclic
    duration: 3.6e-3
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4,
                cyclic_frequency: 277.8, max_speed: 0.1}
output:
  directory: out/chamber_ci_tiny
  timeseries_every: 50
  progress_seconds: 10
  porosity_spheres:
    - {center: [0.025, 0.032, 0.022], radius: 0.018}
    - {center: [0.055, 0.032, 0.022], radius: 0.018}
