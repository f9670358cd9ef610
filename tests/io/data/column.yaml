# Two spheres between two platens: a chain of three linear springs (tests/io/measure_probe_test.cpp,
# tests/io/loop_test.cpp).
name: column
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.7
timestep: {safety: 0.5}
materials:
  - {name: rock, density: 2500}
  - {name: platen, density: 0}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5}
  - {materials: [rock, platen], emod: 1.0e8, friction: 0.5}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
      - {position: [0, 0, 0.003], radius: 0.001}
walls:
  - {name: bottom, material: platen, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 1.0e-6}
  - {name: top, material: platen, type: plane, point: [0, 0, 0.004], normal: [0, 0, -1], area: 1.0e-6}
stages:
  - name: squeeze
    travel: {wall: top, distance: 2.0e-5}
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -0.002]}
measure:
  test: compression
  stage: squeeze
  force: [top, bottom]
  gauge: [top, bottom]
  length: auto
  area: 1.0e-6
