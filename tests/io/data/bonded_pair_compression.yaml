# The two bonded spheres of bonded_pair.yaml pushed together (both held kinematically, the bottom
# one fixed, the top one moving down): the measured force is the bond's plus, once the spheres
# touch, the contact's, so a bond stiffness that changes with compressive strain (crack closure)
# and a contact stiffness that changes with overlap (Hertz) show apart
# (tests/io/loop_effects_slow_test.cpp). The loop binds the initial gap between the spheres (the
# upper sphere's height); bonds install across gaps up to 20 um.
name: bonded_pair_compression
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.0
timestep: {fixed: 1.0e-6}
materials:
  - {name: rock, density: 2500}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5}
bonds:
  - {materials: [rock, rock], gap: 2.0e-5, emod: 1.0e8, kratio: 1.0, tensile_strength: 5.0e6,
     cohesion: 1.0e8, friction_angle_deg: 30, same_body_only: false}
particles:
  - type: explicit
    material: rock
    spheres:
      - {position: [0, 0, 0.001], radius: 0.001}
      - {position: [0, 0, 0.003], radius: 0.001}
stages:
  - name: bond
    steps: 1
    install_bonds: true
    groups:
      - {name: low, lo: [-1, -1, -1], hi: [1, 1, 0.002]}
      - {name: high, lo: [-1, -1, 0.002], hi: [1, 1, 1]}
    group_motion:
      low: {type: fixed}
      high: {type: fixed}
  - name: push
    duration: 3.75e-4
    group_motion:
      high: {type: velocity, velocity: [0, 0, -0.08]}
measure:
  test: compression
  stage: push
  force: [high, low]
  gauge: [low, high]
  length: auto
  area: 1.0e-6
