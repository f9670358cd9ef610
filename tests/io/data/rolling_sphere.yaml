# A sphere resting on a plane under gravity, pushed along the plane by a wall at its side
# Rolling freely it needs almost no push; with rolling
# resistance the push settles at a steady force set by mu_r and the weight, whatever the contact
# stiffness (tests/io/loop_effects_slow_test.cpp). The far wall only serves as the gauge's second end.
name: rolling_sphere
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
gravity: [0, 0, -9.81]
local_damping: 0.0
timestep: {safety: 0.5}
materials:
  - {name: rock, density: 2500}
  - {name: smooth, density: 2500}
contacts:
  # Critically damped contacts, so the sphere does not bounce off the pusher.
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5, damping_normal: 1.0}
  # A frictionless pusher, so it does not hold the sphere from rolling.
  - {materials: [rock, smooth], emod: 1.0e8, friction: 0.0, damping_normal: 1.0}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
walls:
  - {name: floor, material: rock, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
  - {name: pusher, material: smooth, type: plane, point: [-0.001, 0, 0], normal: [1, 0, 0]}
  - {name: stop, material: smooth, type: plane, point: [0.006, 0, 0], normal: [-1, 0, 0]}
stages:
  - {name: settle, steps: 300}
  # Set the sphere going first: the curve is the steady push, without the start-up impulse.
  - name: start
    travel: {wall: pusher, distance: 1.0e-4}
    wall_motion:
      pusher: {type: velocity, velocity: [0.02, 0, 0]}
  - name: push
    travel: {wall: pusher, distance: 1.0e-4}
    wall_motion:
      pusher: {type: velocity, velocity: [0.02, 0, 0]}
measure:
  test: compression
  stage: push
  axis: [1, 0, 0]
  force: [pusher]
  gauge: [pusher, stop]
  length: auto
  area: 1.0e-6
