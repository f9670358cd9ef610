# Bonded benchmark: a block of ~20,000 parallel-bonded spheres (cubic lattice, ~60,000 bonds)
# compressed between two platens until bonds start to break. Watches bonded throughput.
name: bonded_block
seed: 3
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.29, 0.29, 0.30]}
gravity: [0, 0, 0]
timestep: {safety: 0.5}
local_damping: 0.7
skin: 0.0005
materials:
  - {name: rock, density: 2500}
  - {name: steel, density: 7850}
contacts:
  - {materials: [rock, rock], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [rock, steel], emod: 1.2e9, kratio: 1.0, friction: 0.0}
bonds:
  - {materials: [rock, rock], gap: 1.0e-5, emod: 1.2e8, kratio: 1.0, tensile_strength: 1.7e7,
     cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: false}
particles:
  - {type: lattice, material: rock, kind: cubic, lo: [0, 0, 0], hi: [0.27, 0.27, 0.28], radius: 0.005}
walls:
  - {name: bottom, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0729}
  - {name: top, material: steel, type: plane, point: [0, 0, 0.28], normal: [0, 0, -1], area: 0.0729}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  - name: compress
    steps: 2000
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -0.5]}
      bottom: {type: velocity, velocity: [0, 0, 0.5]}
output: {directory: out/bonded_block, timeseries_every: 500, progress_seconds: 30}
