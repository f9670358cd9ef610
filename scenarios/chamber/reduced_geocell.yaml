# Reduced reinforced chamber (Test 3 layout at two thirds of the plan size, 300 x 233 mm): the staged
# filling of seed 002 (../shared/spec/ballast-chamber.md section 4) on ~100 clusters at the Table 8
# grading times 1.5 (as reduced_unreinforced.yaml). A bottom ballast layer (a third of the clusters)
# is generated, poured and settled; the geocell pocket (two thirds size: 250 x 170 x 67 mm, 25 mm
# from the walls) is placed on it (`add_lift`: raised just clear of the stones under it); the other
# two thirds are generated above the pocket and poured into and over it; then the sleeper is seated
# and pushed 2 mm. A regression and smoke check of the staged filling (README.md, "Reinforced
# chambers"), not a result.
#
# The pocket here is a STAND-IN until the `geocell_pocket` source lands (branch `geocell`): four
# bonded one-sphere-thick lattice walls of 2 mm spheres around the pocket's plan rectangle, each
# lifted clear on its own. With the real source, replace the four lattice entries of stage
# `place_pocket` by
#     - {type: geocell_pocket, material: geocell_wall, junction_material: geocell_junction,
#        center: [0.15, 0.1167, 0.067], length: 0.25, width: 0.17, height: 0.0667,
#        sphere_radius: 1.0e-3, wall_thickness: 2.1e-3}
# and the geocell bonds by those of test3_geocell_100.yaml (gap 0, same_body_only by default: the
# pocket is one body; incremental_contact). The stand-in's lattice walls have no body and a spacing
# of exactly 2 r, so they bond with same_body_only false and a 1 um gap.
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
  # and wall-junction pairs) as in ../calibration/geocell_junction_ss.yaml. Gap: see the top.
  - {materials: [geocell_wall, geocell_wall], gap: 1.0e-6, radius_multiplier: 1.0, emod: 5.3e7, kratio: 1.0,
     tensile_strength: 8.7e6, cohesion: 3.98e7, friction_angle_deg: 0, same_body_only: false}
  - {materials: [geocell_wall, geocell_junction], gap: 1.0e-6, radius_multiplier: 1.0, emod: 4.6e6, kratio: 1.0,
     tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, same_body_only: false}
  - {materials: [geocell_junction, geocell_junction], gap: 1.0e-6, radius_multiplier: 1.0, emod: 4.6e6,
     kratio: 1.0, tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, same_body_only: false}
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
  # Preparation stages: no local damping (it holds a creeping pile up), viscous damping instead.
  - name: pour_bottom
    solve_ratio: 5.0e-3
    max_steps: 2500
    local_damping: 0.0
    viscous_damping: 20.0
    gravity: [0, 0, -98.1]
  - name: settle_bottom
    solve_ratio: 1.0e-3
    max_steps: 1000
    local_damping: 0.0
    viscous_damping: 20.0
  # The pocket on the settled layer, bonded at once, then let it come to rest on the stones.
  - name: place_pocket
    steps: 800
    zero_velocities: true
    add_lift: true
    install_bonds: true
    local_damping: 0.0
    viscous_damping: 20.0
    add_particles:
      - {type: lattice, material: geocell_wall, lo: [0.025, 0.0296, 0.067], hi: [0.275, 0.0337, 0.1337],
         radius: 2.0e-3}
      - {type: lattice, material: geocell_wall, lo: [0.025, 0.1996, 0.067], hi: [0.275, 0.2037, 0.1337],
         radius: 2.0e-3}
      - {type: lattice, material: geocell_wall, lo: [0.0229, 0.0337, 0.067], hi: [0.027, 0.1997, 0.1337],
         radius: 2.0e-3}
      - {type: lattice, material: geocell_wall, lo: [0.2729, 0.0337, 0.067], hi: [0.277, 0.1997, 0.1337],
         radius: 2.0e-3}
  # The other two thirds of the clusters, generated above the pocket (its top is at most ~150 mm
  # after the lift), bonded, and poured into and over it; the sleeper follows at 2 kPa.
  - name: fill
    solve_ratio: 5.0e-3
    max_steps: 4000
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
    solve_ratio: 1.0e-3
    max_steps: 1500
    local_damping: 0.0
    viscous_damping: 20.0
  - name: seat
    steps: 1000
    wall_motion:
      sleeper: {type: servo, direction: [0, 0, -1], target_stress: 1.0e4, max_speed: 0.2}
  - name: monotonic
    travel: {wall: sleeper, distance: 0.002}
    max_steps: 4000
    wall_motion:
      sleeper: {type: velocity, velocity: [0, 0, -0.04]}
output:
  directory: out/chamber_reduced_geocell
  timeseries_every: 200
  progress_seconds: 10
  snapshot_every: 2000
  porosity_spheres:
    - {center: [0.075, 0.0583, 0.07], radius: 0.05}
    - {center: [0.15, 0.0583, 0.07], radius: 0.05}
    - {center: [0.225, 0.0583, 0.07], radius: 0.05}
    - {center: [0.075, 0.175, 0.07], radius: 0.05}
    - {center: [0.15, 0.175, 0.07], radius: 0.05}
    - {center: [0.225, 0.175, 0.07], radius: 0.05}
