# Chute flow: the LAMMPS bench/in.chute problem from the shared peer state (32,000 spheres,
# Hookean contact with shear history, gravity tilted 26 degrees, periodic x and y, frozen rough
# base, flat floor at z = 0). LJ units as in the LAMMPS input: d = 1, rho = 1, g = 1.
name: chute
seed: 1
domain: {lo: [0, 0, 0], hi: [40, 20, 40], periodic: [true, true, false]}
gravity: [0.4383711467890774, 0, -0.898794046299167]   # 1.0 at 26 degrees: (sin, 0, -cos)
timestep: {fixed: 1.0e-4}
skin: 0.1
materials:
  - {name: flow, density: 1.0}
  - {name: base, density: 1.0}
  - {name: floor, density: 0.0}
contacts:
  # gran/hooke/history 200000 NULL 50 NULL 0.5 0: kt = 2/7 kn, mass-weighted gamma_n, no shear dashpot
  - {materials: [flow, flow], kn: 2.0e5, ks: 57142.857142857145, gamma_normal: 50, friction: 0.5}
  - {materials: [flow, base], kn: 2.0e5, ks: 57142.857142857145, gamma_normal: 50, friction: 0.5}
  - {materials: [base, base], kn: 2.0e5, ks: 57142.857142857145, gamma_normal: 50, friction: 0.5}
  - {materials: [flow, floor], kn: 2.0e5, ks: 57142.857142857145, gamma_normal: 50, friction: 0.5}
  - {materials: [base, floor], kn: 2.0e5, ks: 57142.857142857145, gamma_normal: 50, friction: 0.5}
particles:
  - {type: lammps_data, file: ../../../shared/bench/chute/data.chute32k, types: {1: flow, 2: base},
     frozen_types: [2]}
walls:
  - {name: floor, material: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
stages:
  - {name: flow, steps: 5000}
output: {directory: out/chute, timeseries_every: 1000, breaks: false, progress_seconds: 30}
