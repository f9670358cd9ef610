# Regression references: written by `ballast regress SUITE.yaml --update-references`, not by hand.
# Each value has 17 significant digits; commit, date and ranks say where it was made.
cases:
  - name: tiny
    commit: "39c3445321f5-dirty"
    date: "2026-12-12T23:06:33Z"
    ranks: 2
    scenario_hash: "cd4fdbc7ce3e1efe"
    metrics:
      - {name: porosity_settled, value: 0.47689582000000003, definition: "porosity.csv porosity_mean stage settle at last scale 1"}
      - {name: sleeper_seated_mm, value: 37.102426389999998, definition: "timeseries.csv sleeper_dz stage seat at last scale -1000"}
      - {name: push_mm, value: 12.000000000000004, definition: "timeseries.csv sleeper_dz stage monotonic at last minus stage_start scale -1000"}
      - {name: push_kpa, value: 21.495457784390236, definition: "timeseries.csv sleeper_stress stage monotonic at mean_last_half scale -0.001"}
      - {name: push_peak_kpa, value: 59.097853049999998, definition: "timeseries.csv sleeper_stress stage monotonic at min scale -0.001"}
      - {name: cycle_mm, value: 0.35699869999999967, definition: "timeseries.csv sleeper_dz stage cyclic at last minus stage_start scale -1000"}
      - {name: porosity_end, value: 0.47528247000000001, definition: "porosity.csv porosity_mean stage cyclic at last scale 1"}
      - {name: bonds_broken, value: 0, definition: "timeseries.csv bonds_broken stage * at last scale 1"}
