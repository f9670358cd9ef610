# Reduced reinforced chamber under cyclic load: Test 3's layout at two thirds of the plan size
# (300 x 233 mm, a 167 mm sleeper), on reduced_cyclic.yaml's 100 clusters at the Table 8 grading
# times 1.5. The staged filling of seed 002 (../shared/spec/ballast-chamber.md section 4): a bottom
# layer (a third of the clusters) is generated, poured and settled; the geocell pocket at two thirds
# of the seed's size (250 x 170 x 67 mm, 2 mm spheres, 2.1 mm walls; 25 mm from the x walls and
# 31.7 mm from the y walls, as 37.5 and 47.5 at full size) is placed on it (`add_lift`: raised just
# clear of the stones under it); the other two thirds are generated above the pocket and poured
# into and over it; the sleeper is seated, preloaded to 80 kPa and cycled at 150 / 10 kPa.
# The chamber of the time-scaling study with a geocell (README.md, "Time scaling"): P steps per
# cycle at cyclic_frequency = 1 / (P x 1.5e-5 s), duration = cycles / f. Default P = 1,333
# (50 Hz of scaled time), 50 cycles; e.g. P = 2,667 for 100 cycles:
#   --set stages.cyclic.wall_motion.sleeper.cyclic_frequency=25 --set stages.cyclic.duration=4.0
#   --set measure.frequency=25
name: chamber_reduced_geocell
seed: 2
domain: {lo: [-0.005, -0.005, -0.005], hi: [0.305, 0.238, 0.51]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
mass_scaling: {target_step: 1.5e-5}
local_damping: 0.5
skin: 1.5e-3
materials:
  - {name: ballast, density: 2500}
  - {name: geocell_wall, density: 950}      # HDPE (seed 002 section 3)
  - {name: geocell_junction, density: 950}
  - {name: chamber, density: 0}
  - {name: sleeper, density: 0}
contacts:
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
  - {materials: [ballast, ballast], gap: 2.0e-8, radius_multiplier: 1.0, emod: 1.2e8, kratio: 1.0,
     tensile_strength: 1.7e7, cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: true}
  # Cell wall as calibrated in ../calibration/geocell_strip_uts.yaml; junction (junction-junction
  # and wall-junction pairs) as in ../calibration/geocell_junction_ss.yaml, as test3_geocell_100.yaml:
  # the pocket is one body, so same_body_only (the default) bonds it and nothing else;
  # incremental_contact: the wall's built-in overlaps are its shape, not compression.
  - {materials: [geocell_wall, geocell_wall], gap: 0.0, radius_multiplier: 1.0, emod: 5.3e7, kratio: 1.0,
     tensile_strength: 8.7e6, cohesion: 3.98e7, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_wall, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6, kratio: 1.0,
     tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_junction, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6,
     kratio: 1.0, tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
particles:
  # The bottom layer: a third of the clusters (the pocket sits a third of the depth above the base).
  - type: clusters
    material: ballast
    templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                ../templates/template_4.csv]
    psd: [{size: 0.03975, passing: 0}, {size: 0.05625, passing: 25}, {size: 0.0795, passing: 90},
          {size: 0.087, passing: 100}]
    size_measure: sieve
    lo: [0, 0, 0]
    hi: [0.3, 0.233, 0.12]
    count: 33
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0699}
  - {name: west, material: chamber, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: chamber, type: plane, point: [0.3, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: chamber, type: plane, point: [0, 0.233, 0], normal: [0, -1, 0]}
  - {name: sleeper, material: sleeper, type: box, lo: [0.0667, 0.0, 0.40], hi: [0.2333, 0.233, 0.50],
     area: 0.03883}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Preparation with viscous damping, not local damping (it holds a creeping pile up; README
  # "Settling"); 10 g while pouring; fixed step counts (the solve ratio does not fall at rest in a
  # bonded pile), those of reduced_cyclic.yaml.
  - name: pour_bottom
    steps: 12000
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
  - name: settle_bottom
    steps: 4000
    local_damping: 0.0
    viscous_damping: 20.0
  # The pocket on the settled layer, bonded at once, left to come to rest on the stones.
  - name: place_pocket
    steps: 4000
    zero_velocities: true
    add_lift: true
    install_bonds: true
    local_damping: 0.0
    viscous_damping: 20.0
    add_particles:
      - {type: geocell_pocket, material: geocell_wall, junction_material: geocell_junction,
         center: [0.15, 0.1167, 0.0667], length: 0.25, width: 0.17, height: 0.0667,
         sphere_radius: 1.0e-3, wall_thickness: 2.1e-3}
  # The other two thirds of the clusters, generated above the pocket (its top lies near 133 mm,
  # a little higher after the lift), bonded, and poured into and over it; the sleeper follows at 2 kPa.
  - name: fill
    steps: 16000
    install_bonds: true
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
    add_particles:
      - type: clusters
        material: ballast
        templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                    ../templates/template_4.csv]
        psd: [{size: 0.03975, passing: 0}, {size: 0.05625, passing: 25}, {size: 0.0795, passing: 90},
              {size: 0.087, passing: 100}]
        size_measure: sieve
        lo: [0, 0, 0.16]
        hi: [0.3, 0.233, 0.395]
        count: 67
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  - name: settle
    steps: 6000
    local_damping: 0.0
    viscous_damping: 20.0
  - name: seat
    steps: 4000
    local_damping: 0.0
    viscous_damping: 20.0
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 1.0e4, max_speed: 1.0}
  # Up to the mean of the cycle (80 kPa), then 150 / 10 kPa cycles about it (reduced_cyclic.yaml).
  - name: preload
    steps: 6000
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 8.0e4, max_speed: 0.1}
  - name: cyclic
    duration: 1.0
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
  directory: out/chamber_reduced_geocell
  # 16 rows a cycle at P = 1,333, the fewest cycle_envelope.py fits.
  timeseries_every: 83
  progress_seconds: 10
  snapshot_every: 20000
  # Six 35 mm spheres in the bottom layer, under the pocket.
  porosity_spheres:
    - {center: [0.075, 0.0583, 0.035], radius: 0.035}
    - {center: [0.15, 0.0583, 0.035], radius: 0.035}
    - {center: [0.225, 0.0583, 0.035], radius: 0.035}
    - {center: [0.075, 0.175, 0.035], radius: 0.035}
    - {center: [0.15, 0.175, 0.035], radius: 0.035}
    - {center: [0.225, 0.175, 0.035], radius: 0.035}
