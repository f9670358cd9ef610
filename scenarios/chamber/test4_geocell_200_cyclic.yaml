# Ballast chamber, Test 4 (geocell pocket 200 mm above the base, embedment depth D = 100 mm from
# the top), cyclic loading (seed 002; numbers in ../shared/spec/ballast-chamber.md sections 2-4).
# Staged filling as the seed: the bottom 200 mm of ballast is generated and cycled to equilibrium,
# the geocell pocket (255 x 375 x 100 mm, 37.5 mm from the x walls and 47.5 mm from the y walls) is
# placed on it, the rest of the 960 clusters is generated above the pocket and falls into and over
# it under gravity; then the sleeper and loading as Test 1 (test1_unreinforced.yaml, whose choices
# are explained there and in README.md). The bottom layer holds two thirds of the clusters (640);
# `add_lift` raises the pocket from its nominal 200 mm just clear of the stones under it.
name: chamber_test4_geocell_200_cyclic
seed: 2
# A fragment squeezed out past the sleeper is deleted once it leaves the box (it flew to z = 2 m
# in Test 1 and forced a neighbour rebuild every few steps).
domain: {lo: [-0.005, -0.005, -0.005], hi: [0.455, 0.355, 0.57], delete_outside: true}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
mass_scaling: {target_step: 1.0e-5}
local_damping: 0.5
skin: 1.0e-3
materials:
  - {name: ballast, density: 2500}
  - {name: geocell_wall, density: 950}      # HDPE (seed 002 section 3)
  - {name: geocell_junction, density: 950}
  - {name: chamber, density: 0}
  - {name: sleeper, density: 0}
contacts:
  # Table 1 linear contact (ballast, chamber walls, sleeper), as Test 1.
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.0, friction: 0.28, same_body: false}
  - {materials: [ballast, chamber], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [ballast, sleeper], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  # Table 2 geocell-ballast linear contact (preset seed002.geocell: E* 1.5e6, kratio 1, mu 0.18);
  # the same law between geocell spheres (as the calibration strips) and against the walls.
  - {materials: [geocell_wall, ballast], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, ballast], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, geocell_wall], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, geocell_junction], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, geocell_junction], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, chamber], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, chamber], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, sleeper], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, sleeper], emod: 1.5e6, kratio: 1.0, friction: 0.18}
bonds:
  # Table 1 parallel bond, within a cluster only.
  - {materials: [ballast, ballast], gap: 2.0e-8, radius_multiplier: 1.0, emod: 1.2e8, kratio: 1.0,
     tensile_strength: 1.7e7, cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: true}
  # Cell wall as calibrated in ../calibration/geocell_strip_uts.yaml; junction (junction-junction
  # and wall-junction pairs) as in ../calibration/geocell_junction_ss.yaml (Table 2 as read in
  # ../calibration/README.md). As geocell_pocket.yaml: the pocket is one body, so same_body_only
  # (the default) bonds it and nothing else (no geocell-ballast bond); incremental_contact: the
  # wall's built-in overlaps are its shape, not compression.
  - {materials: [geocell_wall, geocell_wall], gap: 0.0, radius_multiplier: 1.0, emod: 5.3e7, kratio: 1.0,
     tensile_strength: 8.7e6, cohesion: 3.98e7, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_wall, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6, kratio: 1.0,
     tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_junction, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6,
     kratio: 1.0, tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
particles:
  # The bottom layer: 640 of the 960 clusters in two thirds of Test 1's 400 mm generation box.
  - type: clusters
    material: ballast
    templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                ../templates/template_4.csv]
    psd: [{size: 0.0265, passing: 0}, {size: 0.0375, passing: 25}, {size: 0.053, passing: 90},
          {size: 0.058, passing: 100}]
    size_measure: sieve
    lo: [0, 0, 0]
    hi: [0.45, 0.35, 0.267]
    count: 640
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.1575}
  - {name: west, material: chamber, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: chamber, type: plane, point: [0.45, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: chamber, type: plane, point: [0, 0.35, 0], normal: [0, -1, 0]}
  # 250 mm wide (x), across the full 350 mm (y), centred over the pocket; above the fill box.
  - {name: sleeper, material: sleeper, type: box, lo: [0.1, 0.0, 0.46], hi: [0.35, 0.35, 0.56], area: 0.0875}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Preparation stages: no local damping (it holds a creeping pile up), viscous damping instead;
  # 10 g while pouring (density scaling slows the fall); fixed step counts, as Test 1 (the solve
  # ratio does not fall at rest in a bonded pile).
  - name: pour_bottom
    steps: 15000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
  - name: settle_bottom
    steps: 8000
    local_damping: 0.0
    viscous_damping: 20.0
  # The pocket on the bottom layer, bonded at once, left to come to rest on the stones.
  - name: place_pocket
    steps: 5000
    zero_velocities: true
    add_lift: true
    install_bonds: true
    local_damping: 0.0
    viscous_damping: 20.0
    add_particles:
      - {type: geocell_pocket, material: geocell_wall, junction_material: geocell_junction,
         center: [0.225, 0.175, 0.200], length: 0.375, width: 0.255, height: 0.100,
         sphere_radius: 1.0e-3, wall_thickness: 2.1e-3}
  # The other 320 clusters, generated above the pocket (its top lies near 300 mm, a little higher
  # after the lift), bonded, and poured into and over it; the sleeper follows them down at 2 kPa.
  - name: fill
    steps: 25000
    install_bonds: true
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
    add_particles:
      - type: clusters
        material: ballast
        templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                    ../templates/template_4.csv]
        psd: [{size: 0.0265, passing: 0}, {size: 0.0375, passing: 25}, {size: 0.053, passing: 90},
              {size: 0.058, passing: 100}]
        size_measure: sieve
        lo: [0, 0, 0.32]
        hi: [0.45, 0.35, 0.455]
        count: 320
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    steps: 15000
    local_damping: 0.0
    viscous_damping: 20.0
  # Seat the sleeper at 10 kPa before loading, wherever the settled pile's top is (Test 1).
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
  directory: out/chamber_test4_cyclic
  # 20 rows a cycle for cycle_envelope.py; a snapshot every 15 cycles.
  timeseries_every: 67
  progress_seconds: 30
  snapshot_every: 20000
  # As Test 1: six 300 mm measurement spheres (seed), then six 100 mm spheres inside the layer.
  porosity_spheres:
    - {center: [0.075, 0.0875, 0.15], radius: 0.15}
    - {center: [0.225, 0.0875, 0.15], radius: 0.15}
    - {center: [0.375, 0.0875, 0.15], radius: 0.15}
    - {center: [0.075, 0.2625, 0.15], radius: 0.15}
    - {center: [0.225, 0.2625, 0.15], radius: 0.15}
    - {center: [0.375, 0.2625, 0.15], radius: 0.15}
    - {center: [0.10, 0.10, 0.11], radius: 0.05}
    - {center: [0.225, 0.10, 0.11], radius: 0.05}
    - {center: [0.35, 0.10, 0.11], radius: 0.05}
    - {center: [0.10, 0.25, 0.11], radius: 0.05}
    - {center: [0.225, 0.25, 0.11], radius: 0.05}
    - {center: [0.35, 0.25, 0.11], radius: 0.05}
