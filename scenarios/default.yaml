# Default scenario: a box of rock spheres poured under gravity, consolidated by a servo platen to
# 50 kPa, then compressed at constant speed. Small enough to run in well under a minute.
name: box_settle_compress
seed: 7
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.09, 0.09, 0.19]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.5}
local_damping: 0.7
skin: 0.001
materials:
  - {name: rock, density: 2500}
  - {name: steel, density: 7850}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, kratio: 1.0, friction: 0.5}
  - {materials: [rock, steel], emod: 1.0e8, kratio: 1.0, friction: 0.3}
particles:
  - {type: random, material: rock, lo: [0, 0, 0], hi: [0.08, 0.08, 0.16],
     radius_min: 0.003, radius_max: 0.005, porosity: 0.65}
walls:
  - {name: floor, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0064}
  - {name: west, material: steel, type: plane, point: [0, 0, 0], normal: [1, 0, 0]}
  - {name: east, material: steel, type: plane, point: [0.08, 0, 0], normal: [-1, 0, 0]}
  - {name: south, material: steel, type: plane, point: [0, 0, 0], normal: [0, 1, 0]}
  - {name: north, material: steel, type: plane, point: [0, 0.08, 0], normal: [0, -1, 0]}
  - {name: platen, material: steel, type: plane, point: [0, 0, 0.17], normal: [0, 0, -1], area: 0.0064}
stages:
  - {name: settle, solve_ratio: 1.0e-3, max_steps: 60000}
  - name: consolidate
    solve_ratio: 1.0e-3
    max_steps: 60000
    wall_motion:
      platen: {type: servo, direction: [0, 0, -1], target_stress: 50.0e3, max_speed: 0.5}
  - name: compress
    travel: {wall: platen, distance: 0.004}
    wall_motion:
      platen: {type: velocity, velocity: [0, 0, -0.05]}
output: {directory: out/default, timeseries_every: 500, progress_seconds: 5}
