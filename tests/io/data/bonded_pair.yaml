# Two bonded spheres pulled apart, both held kinematically (the bottom one fixed, the top one
# moving up), so the measured force is the bond's own: stiffness, dashpots and corrosion show
# directly (tests/io/loop_effects_slow_test.cpp). The pull rate and its duration are bound by the
# loop to the data's conditions.
name: bonded_pair
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.01, 0.01, 0.01]}
local_damping: 0.0
timestep: {fixed: 1.0e-6}
materials:
  - {name: rock, density: 2500}
contacts:
  - {materials: [rock, rock], emod: 1.0e8, friction: 0.5}
bonds:
  # Strong enough never to break here; the stress corrosion law is shaped (exponent, threshold)
  # but off (psc_rate 0) until a loop switches it on.
  - {materials: [rock, rock], gap: 1.0e-6, emod: 1.0e8, kratio: 1.0, tensile_strength: 5.0e6,
     cohesion: 1.0e8, friction_angle_deg: 30, psc_exponent: 4, psc_threshold: 0.1,
     same_body_only: false}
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
  - name: pull
    duration: 5.0e-4
    group_motion:
      high: {type: velocity, velocity: [0, 0, 0.04]}
measure:
  test: tension
  stage: pull
  force: [high, low]
  gauge: [low, high]
  length: auto
  area: 1.0e-6
