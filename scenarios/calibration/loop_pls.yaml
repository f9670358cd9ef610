# `ballast loop` on a seed calibration test: the point-load strength of seed 002's three ballast
# lumps (templates 1, 2, 3 at 51, 48, 47 mm; laboratory values in seed002_pls_lab.csv) against the
# PLS scenarios of this folder, one scenario per template. The declared model is Table 1's bond
# with its strength free (cohesion tied to the tensile strength at Table 1's 16.5 / 17); the
# flat template 3 is held out. Results and the choice of uncertainty: README.md, "loop_pls.yaml".
name: loop_pls
scenario: pls_template{template}.yaml
data:
  file: seed002_pls_lab.csv
  x: size_mm
  y: Is_kPa
  conditions: [template]
  # One specimen per shape; the seed gives no scatter. ISRM asks for at least ten lumps per
  # sample because single-lump values scatter widely: 10 % is taken as one lump's uncertainty.
  sigma: {relative: 0.10}
observable: {metric: point_load_index, y_scale: 1.0e-3}
parameters:
  - {key: bonds.0.tensile_strength, lower: 2.0e6, upper: 1.0e8, log: true, start: 1.7e7,
     tied: [{key: bonds.0.cohesion, ratio: 0.970588}]}
effects:
  - name: rolling_resistance
    signature: a lump that rolls or tilts out under the tips carries more load when its spheres resist rolling
    parameters: [{key: contacts.0.rolling_friction, lower: 0, upper: 0.3, off: 0}]
  - name: hertz_mindlin
    signature: load spreading at the tips grows with the local curvature (shape-dependent peak)
    set: [contacts.0.model=hertz_mindlin, contacts.1.model=hertz_mindlin, contacts.0.poisson=0.25,
          contacts.1.poisson=0.25, "contacts.1.youngs_modulus=[5.0e10, rigid]"]
    parameters: [{key: contacts.0.youngs_modulus, lower: 1.0e9, upper: 1.0e11, log: true}]
holdout:
  - {template: 3}
optimizer: {max_evaluations: 8, seed: 1}
recalibrate: 1
alpha: 0.01
step_fraction: 0.25
