# The chamber regression suite (issue 5): `ballast regress scenarios/chamber/regression.yaml`.
# Each case runs a scenario on all ranks into DIR/<case>/ and reduces columns of its
# timeseries.csv (or porosity.csv) over one stage's rows; the stored values are in
# regression_references.yaml (rewrite with --update-references). Tolerances: README.md,
# "Regression suite" (measured 1- vs 2-rank spread).
cases:
  # CI: seconds. A smoke test of the chain (pour, seat, push, one cycle), not a physical result.
  - name: tiny
    scenario: ci_tiny.yaml
    metrics:
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.02}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {relative: 0.1, absolute: 2.0}}
      - {name: push_mm, column: sleeper_dz, stage: monotonic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.01}}
      - {name: push_kpa, column: sleeper_stress, stage: monotonic, at: mean_last_half, scale: 1.0e-3,
         tolerance: {relative: 0.3, absolute: 5.0}}
      - {name: push_peak_kpa, column: sleeper_stress, stage: monotonic, at: max, scale: 1.0e-3,
         tolerance: {relative: 0.3, absolute: 10.0}}
      - {name: cycle_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.3, absolute: 0.2}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {relative: 0.2, absolute: 10}}
  # Nightly: a few minutes on 2 ranks. ~100 clusters: pour, settle, seat, 5 mm push, 3 cycles.
  - name: reduced
    scenario: reduced_unreinforced.yaml
    metrics:
      - {name: porosity_poured, file: porosity.csv, column: porosity_mean, stage: pour, at: last,
         tolerance: {absolute: 0.02}}
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.02}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {relative: 0.1, absolute: 5.0}}
      - {name: push_kpa, column: sleeper_stress, stage: monotonic, at: mean_last_half, scale: 1.0e-3,
         tolerance: {relative: 0.3, absolute: 5.0}}
      - {name: push_end_kpa, column: sleeper_stress, stage: monotonic, at: last, scale: 1.0e-3,
         tolerance: {relative: 0.3, absolute: 5.0}}
      - {name: cyclic_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.3, absolute: 0.2}}
      - {name: porosity_end, file: porosity.csv, column: porosity_mean, stage: cyclic, at: last,
         tolerance: {absolute: 0.02}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {relative: 0.2, absolute: 10}}
references: regression_references.yaml
