# Two spheres stacked at 30 degrees from the vertical between two platens: the upper one leans on
# the lower one, so squeezing them makes them slide apart unless friction holds them: free or
# held in rotation they stand while friction >= tan 15 deg (0.268), with partial slip (a softer
# column) as friction approaches it. The loop test binds the upper sphere and the top platen to
# a straight stack as well (tests/io/loop_effects_slow_test.cpp).
# Upper centre: (2R sin 30, 0, R + 2R cos 30).
name: leaning_column
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.7
timestep: {safety: 0.5}
# The platens are rock too, so one contact law (and one key per effect) covers all three contacts.
materials:
  - {name: rock, density: 2500}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5, fouling_index: 1.0}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
      - {position: [0.001, 0, 0.0027320508], radius: 0.001}
walls:
  - {name: bottom, material: rock, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 1.0e-6}
  - {name: top, material: rock, type: plane, point: [0, 0, 0.0037320508], normal: [0, 0, -1], area: 1.0e-6}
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
