# `ballast loop` on Sun et al. (2016): permanent axial strain vs cycles of the reduced cyclic
# triaxial specimen (cyclic_triaxial.yaml) against the measured curves, one per
# (sigma3, qmax, f). The choices (sigma, curves, x_range, holdout, candidates) are argued in
# README.md. Six of the 23 axial curves: qmax 230 kPa, sigma3 10 / 30 / 60 kPa, f 10 / 40 Hz
# (the span of both conditions at a run cost the machine can afford many times).
name: loop_sun2016
scenario: cyclic_triaxial.yaml
data:
  file: ../../../shared/reference/sun2016_ballast_frequency_cyclic_triaxial.csv
  x: N
  y: strain
  conditions: [sigma3_kPa, qmax_kPa, f_Hz]
  where: {quantity: axial, qmax_kPa: 230, sigma3_kPa: [10, 30, 60], f_Hz: [10, 40]}
  sigma: {absolute: 0.002}
  x_range: [1, 10]
bind:
  # Confining stress on the four side walls, in confinement and cycling.
  - {condition: sigma3_kPa, key: stages.confine.wall_motion.west.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.confine.wall_motion.east.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.confine.wall_motion.south.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.confine.wall_motion.north.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.cyclic.wall_motion.west.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.cyclic.wall_motion.east.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.cyclic.wall_motion.south.target_stress, scale: 1000}
  - {condition: sigma3_kPa, key: stages.cyclic.wall_motion.north.target_stress, scale: 1000}
  # Platen: sigma3 + 10 kPa seating in confinement; in cycling sigma1 between sigma3 + 10 kPa
  # and sigma3 + qmax, i.e. mean = sigma3 + qmax / 2 + 5 kPa, amplitude = qmax / 2 - 5 kPa
  # (bindings of one key add up).
  - {condition: sigma3_kPa, key: stages.confine.wall_motion.top.target_stress, scale: 1000, offset: 1.0e4}
  - {condition: sigma3_kPa, key: stages.cyclic.wall_motion.top.target_stress, scale: 1000, offset: 5.0e3}
  - {condition: qmax_kPa, key: stages.cyclic.wall_motion.top.target_stress, scale: 500}
  - {condition: qmax_kPa, key: stages.cyclic.wall_motion.top.cyclic_amplitude, scale: 500, offset: -5.0e3}
  # Frequency in real (mass-scaled) time; the measure block keeps the load minimum of each cycle.
  - {condition: f_Hz, key: stages.cyclic.wall_motion.top.cyclic_frequency}
  - {condition: f_Hz, key: measure.frequency}
  # Ten cycles at every frequency (the last compared point is cycle 10, at t = 9.75 / f).
  - {condition: f_Hz, key: stages.cyclic.duration, scale: 10.0, power: -1}
observable: {x: cycle, y: strain}
parameters:
  - {key: contacts.0.friction, lower: 0.1, upper: 0.8}
  - {key: bonds.0.tensile_strength, lower: 2.0e6, upper: 5.0e7, log: true}
effects:
  - name: rolling_resistance
    signature: less strain at every N, more so at low confining stress
    parameters: [{key: contacts.0.rolling_friction, lower: 0, upper: 0.3, off: 0}]
  - name: bond_stress_corrosion
    signature: strain growing with log N (breakage under repeated load)
    parameters: [{key: bonds.0.psc_rate, lower: 0, upper: 1.0e-4, off: 0}]
  - name: viscous_bond
    signature: strain depending on frequency (rate-dependent cluster response)
    parameters: [{key: bonds.0.damping_normal, lower: 0, upper: 0.5, off: 0}]
  - name: hertz_mindlin
    signature: stiffening with confining stress (less strain at high sigma3)
    set: [contacts.0.model=hertz_mindlin, contacts.1.model=hertz_mindlin, contacts.0.poisson=0.25,
          contacts.1.poisson=0.25, "contacts.1.youngs_modulus=[5.0e10, rigid]"]
    parameters: [{key: contacts.0.youngs_modulus, lower: 1.0e9, upper: 1.0e11, log: true}]
holdout:
  - {sigma3_kPa: 30, f_Hz: 40}
optimizer: {max_evaluations: 8, seed: 1}
recalibrate: 1
alpha: 0.01
step_fraction: 0.25
