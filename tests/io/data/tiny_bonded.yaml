# A small bonded block (8 x 8 x 8 spheres) squeezed fast enough between two platens that bonds
# break within a few hundred steps: the snapshot, merge and post-processing tests run it.
name: tiny_bonded
seed: 7
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.09, 0.09, 0.09]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.5}
local_damping: 0.7
skin: 0.0005
materials:
  - {name: rock, density: 2500}
  - {name: steel, density: 7850}
contacts:
  - {materials: [rock, rock], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [rock, steel], emod: 1.2e9, kratio: 1.0, friction: 0.2}
bonds:
  - {materials: [rock, rock], gap: 1.0e-5, emod: 1.2e8, kratio: 1.0, tensile_strength: 5.0e5,
     cohesion: 5.0e5, friction_angle_deg: 40, same_body_only: false}
particles:
  - {type: lattice, material: rock, kind: hexagonal, lo: [0, 0, 0], hi: [0.08, 0.08, 0.08], radius: 0.005}
walls:
  - {name: bottom, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0064}
  - {name: top, material: steel, type: plane, point: [0, 0, 0.08], normal: [0, 0, -1], area: 0.0064}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  - name: squeeze
    steps: 600
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -2.0]}
      bottom: {type: velocity, velocity: [0, 0, 2.0]}
output: {directory: out/tiny_bonded, timeseries_every: 50, progress_seconds: 60, snapshot_every: 200}
