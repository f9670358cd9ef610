# Point-load strength (PLS) of a ballast lump, seed 002 ("PLS test"): a cluster of template 3
# (flat, 41 spheres) of 47 mm between two 60-degree cones. See
# scenarios/calibration/README.md, section "pls_template*.yaml".
name: pls_template3
seed: 1
domain: {lo: [-0.05, -0.05, -0.03], hi: [0.05, 0.05, 0.07]}
# No gravity: the lump is held between the platens, not resting on them. Its weight (0.55 N,
# the sum of its overlapping spheres) is 0.03 % of the peak load; without it the
# lump cannot topple off the disc while the upper cone seats.
gravity: [0, 0, 0]
timestep: {safety: 0.8}
local_damping: 0.5             # Table 1 "damping ratio 0.5" as PFC local damping (as ucs_ballast.yaml)
materials:
  - {name: ballast, density: 2500}
  - {name: platen, density: 0}
contacts:
  - {materials: [ballast, ballast], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [ballast, platen], emod: 1.2e9, kratio: 1.0, friction: 0.28}
bonds:
  # Table 1. The template spheres overlap (up to 0.8 of the smaller radius): the contact counts overlap from
  # the bonding on (PFC's incremental linear mode), or the overlaps would burst the bonds at once.
  - {materials: [ballast, ballast], gap: 2.0e-8, radius_multiplier: 1.0, emod: 1.2e8, kratio: 1.0,
     tensile_strength: 1.7e7, cohesion: 1.65e7, friction_angle_deg: 55, incremental_contact: true}
particles:
  # Rest pose: shortest principal axis vertical (the lump lies on its broadest side, and ISRM loads
  # an irregular lump across its smallest dimension), then tilted by 15.8 deg so that the loading
  # axis (x = y = 0) runs through the centres of the sphere on top (r 2.5 mm) and the lowest one
  # (r 2.1 mm), two spheres not bonded to each other, as an operator seats the tips on two crowns
  # of the lump: both tip contacts push along the axis. Tip distance D0 = 19.08 mm. The lowest
  # point is 10 um above the disc. (Pose search: scenarios/calibration/README.md.)
  - {type: cluster, material: ballast, template: ../templates/template_3.csv, size: 0.047,
     orientation: rest, rotation_deg: [12.3149, 9.9771, 0], center: [-0.004716, 0.010147, 0.012419]}
walls:
  - {name: disc, material: platen, type: disc, center: [0, 0, 0], axis: [0, 0, 1], radius: 0.04}
  # ISRM point-load platens: 60-degree cones (half-angle 30 deg) with 5 mm spherical tips, tips on
  # the loading axis. The top tip starts 0.2 mm above the sphere under it (at z = 19.088 mm; other
  # spheres reach z = 23.867 mm, outside the cone).
  - {name: top, material: platen, type: cone, apex: [0, 0, 0.019288], axis: [0, 0, 1], radius: 0.011547,
     height: 0.02, tip_radius: 0.005}
  # The cone that replaces the disc, tip where the disc was: off until the swap.
  - {name: bottom, material: platen, type: cone, apex: [0, 0, 0], axis: [0, 0, -1], radius: 0.011547,
     height: 0.02, tip_radius: 0.005, enabled: false}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # The upper cone comes down until it holds the lump with a small seating force.
  - name: seat
    duration: 0.02
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_force: 2.0, max_speed: 0.02}
  # PFC: wall delete (disc), wall create (cone); the upper cone keeps the seating force.
  - name: swap
    duration: 0.01
    disable_walls: [disc]
    enable_walls: [bottom]
  - name: load
    travel: {wall: top, distance: 0.004}
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -4.7e-3]}   # 100 x 0.1 %/s of 47 mm (README: rate)
measure:
  test: point_load
  stage: load
  axis: [0, 0, 1]
  force: [top, bottom]
  gauge: [top, bottom]
  diameter: 0.047            # Is = P / De^2, De = the cluster diameter (README: which reading)
output: {directory: out/pls_template3, timeseries_every: 200, progress_seconds: 10}
