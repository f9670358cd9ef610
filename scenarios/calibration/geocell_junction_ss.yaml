# Seam strength (SS) test of the geocell junction, seed 002 ("Geocell", Table 2): a box of
# 25 x 10.5 x 8 mm of 2 mm HDPE spheres (the 4 mm junction plus a 2 mm layer of gripping spheres
# below and of loading spheres above), bonded at its contacts and pulled apart at 50 mm/s.
# The Table 2 reading used here and the literal one are in scenarios/calibration/README.md
# (section "geocell_*.yaml").
name: geocell_junction_ss
seed: 7
domain: {lo: [-0.008, -0.008, -0.006], hi: [0.033, 0.0185, 0.030]}
gravity: [0, 0, 0]              # rho g L ~ 1 kPa against MPa stresses
timestep: {safety: 0.8}
# Table 2's "damping ratio 0.5" read as PFC local damping (as for ucs_ballast.yaml).
local_damping: 0.5
skin: 2.0e-4
materials:
  - {name: hdpe, density: 950}
  - {name: mould, density: 0}
contacts:
  # Table 2 gives the geocell linear contact only for geocell-ballast; it serves geocell-geocell.
  - {materials: [hdpe, hdpe], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  # The mould (the surface description) is frictionless: it only holds the spheres while the
  # generation overlaps relax.
  - {materials: [hdpe, mould], emod: 1.5e6, kratio: 1.0, friction: 0.0}
bonds:
  # Junction, Table 2: gap 0, kratio 1, sigma_c 8.0 MPa, phi 0. Read as in the README: the
  # cohesion columns of Table 2 swapped (junction c = 1.8 MPa) and E*_bar from the seed's PFC
  # secant modulus (2.06 MPa / 52.38 % = 3.93 MPa) over this packing's modulus factor 0.85.
  # Literal Table 2: --set bonds.0.emod=2.98e8 --set bonds.0.cohesion=3.98e7
  - {materials: [hdpe, hdpe], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6, kratio: 1.0,
     tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, same_body_only: false}
particles:
  # PFC's distribute: 2 mm spheres placed at once, overlapping, at porosity 0.28 of the box.
  - {type: random, material: hdpe, lo: [0, 0, 0], hi: [0.025, 0.0105, 0.008],
     radius_min: 1.0e-3, radius_max: 1.0e-3, porosity: 0.28, allow_overlap: true}
walls:
  - {name: bottom, material: mould, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: top, material: mould, type: plane, point: [0, 0, 0.008], normal: [0, 0, -1]}
  - {name: west, material: mould, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: mould, type: plane, point: [0.025, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: mould, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: mould, type: plane, point: [0, 0.0105, 0], normal: [0, -1, 0]}
stages:
  # Cycle to the initial equilibrium inside the mould (seed: solve ratio 1e-3).
  - name: settle
    solve_ratio: 1.0e-3
    max_steps: 200000
  # Trim to the surface (a no-op for a box), bond every contact, select the gripping and loading
  # layers by their generated position, and hold the rotation of every sphere (seed).
  - name: bond
    steps: 1
    zero_velocities: true
    trim: {type: box, lo: [0, 0, 0], hi: [0.025, 0.0105, 0.008]}
    install_bonds: true
    groups:
      - {name: grip, lo: [-1, -1, -1], hi: [1, 1, 0.002]}
      - {name: load, lo: [-1, -1, 0.006], hi: [1, 1, 1]}
    rotation_fixed: true
    group_motion:
      grip: {type: fixed}
  # Take the mould away (the bonded strip relaxes the locked-in generation overlaps).
  - name: release
    travel: {wall: east, distance: 0.003}
    wall_motion:
      west: {type: velocity, velocity: [-0.2, 0, 0]}
      east: {type: velocity, velocity: [0.2, 0, 0]}
      south: {type: velocity, velocity: [0, -0.2, 0]}
      north: {type: velocity, velocity: [0, 0.2, 0]}
      bottom: {type: velocity, velocity: [0, 0, -0.2]}
      top: {type: velocity, velocity: [0, 0, 0.2]}
  - name: unload
    solve_ratio: 1.0e-4
    max_steps: 100000
    wall_motion:
      west: {type: fixed}
      east: {type: fixed}
      south: {type: fixed}
      north: {type: fixed}
      bottom: {type: fixed}
      top: {type: fixed}
  # Loading spheres at 50 mm/s (seed), 12.5 /s on the 4 mm junction; to 150 % strain.
  - name: pull
    duration: 0.12
    group_motion:
      load: {type: velocity, velocity: [0, 0, 0.05]}
    wall_motion:
      top: {type: velocity, velocity: [0, 0, 0.1]}   # stays ahead of the loading layer
# The curve: force on the loading group (its reaction, along z) over the 25 x 10.5 mm cross-section;
# strain = prescribed travel of the loading group over the 4 mm junction between the grip layers.
measure:
  test: tension
  stage: pull
  axis: [0, 0, 1]
  force: [load]
  gauge: [grip, load]
  length: 0.004
  area: 2.625e-4
  modulus_range: [0.1, 0.5]
output: {directory: out/geocell_junction_ss, timeseries_every: 500, progress_seconds: 10}
