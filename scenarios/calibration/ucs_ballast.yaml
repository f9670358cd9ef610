# Unconfined compression (UCS) of ballast rock, the calibration specimen of seed 002: a 15 x 15 x 30 mm
# cuboid of ~1,655 bonded spheres (radius 0.25-1.25 mm, 5:1) with the Table 1 micro-properties,
# compressed between two platens until well past the peak. See scenarios/calibration/README.md.
name: ucs_ballast
seed: 11
domain: {lo: [-0.01, -0.01, -0.005], hi: [0.025, 0.025, 0.035]}
gravity: [0, 0, 0]              # specimen scale: gravity is ~1e-6 of the stresses involved
timestep: {safety: 0.8}
# Table 1's "damping ratio 0.5" read as PFC local damping 0.5 (the presets' default
# `damping_reading: local`, the usual quasi-static setting), which sets local_damping. The dashpot
# reading: --set contacts.0.damping_reading=dashpot (and contacts.1, contacts.2).
skin: 1.0e-4
# The micro-properties are seed 002 Table 1 as named presets (scenarios/README.md, "Presets").
materials:
  - {name: rock, preset: seed002.ballast}          # density 2,500
  - {name: platen, density: 0}
  - {name: side, density: 0}
contacts:
  # E* 1.2e9, kratio 1, mu 0.28, damping ratio 0.5 (ballast-ballast and ballast-wall).
  - {materials: [rock, rock], preset: seed002.ballast}
  - {materials: [rock, platen], preset: seed002.ballast}
  # Frictionless side walls: they only hold the packing while it settles.
  - {materials: [rock, side], preset: seed002.ballast, friction: 0.0}
bonds:
  # Gap 2e-5 mm, E*_bar 1.2e8, kratio 1, sigma_c 17 MPa, c 16.5 MPa, phi 55 deg, radius multiplier 1;
  # same_body_only false because the specimen is one body of rock.
  - {materials: [rock, rock], preset: seed002.ballast_bond, same_body_only: false}
particles:
  # PFC's distribute: all spheres at once, overlapping; uniform radius 0.25-1.25 mm gives a solid
  # fraction of ~0.60 at 1,655 spheres (mean sphere volume 163 rmin^3).
  - {type: random, material: rock, lo: [0, 0, 0], hi: [0.015, 0.015, 0.030],
     radius_min: 0.25e-3, radius_max: 1.25e-3, count: 1655, allow_overlap: true}
walls:
  - {name: bottom, material: platen, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 2.25e-4}
  - {name: top, material: platen, type: plane, point: [0, 0, 0.030], normal: [0, 0, -1], area: 2.25e-4}
  - {name: west, material: side, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: side, type: plane, point: [0.015, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: side, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: side, type: plane, point: [0, 0.015, 0], normal: [0, -1, 0]}
stages:
  # Relax the generation overlaps against a low confining stress (0.1 MPa on the top platen and
  # the side walls, as PFC's material genesis): a dense, jammed packing with little locked-in force.
  - name: settle
    solve_ratio: 1.0e-3
    max_steps: 100000
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 1.0e5, max_speed: 0.5}
      west: {type: servo, direction: [1, 0, 0], target_stress: 1.0e5, area: 4.5e-4, max_speed: 0.5}
      east: {type: servo, direction: [-1, 0, 0], target_stress: 1.0e5, area: 4.5e-4, max_speed: 0.5}
      south: {type: servo, direction: [0, 1, 0], target_stress: 1.0e5, area: 4.5e-4, max_speed: 0.5}
      north: {type: servo, direction: [0, -1, 0], target_stress: 1.0e5, area: 4.5e-4, max_speed: 0.5}
  - {name: bond, steps: 1, zero_velocities: true, install_bonds: true}
  # Move the side walls out of reach (the top platen keeps its 0.1 MPa servo).
  - name: release
    travel: {wall: west, distance: 0.002}
    wall_motion:
      west: {type: velocity, velocity: [-1.0, 0, 0]}
      east: {type: velocity, velocity: [1.0, 0, 0]}
      south: {type: velocity, velocity: [0, -1.0, 0]}
      north: {type: velocity, velocity: [0, 1.0, 0]}
  - name: unload
    solve_ratio: 1.0e-4
    max_steps: 50000
    wall_motion:
      west: {type: fixed}
      east: {type: fixed}
      south: {type: fixed}
      north: {type: fixed}
  # Quasi-static compression: 0.2 m/s on a 30 mm specimen is 6.7 /s, an inertia number
  # eps_dot d sqrt(rho / sigma) ~ 1e-4 near the peak. The soft bonds (E*_bar / sigma_c ~ 7) put the
  # peak near 5 % strain, so the platen travels 3 mm (10 %).
  - name: compress
    travel: {wall: top, distance: 3.0e-3}
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -0.2]}
# What the run reports: the platen stress-strain curve of the compression stage (measure.csv) and
# E, peak strength and strain at peak (result.json).
measure:
  test: compression
  stage: compress
  axis: [0, 0, 1]
  force: [top, bottom]   # mean of both platens
  gauge: [top, bottom]   # strain = platen approach / settled height at the start of compress
  length: auto
  area: 2.25e-4
  modulus_range: [0.1, 0.5]
output: {directory: out/ucs_ballast, timeseries_every: 100, progress_seconds: 10}
