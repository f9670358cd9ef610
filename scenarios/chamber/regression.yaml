# The chamber regression suite (issue 5): `ballast regress scenarios/chamber/regression.yaml`.
# Each case runs a scenario on all ranks into DIR/<case>/ and reduces columns of its
# timeseries.csv (or porosity.csv) over one stage's rows; the stored values are in
# regression_references.yaml (rewrite with --update-references). Sleeper stress is negative in
# compression, so scale -1e-3 gives kPa of compression. Tolerances: README.md, "Regression
# suite": 1.5 x the largest departure over several partitions of the same run (tiny: five, each
# the mean of eight seeds; reduced: five, plus the bond-loop change of 2026-12-23), which change
# nothing but the order of the force sums.
cases:
  # CI: ~25 s on a quiet machine. A smoke test of the chain (pour, seat, push, one cycle). Its 24
  # stones settle chaotically, so one run's pile and push stress move with the last bits; the
  # mean of eight seeds holds to ~0.01 in porosity and ~1 kPa in push stress.
  - name: tiny
    scenario: ci_tiny.yaml
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
    metrics:
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.022}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {absolute: 0.25}}
      - {name: push_mm, column: sleeper_dz, stage: monotonic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.001}}
      - {name: push_kpa, column: sleeper_stress, stage: monotonic, at: mean_last_half, scale: -1.0e-3,
         tolerance: {absolute: 1.2}}
      - {name: push_peak_kpa, column: sleeper_stress, stage: monotonic, at: min, scale: -1.0e-3,
         tolerance: {absolute: 17.0}}
      - {name: cycle_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {absolute: 0.005}}
      - {name: porosity_end, file: porosity.csv, column: porosity_mean, stage: cyclic, at: last,
         tolerance: {absolute: 0.019}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {absolute: 0.5}}
  - name: reduced
    scenario: reduced_unreinforced.yaml
    metrics:
      - {name: porosity_poured, file: porosity.csv, column: porosity_mean, stage: pour, at: last,
         tolerance: {absolute: 0.007}}
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.011}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {relative: 0.02, absolute: 15.0}}
      - {name: push_kpa, column: sleeper_stress, stage: monotonic, at: mean_last_half, scale: -1.0e-3,
         tolerance: {relative: 0.1, absolute: 210.0}}
      - {name: push_end_kpa, column: sleeper_stress, stage: monotonic, at: last, scale: -1.0e-3,
         tolerance: {relative: 0.1, absolute: 245.0}}
      - {name: cyclic_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.1, absolute: 3.0}}
      - {name: porosity_end, file: porosity.csv, column: porosity_mean, stage: cyclic, at: last,
         tolerance: {absolute: 0.016}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {absolute: 5}}
references: regression_references.yaml
