# The chamber regression suite (issue 5): `ballast regress scenarios/chamber/regression.yaml`.
# Each case runs a scenario on all ranks into DIR/<case>/ and reduces columns of its
# timeseries.csv (or porosity.csv, geocell.csv) over one stage's rows; the stored values are in
# regression_references.yaml (rewrite with --update-references). Sleeper stress is negative in
# compression, so scale -1e-3 gives kPa of compression. Tolerances: README.md, "Regression
# suite". tiny: three standard errors of the 32-seed mean of a change that reorders the force
# sums (96 paired seeds, 2026-12-23). reduced: 1.5 x the largest departure over five partitions
# of the same run, plus the bond-loop change of 2026-12-23. reduced_geocell: 1.5 x the largest
# departure over four other partitions and 1 rank (2026-12-24).
cases:
  # CI: ~80 s on a quiet machine. A smoke test of the chain (pour, seat, push, one cycle). Its 24
  # stones settle chaotically, so one run's pile and push stress move with the last bits (seed to
  # seed: 0.05 in porosity, 7 kPa in push stress); the mean of 32 seeds holds to ~0.005 and ~1.3 kPa.
  - name: tiny
    scenario: ci_tiny.yaml
    seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
    metrics:
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.015}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {absolute: 0.25}}
      - {name: push_mm, column: sleeper_dz, stage: monotonic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {relative: 0.001}}
      - {name: push_kpa, column: sleeper_stress, stage: monotonic, at: mean_last_half, scale: -1.0e-3,
         tolerance: {absolute: 4.0}}
      - {name: push_peak_kpa, column: sleeper_stress, stage: monotonic, at: min, scale: -1.0e-3,
         tolerance: {absolute: 21.0}}
      - {name: cycle_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {absolute: 0.012}}
      - {name: porosity_end, file: porosity.csv, column: porosity_mean, stage: cyclic, at: last,
         tolerance: {absolute: 0.015}}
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
  # The geocell chamber of the steps-per-cycle study (reduced_geocell.yaml): the staged fill around
  # the 2/3-size pocket (14,512 spheres, 42,756 bonds), the seat, the preload and 10 cycles at
  # P = 1,333, ~4-7 min on 2 ranks. It checks the geocell's bonds (geocell.csv) beside the
  # ballast: the bonds the fill breaks and the tensile strain the fill and the cycles leave. The
  # fill breaks either ~65 or ~170-230 pocket bonds, depending on the partition.
  - name: reduced_geocell
    scenario: reduced_geocell.yaml
    set: ["stages.cyclic.duration=0.2", "output.snapshot_every=0"]
    metrics:
      - {name: porosity_settled, file: porosity.csv, column: porosity_mean, stage: settle, at: last,
         tolerance: {absolute: 0.016}}
      - {name: sleeper_seated_mm, column: sleeper_dz, stage: seat, at: last, scale: -1000.0,
         tolerance: {absolute: 8.0}}
      - {name: geocell_broken_filled, file: geocell.csv, column: bonds_broken, stage: preload, at: last,
         tolerance: {absolute: 160}}
      - {name: geocell_strain_filled_pct, file: geocell.csv, column: mean_tensile_strain, stage: preload, at: last,
         scale: 100.0, tolerance: {absolute: 0.19}}
      - {name: cyclic_mm, column: sleeper_dz, stage: cyclic, at: last, minus: stage_start, scale: -1000.0,
         tolerance: {absolute: 2.5}}
      - {name: geocell_strain_cycled_pct, file: geocell.csv, column: mean_tensile_strain, stage: cyclic, at: last,
         scale: 100.0, tolerance: {absolute: 0.18}}
      - {name: porosity_end, file: porosity.csv, column: porosity_mean, stage: cyclic, at: last,
         tolerance: {absolute: 0.023}}
      - {name: bonds_broken, column: bonds_broken, at: last, tolerance: {absolute: 160}}
references: regression_references.yaml
