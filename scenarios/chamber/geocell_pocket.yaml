# The geocell pocket of seed 002 ("Geocell"; ../shared/spec/ballast-chamber.md section 3) alone on
# the chamber floor: 375 (x) x 255 (y) x 100 mm, a curved-diamond plan outline (p = 1.5), 2 mm HDPE
# spheres in a hexagonal monolayer on the wall's mid-surface, two layers in the four 10.5 mm
# junction zones. Bonded, then left to stand under gravity. The seed's pocket: 31,551 spheres,
# 90,747 bonds; this one's counts and the choices are in README.md ("Geocell pocket").
name: geocell_pocket
seed: 1
# The chamber's plan (450 x 350 mm); the pocket sits 37 mm from the x walls, 47.5 mm from the y walls.
domain: {lo: [-0.005, -0.005, -0.005], hi: [0.455, 0.355, 0.11]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
# Table 2's "damping ratio 0.5" read as PFC local damping, as in ../calibration/geocell_*.yaml.
local_damping: 0.5
skin: 2.0e-4
materials:
  - {name: geocell_wall, preset: seed002.hdpe}
  - {name: geocell_junction, preset: seed002.hdpe}
  - {name: chamber, density: 0}
contacts:
  # Table 2's geocell contact (E* 1.5e6, kratio 1, mu 0.18) between geocell spheres, as in
  # ../calibration/geocell_strip_uts.yaml and geocell_junction_ss.yaml, and against the floor.
  - {materials: [geocell_wall, geocell_wall], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, geocell_junction], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, geocell_junction], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_wall, chamber], emod: 1.5e6, kratio: 1.0, friction: 0.18}
  - {materials: [geocell_junction, chamber], emod: 1.5e6, kratio: 1.0, friction: 0.18}
bonds:
  # Cell wall: the calibrated reading of ../calibration/geocell_strip_uts.yaml (bonds.0).
  # Junction (junction-junction and wall-junction): ../calibration/geocell_junction_ss.yaml (bonds.0).
  # The pocket is one body, so same_body_only (the default) bonds it and nothing else.
  # incremental_contact: the lattice's 0.1 mm overlaps are the wall's shape, not compression.
  - {materials: [geocell_wall, geocell_wall], gap: 0.0, radius_multiplier: 1.0, emod: 5.3e7, kratio: 1.0,
     tensile_strength: 8.7e6, cohesion: 3.98e7, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_wall, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6, kratio: 1.0,
     tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
  - {materials: [geocell_junction, geocell_junction], gap: 0.0, radius_multiplier: 1.0, emod: 4.6e6,
     kratio: 1.0, tensile_strength: 8.0e6, cohesion: 1.8e6, friction_angle_deg: 0, incremental_contact: true}
particles:
  - type: geocell_pocket
    material: geocell_wall
    junction_material: geocell_junction
    center: [0.225, 0.175, 0.0]
    length: 0.375
    width: 0.255
    height: 0.100
    sphere_radius: 1.0e-3
    wall_thickness: 2.1e-3
    junction_length: 10.5e-3      # the seed's seam specimen: 25 x 10.5 x 4 mm
    junction_thickness: 4.0e-3
    shape_exponent: 1.5
walls:
  - {name: floor, material: chamber, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Standing under its own weight for 4 ms: about ten crossings of the 100 mm wall by a
  # compression wave (sqrt(E/rho) ~ 250 m/s with the strip's 58 MPa); 3,200 steps of 1.26 us.
  - {name: stand, duration: 0.004}
output: {directory: out/geocell_pocket, timeseries_every: 500, progress_seconds: 10}
