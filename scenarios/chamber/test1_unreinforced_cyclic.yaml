# Ballast chamber, Test 1 (unreinforced), cyclic loading (seed 002; numbers in
# ../shared/spec/ballast-chamber.md sections 2 and 4). 960 breakable clusters of the four templates
# in equal shares, Table 8 initial grading, settled under gravity in a 450 x 350 mm chamber; a
# 250 mm sleeper spanning the 350 mm width, centred, pushed 45 mm at constant speed.
# Setup, choices and measured numbers: scenarios/chamber/README.md.
name: chamber_test1_unreinforced_cyclic
seed: 2
# A fragment squeezed out past the sleeper is deleted once it leaves the box (it flew to z = 2 m
# in Test 1 and forced a neighbour rebuild every few steps).
domain: {lo: [-0.005, -0.005, -0.005], hi: [0.455, 0.355, 0.52], delete_outside: true}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
# Density scaling for the quasi-static run: every sphere's inertial mass is raised so that its own
# critical step is at least this step / safety (weights keep their physical mass). The inertia
# number during loading is checked in the README.
mass_scaling: {target_step: 1.0e-5}
# Table 1's "damping ratio 0.5" read as PFC local damping, as in the calibration scenarios.
local_damping: 0.5
skin: 1.0e-3
materials:
  - {name: ballast, density: 2500}
  - {name: chamber, density: 0}
  - {name: sleeper, density: 0}
contacts:
  # Table 1 linear contact; the chamber walls and the sleeper (the loading-wall parameters of the
  # calibration) use the same law.
  # same_body false: the spheres of one cluster overlap by construction (its shape); they do not
  # touch each other, and the bonds carry every force inside a cluster (README).
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.0, friction: 0.28, same_body: false}
  - {materials: [ballast, chamber], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [ballast, sleeper], emod: 1.2e9, kratio: 1.0, friction: 0.28}
bonds:
  # Table 1 parallel bond, within a cluster only.
  - {materials: [ballast, ballast], gap: 2.0e-8, radius_multiplier: 1.0, emod: 1.2e8, kratio: 1.0,
     tensile_strength: 1.7e7, cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: true}
particles:
  # Sieve size = a stone's intermediate extent (README). Placed without overlap by random
  # sequential addition: 960 clusters fill a 400 mm tall box to a solid fraction of ~0.35
  # (random addition jams long before the seed's 0.4 porosity; gravity does the rest).
  - type: clusters
    material: ballast
    templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                ../templates/template_4.csv]
    psd: [{size: 0.0265, passing: 0}, {size: 0.0375, passing: 25}, {size: 0.053, passing: 90},
          {size: 0.058, passing: 100}]
    size_measure: sieve
    lo: [0, 0, 0]
    hi: [0.45, 0.35, 0.40]
    count: 960
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.1575}
  - {name: west, material: chamber, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: chamber, type: plane, point: [0.45, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: chamber, type: plane, point: [0, 0.35, 0], normal: [0, -1, 0]}
  # 250 mm wide (x), across the full 350 mm (y), centred; starts just above the generation box.
  - {name: sleeper, material: sleeper, type: box, lo: [0.1, 0.0, 0.405], hi: [0.35, 0.35, 0.505], area: 0.0875}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Preparation as test1_unreinforced.yaml: viscous damping, fixed step counts (README "Settling").
  - name: pour
    steps: 25000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    steps: 15000
    local_damping: 0.0
    viscous_damping: 20.0
  - name: seat
    steps: 8000
    local_damping: 0.0
    viscous_damping: 20.0
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 1.0e4, max_speed: 1.0}
  # Cyclic loading (Sadeghi 2008, 002 Tables 3-4): 150 kPa peak. The minimum of the cycle is not
  # given; 10 kPa keeps the sleeper seated. Mean (peak + min) / 2 = 80 kPa, amplitude
  # (peak - min) / 2 = 70 kPa: another minimum is --set stages.cyclic.wall_motion.sleeper.target_stress=...
  # and ...cyclic_amplitude=... . The sleeper is brought to the mean by a servo, then cycled by
  # the cycle servo (engine/walls/cycle_servo.hpp), which learns the pile's resilient travel.
  # Steps per cycle are a choice (README, "Time scaling"): at the 1e-5 s scaled step, 75 Hz of
  # scaled time is 1,333 steps per cycle (the real 8.25 Hz needs mass_scaling off, README).
  - name: preload
    steps: 5000
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.05}
  - name: cyclic
    duration: 266.6666667      # 20,000 cycles at 75 Hz
    wall_motion:
      sleeper: {type: cycle_servo, direction: [0, 0, -1], target_stress: 8.0e4, cyclic_amplitude: 7.0e4,
                cyclic_frequency: 75.0, travel_amplitude: 1.0e-3, max_speed: 5.0}
measure:
  test: cyclic
  stage: cyclic
  force: [sleeper]
  gauge: [floor, sleeper]
  area: 0.0875
  frequency: 75.0
output:
  directory: out/chamber_test1_cyclic
  # 20 rows a cycle for cycle_envelope.py; a snapshot every 15 cycles (26 MB each).
  timeseries_every: 67
  progress_seconds: 30
  snapshot_every: 20000
  # Six 300 mm measurement spheres, evenly spread (3 x 2) at mid-depth of a 300 mm layer, as the
  # seed; they reach past the walls and the surface, where PFC counts empty space as void.
  porosity_spheres:
    - {center: [0.075, 0.0875, 0.15], radius: 0.15}
    - {center: [0.225, 0.0875, 0.15], radius: 0.15}
    - {center: [0.375, 0.0875, 0.15], radius: 0.15}
    - {center: [0.075, 0.2625, 0.15], radius: 0.15}
    - {center: [0.225, 0.2625, 0.15], radius: 0.15}
    - {center: [0.375, 0.2625, 0.15], radius: 0.15}
  # Six 100 mm spheres wholly inside the settled layer (columns 6-11): porosity of the ballast itself.
    - {center: [0.10, 0.10, 0.11], radius: 0.05}
    - {center: [0.225, 0.10, 0.11], radius: 0.05}
    - {center: [0.35, 0.10, 0.11], radius: 0.05}
    - {center: [0.10, 0.25, 0.11], radius: 0.05}
    - {center: [0.225, 0.25, 0.11], radius: 0.05}
    - {center: [0.35, 0.25, 0.11], radius: 0.05}
