# Two spheres stacked at 20 degrees from the vertical between two platens: the upper one leans on
# the lower one, so squeezing them makes them roll (or, with rotation held, slide) apart. Its
# stiffness is set by rolling resistance and friction, not only by the contact springs
# (tests/io/loop_effects_slow_test.cpp). Upper centre: (2R sin 20, 0, R + 2R cos 20).
name: leaning_column
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.7
timestep: {safety: 0.5}
materials:
  - {name: rock, density: 2500}
  - {name: platen, density: 0}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5, fouling_index: 1.0}
  - {materials: [rock, platen], emod: 1.0e8, friction: 0.5, fouling_index: 1.0}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
      - {position: [0.00068404, 0, 0.00287939], radius: 0.001}
walls:
  - {name: bottom, material: platen, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 1.0e-6}
  - {name: top, material: platen, type: plane, point: [0, 0, 0.00387939], normal: [0, 0, -1], area: 1.0e-6}
stages:
  - name: squeeze
    travel: {wall: top, distance: 2.0e-5}
    rotation_fixed: false
    wall_motion:
      top: {type: velocity, velocity: [0, 0, -0.002]}
measure:
  test: compression
  stage: squeeze
  force: [top, bottom]
  gauge: [top, bottom]
  length: auto
  area: 1.0e-6
