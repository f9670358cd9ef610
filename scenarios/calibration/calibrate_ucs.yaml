# Calibrate the reduced UCS specimen (300 spheres instead of 1,655) so that it reproduces the
# full-size specimen's response: fit the bond modulus E*_bar and tensile strength sigma_c (cohesion
# tied at c / sigma_c = 16.5 / 17, as in Table 1) to the full-size run's modulus, peak stress and
# strain at peak (scenarios/calibration/README.md, ucs_ballast.yaml, 1 rank).
#   mpirun --allow-run-as-root --oversubscribe -np 2 build/io/cli/ballast calibrate \
#       scenarios/calibration/calibrate_ucs.yaml --output out/calibrate_ucs
name: calibrate_ucs
scenario: ucs_ballast.yaml
set:
  # The reduced specimen of tests/io/ucs_ballast_slow_test.cpp: 300 spheres of 0.44-2.2 mm, the
  # full specimen's radii scaled by (1655/300)^(1/3), same solid fraction.
  - particles.0.count=300
  - particles.0.radius_min=0.44e-3
  - particles.0.radius_max=2.2e-3
  - output.progress_seconds=0
parameters:
  - name: bond_modulus
    key: bonds.0.emod
    lower: 4.0e7
    upper: 4.0e8
    scale: log
    start: 1.2e8          # Table 1
  - name: bond_tensile_strength
    key: bonds.0.tensile_strength
    lower: 5.0e6
    upper: 5.0e7
    scale: log
    start: 1.7e7          # Table 1
    tied:
      - {key: bonds.0.cohesion, ratio: 0.9705882352941176}   # 16.5 / 17
targets:
  # Full-size specimen, 1 rank, seed 11: E 0.2041 GPa, UCS 9.411 MPa at 4.726 % strain.
  - {metric: modulus, value: 2.041e8, tolerance: 0.02}
  - {metric: peak_stress, value: 9.411e6, tolerance: 0.02}
  - {metric: strain_at_peak, value: 0.04726, tolerance: 0.05}
optimizer:
  max_evaluations: 20
  seed: 1
  initial_radius: 0.1     # of each parameter's log range
  min_radius: 0.01
  stop_within: 0.25       # every target within a quarter of its tolerance
output: out/calibrate_ucs
