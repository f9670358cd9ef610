# Reduced ballast chamber under cyclic load: reduced_unreinforced.yaml's 100 clusters (Table 8
# grading x 1.5, 300 x 233 mm, a 167 mm sleeper), prepared the same way, then stress-controlled
# cycles of 150 kPa peak / 10 kPa minimum at a chosen number of steps per cycle P (the
# time-scaling study of README.md): cyclic_frequency = 1 / (P x 1.5e-5 s), duration = cycles / f.
# Default P = 1,333 (50 Hz of scaled time), 20 cycles; e.g. P = 2,667 for 20 cycles:
#   --set stages.cyclic.wall_motion.sleeper.cyclic_frequency=25 --set stages.cyclic.duration=0.8
#   --set measure.frequency=25
name: chamber_reduced_cyclic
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
  # Up to the mean of the cycle (80 kPa), then 150 / 10 kPa cycles about it.
  - name: preload
    steps: 6000
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.1}
  # The cycle servo learns the pile's resilient travel (README, "The cycle servo").
  - name: cyclic
    duration: 0.4
    wall_motion:
      sleeper: {type: cycle_servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4,
                cyclic_frequency: 50.0, travel_amplitude: 1.0e-3, max_speed: 5.0}
measure:
  test: cyclic
  stage: cyclic
  force: [sleeper]
  gauge: [floor, sleeper]
  area: 0.03883
  frequency: 50.0
output:
  directory: out/chamber_reduced_cyclic
  timeseries_every: 200
  progress_seconds: 10
  porosity_spheres:
    - {center: [0.075, 0.0583, 0.07], radius: 0.05}
    - {center: [0.15, 0.0583, 0.07], radius: 0.05}
    - {center: [0.225, 0.0583, 0.07], radius: 0.05}
    - {center: [0.075, 0.175, 0.07], radius: 0.05}
    - {center: [0.15, 0.175, 0.07], radius: 0.05}
    - {center: [0.225, 0.175, 0.07], radius: 0.05}
