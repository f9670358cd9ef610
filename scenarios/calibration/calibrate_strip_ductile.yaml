# A ductile cell wall: the elasto-plastic parallel bond (yield_stress, hardening_ratio;
# engine/bond/nonlinear_bond.hpp) fitted on the cell-wall strip to the lab's peak, 10.16 MPa at
# 17.64 % strain (seed 002, spec section 3). The linear wall bond of geocell_strip_uts.yaml is
# brittle: the strip peaks at 6.19 MPa and 10.7 % when a crack runs across it, and the same
# brittleness tore Test 4's wall under cycles (../chamber/README.md, "How the wall tore").
# Stiffness and strengths stay as in geocell_strip_uts.yaml; the pull runs to 35 % strain so that
# a later peak is seen.
#   mpirun --allow-run-as-root --oversubscribe -np 2 build/io/cli/ballast calibrate \
#       scenarios/calibration/calibrate_strip_ductile.yaml --output out/calibrate_strip_ductile
name: calibrate_strip_ductile
scenario: geocell_strip_uts.yaml
set:
  - stages.pull.duration=0.75
  - output.progress_seconds=0
parameters:
  - name: wall_yield_stress
    key: bonds.0.yield_stress
    lower: 1.0e6
    upper: 8.6e6
    scale: log
    start: 4.0e6
  - name: wall_hardening_ratio
    key: bonds.0.hardening_ratio
    lower: 0.01
    upper: 0.9
    scale: log
    start: 0.2
targets:
  - {metric: peak_stress, value: 1.016e7, tolerance: 0.05}
  - {metric: strain_at_peak, value: 0.1764, tolerance: 0.05}
optimizer:
  max_evaluations: 16
  seed: 1
  initial_radius: 0.15
  min_radius: 0.01
  stop_within: 0.25
output: out/calibrate_strip_ductile
