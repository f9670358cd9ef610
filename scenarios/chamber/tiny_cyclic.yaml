# Tiny ballast chamber under cyclic load: ci_tiny.yaml's 24 clusters (Table 8 grading x 0.6, an
# 80 x 64 mm box, a 45 mm sleeper), prepared the same way, then stress-controlled cycles of
# 150 kPa peak / 10 kPa minimum at a chosen number of steps per cycle. It carries the full
# 20,000 cycles and the steps-per-cycle (time-scaling) study of scenarios/chamber/README.md.
# Steps per cycle P: cyclic_frequency = 1 / (P x 6e-6 s); duration = cycles / frequency.
# Defaults: P = 200 (833.3 Hz of scaled time), 100 cycles; override with --set, e.g. 400 steps
# per cycle and 20,000 cycles: --set stages.cyclic.wall_motion.sleeper.cyclic_frequency=416.667
# --set stages.cyclic.duration=48.0 --set measure.frequency=416.667
name: chamber_tiny_cyclic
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
  # Preparation with viscous damping, not local damping (test1_unreinforced.yaml, README "Settling").
  - name: pour
    steps: 4000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -490.5]
  - name: seat
    steps: 7000
    local_damping: 0.0
    viscous_damping: 20.0
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    steps: 1000
    local_damping: 0.0
    viscous_damping: 20.0
  # Up to the mean of the cycle (80 kPa), then 150 / 10 kPa cycles about it.
  - name: preload
    steps: 3000
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.1}
  - name: cyclic
    duration: 0.12
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4,
                cyclic_frequency: 833.333333, max_speed: 1.0}
measure:
  test: cyclic
  stage: cyclic
  force: [sleeper]
  gauge: [floor, sleeper]
  area: 0.00284
  frequency: 833.333333
output:
  directory: out/chamber_tiny_cyclic
  timeseries_every: 2000
  progress_seconds: 10
  porosity_spheres:
    - {center: [0.025, 0.032, 0.022], radius: 0.018}
    - {center: [0.055, 0.032, 0.022], radius: 0.018}
