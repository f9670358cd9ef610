# Reduced cyclic triaxial specimen of ballast clusters for `ballast loop` on Sun et al. (2016)
# (scenarios/triaxial/loop_sun2016.yaml). A 150 mm square box of 40 breakable clusters (the
# coarse part of Sun's 19-53 mm grading: 37.5-53 mm), Table 1 micro-properties by preset, four
# side walls as stress servos at sigma3, a top platen servo cycling the axial stress between
# sigma3 + 10 kPa and sigma3 + qmax at f. Defaults: sigma3 = 30 kPa, qmax = 230 kPa, f = 20 Hz.
# Time scaling and the numbers: README.md in this folder.
name: triaxial_cyclic_reduced
seed: 4
domain: {lo: [-0.01, -0.01, -0.01], hi: [0.16, 0.16, 0.32]}
gravity: [0, 0, -9.81]
timestep: {safety: 0.8}
mass_scaling: {target_step: 5.0e-5}
skin: 1.5e-3
materials:
  - {name: ballast, preset: seed002.ballast}
  - {name: steel, density: 0}
  - {name: membrane, density: 0}
contacts:
  - {materials: [ballast, ballast], preset: seed002.ballast, same_body: false}
  - {materials: [ballast, steel], preset: seed002.ballast}
  # The side walls stand for the rubber membrane: frictionless, or wall friction carries the
  # axial load past the specimen (Janssen; a first trial with mu = 0.28 left 4 kPa on the base).
  - {materials: [ballast, membrane], preset: seed002.ballast, friction: 0.0}
bonds:
  - {materials: [ballast, ballast], preset: seed002.ballast_bond}
particles:
  - type: clusters
    material: ballast
    templates: [../templates/template_1.csv, ../templates/template_2.csv, ../templates/template_3.csv,
                ../templates/template_4.csv]
    psd: [{size: 0.0375, passing: 0}, {size: 0.045, passing: 50}, {size: 0.053, passing: 100}]
    size_measure: sieve
    lo: [0, 0, 0]
    hi: [0.15, 0.15, 0.30]
    count: 40
walls:
  # Stress areas: the compacted specimen's (113 x 109 x 279 mm, README.md), fixed:
  # a servo keeps its area while the specimen deforms.
  - {name: bottom, material: steel, type: plane, point: [0, 0, 0], normal: [0, 0, 1], area: 0.0125}
  - {name: top, material: steel, type: plane, point: [0, 0, 0.31], normal: [0, 0, -1], area: 0.0125}
  - {name: west, material: membrane, type: plane, point: [0, 0, 0], normal: [1, 0, 0], area: 0.0280}
  - {name: east, material: membrane, type: plane, point: [0.15, 0, 0], normal: [-1, 0, 0], area: 0.0280}
  - {name: south, material: membrane, type: plane, point: [0, 0, 0], normal: [0, 1, 0], area: 0.0280}
  - {name: north, material: membrane, type: plane, point: [0, 0.15, 0], normal: [0, -1, 0], area: 0.0280}
stages:
  - {name: bond, steps: 1, install_bonds: true}
  # Settled under a light platen (2 kPa) inside the fixed side walls (at 10 g; the scaled masses
  # barely move under gravity, the platen does the work).
  - name: pour
    steps: 2000
    local_damping: 0.7
    gravity: [0, 0, -98.1]
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 2.0e3, max_speed: 1.0}
  # Compaction (the laboratory compacts in layers): 150 kPa on all five servos, then confinement
  # at sigma3 with the platen at sigma3 + 10 kPa seating stress.
  - name: compact
    steps: 5000
    local_damping: 0.7
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 1.5e5, max_speed: 0.2}
      west: {type: servo, direction: [1, 0, 0], target_stress: 1.5e5, max_speed: 0.2}
      east: {type: servo, direction: [-1, 0, 0], target_stress: 1.5e5, max_speed: 0.2}
      south: {type: servo, direction: [0, 1, 0], target_stress: 1.5e5, max_speed: 0.2}
      north: {type: servo, direction: [0, -1, 0], target_stress: 1.5e5, max_speed: 0.2}
  - name: confine
    steps: 2000
    local_damping: 0.7
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 4.0e4, max_speed: 0.2}
      west: {type: servo, direction: [1, 0, 0], target_stress: 3.0e4, max_speed: 0.2}
      east: {type: servo, direction: [-1, 0, 0], target_stress: 3.0e4, max_speed: 0.2}
      south: {type: servo, direction: [0, 1, 0], target_stress: 3.0e4, max_speed: 0.2}
      north: {type: servo, direction: [0, -1, 0], target_stress: 3.0e4, max_speed: 0.2}
  # Cyclic: sigma1 = mean + A sin(2 pi f t), mean = sigma3 + (qmax + 10 kPa) / 2,
  # A = (qmax - 10 kPa) / 2; f x duration cycles (10 at 20 Hz; loop_sun2016.yaml lengthens the
  # stage so that the lowest frequency reaches the last compared cycle).
  - name: cyclic
    duration: 0.5
    local_damping: 0.5
    wall_motion:
      top: {type: servo, direction: [0, 0, -1], target_stress: 1.5e5, cyclic_amplitude: 1.1e5,
            cyclic_frequency: 20.0, max_speed: 0.5}
      west: {type: servo, direction: [1, 0, 0], target_stress: 3.0e4, max_speed: 0.5}
      east: {type: servo, direction: [-1, 0, 0], target_stress: 3.0e4, max_speed: 0.5}
      south: {type: servo, direction: [0, 1, 0], target_stress: 3.0e4, max_speed: 0.5}
      north: {type: servo, direction: [0, -1, 0], target_stress: 3.0e4, max_speed: 0.5}
measure:
  test: cyclic
  stage: cyclic
  axis: [0, 0, 1]
  force: [top]
  gauge: [bottom, top]
  area: 0.0125
  frequency: 20.0
output:
  directory: out/triaxial_cyclic
  timeseries_every: 500
  progress_seconds: 10
