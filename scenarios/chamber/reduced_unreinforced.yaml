# Reduced ballast chamber for the nightly regression and CI: Test 1's setup at two thirds of the
# plan size (300 x 233 mm, a 167 mm sleeper) with fewer, larger clusters (the Table 8 grading
# times 1.5: 40-87 mm), ~100 clusters, ~200 mm deep; a 10 mm monotonic push, then a few cycles.
# Everything else as scenarios/chamber/test1_unreinforced.yaml (see README.md there).
name: chamber_reduced_unreinforced
seed: 2
domain: {lo: [-0.005, -0.005, -0.005], hi: [0.305, 0.238, 0.46]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
mass_scaling: {target_step: 1.5e-5}
local_damping: 0.5
skin: 1.5e-3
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
    psd: [{size: 0.03975, passing: 0}, {size: 0.05625, passing: 25}, {size: 0.0795, passing: 90},
          {size: 0.087, passing: 100}]
    size_measure: sieve
    lo: [0, 0, 0]
    hi: [0.3, 0.233, 0.35]
    count: 100
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0699}
  - {name: west, material: chamber, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: chamber, type: plane, point: [0.3, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: chamber, type: plane, point: [0, 0.233, 0], normal: [0, -1, 0]}
  - {name: sleeper, material: sleeper, type: box, lo: [0.0667, 0.0, 0.355], hi: [0.2333, 0.233, 0.455],
     area: 0.03883}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Preparation with viscous damping, not local damping (test1_unreinforced.yaml, README "Settling").
  - name: pour
    steps: 16000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    steps: 6000
    local_damping: 0.0
    viscous_damping: 20.0
  # Seat the sleeper at 10 kPa before loading.
  - name: seat
    steps: 4000
    local_damping: 0.0
    viscous_damping: 20.0
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 1.0e4, max_speed: 1.0}
  - name: monotonic
    travel: {wall: sleeper, distance: 0.010}
    max_steps: 30000
    wall_motion:
      sleeper: {type: velocity, velocity: [0, 0, -0.04]}
  - name: preload
    steps: 1500
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.05}
  # 3 cycles of 150 / 10 kPa at 50 Hz of scaled time (1,333 steps per cycle).
  - name: cyclic
    duration: 0.06
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4,
                cyclic_frequency: 50.0, max_speed: 0.05}
output:
  directory: out/chamber_reduced
  timeseries_every: 200
  progress_seconds: 10
  porosity_spheres:
    - {center: [0.075, 0.0583, 0.07], radius: 0.05}
    - {center: [0.15, 0.0583, 0.07], radius: 0.05}
    - {center: [0.225, 0.0583, 0.07], radius: 0.05}
    - {center: [0.075, 0.175, 0.07], radius: 0.05}
    - {center: [0.15, 0.175, 0.07], radius: 0.05}
    - {center: [0.225, 0.175, 0.07], radius: 0.05}
