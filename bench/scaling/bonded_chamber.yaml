# Strong-scaling system of chamber size: ~68,000 bonded spheres (~200,000 parallel bonds) filling
# the 450 x 350 x 300 mm ballast chamber, pressed by a platen. Same model class as the seed's
# reinforced chamber (breakable bonded spheres, walls), in a regular arrangement so every run
# has the same work.
name: bonded_chamber
seed: 5
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.46, 0.36, 0.32]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.5}
local_damping: 0.7
skin: 0.0004
materials:
  - {name: rock, density: 2500}
  - {name: steel, density: 7850}
contacts:
  - {materials: [rock, rock], emod: 1.2e9, kratio: 1.0, friction: 0.28}
  - {materials: [rock, steel], emod: 1.2e9, kratio: 1.0, friction: 0.28}
bonds:
  - {materials: [rock, rock], gap: 1.0e-5, emod: 1.2e8, kratio: 1.0, tensile_strength: 1.7e7,
     cohesion: 1.65e7, friction_angle_deg: 55, same_body_only: false}
particles:
  - {type: lattice, material: rock, kind: cubic, lo: [0, 0, 0], hi: [0.45, 0.35, 0.30], radius: 0.0044}
walls:
  - {name: floor, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.1575}
  - {name: west, material: steel, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: steel, type: plane, point: [0.45, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: steel, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: steel, type: plane, point: [0, 0.35, 0], normal: [0, -1, 0]}
  - {name: platen, material: steel, type: plane, point: [0, 0, 0.3], normal: [0, 0, -1], area: 0.1575}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  - name: press
    steps: 1000
    wall_motion:
      platen: {type: velocity, velocity: [0, 0, -0.2]}
output: {directory: out/bonded_chamber, timeseries_every: 500, progress_seconds: 60}
