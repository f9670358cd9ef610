# Regression references: written by `ballast regress SUITE.yaml --update-references`, not by hand.
# Each value has 17 significant digits; commit, date and ranks say where it was made.
cases:
  - name: tiny
    commit: "54fe8254c719-dirty"
    date: "2026-12-23T21:30:16Z"
    ranks: 2
    scenario_hash: "57551d4861d0a9e3"
    metrics:
      - {name: porosity_settled, value: 0.54733813500000006, definition: "porosity.csv porosity_mean stage settle at last scale 1"}
      - {name: sleeper_seated_mm, value: 41.731482032499997, definition: "timeseries.csv sleeper_dz stage seat at last scale -1000"}
      - {name: push_mm, value: 12, definition: "timeseries.csv sleeper_dz stage monotonic at last minus stage_start scale -1000"}
      - {name: push_kpa, value: 3.2243347495200929, definition: "timeseries.csv sleeper_stress stage monotonic at mean_last_half scale -0.001"}
      - {name: push_peak_kpa, value: 37.12602348250001, definition: "timeseries.csv sleeper_stress stage monotonic at min scale -0.001"}
      - {name: cycle_mm, value: 0.3566537018749994, definition: "timeseries.csv sleeper_dz stage cyclic at last minus stage_start scale -1000"}
      - {name: porosity_end, value: 0.54087806156250007, definition: "porosity.csv porosity_mean stage cyclic at last scale 1"}
      - {name: bonds_broken, value: 0.71875, definition: "timeseries.csv bonds_broken stage * at last scale 1"}
  - name: reduced
    commit: "eedf89db7356"
    date: "2026-12-13T12:27:05Z"
    ranks: 2
    scenario_hash: "9ec1fa8743578a29"
    metrics:
      - {name: porosity_poured, value: 0.42493721000000001, definition: "porosity.csv porosity_mean stage pour at last scale 1"}
      - {name: porosity_settled, value: 0.42590521999999997, definition: "porosity.csv porosity_mean stage settle at last scale 1"}
      - {name: sleeper_seated_mm, value: 121.1020406, definition: "timeseries.csv sleeper_dz stage seat at last scale -1000"}
      - {name: push_kpa, value: 46.941591213953501, definition: "timeseries.csv sleeper_stress stage monotonic at mean_last_half scale -0.001"}
      - {name: push_end_kpa, value: 71.263777279999999, definition: "timeseries.csv sleeper_stress stage monotonic at last scale -0.001"}
      - {name: cyclic_mm, value: 0.39842249999999524, definition: "timeseries.csv sleeper_dz stage cyclic at last minus stage_start scale -1000"}
      - {name: porosity_end, value: 0.42289491000000001, definition: "porosity.csv porosity_mean stage cyclic at last scale 1"}
      - {name: bonds_broken, value: 0, definition: "timeseries.csv bonds_broken stage * at last scale 1"}
  - name: reduced_geocell
    commit: "fe31a75"
    date: "2026-12-24T08:58:15Z"
    ranks: 2
    scenario_hash: "3eb67c5083ec8d39"
    metrics:
      - {name: porosity_settled, value: 0.42410613000000003, definition: "porosity.csv porosity_mean stage settle at last scale 1"}
      - {name: sleeper_seated_mm, value: 180.7036578, definition: "timeseries.csv sleeper_dz stage seat at last scale -1000"}
      - {name: geocell_broken_filled, value: 167, definition: "geocell.csv bonds_broken stage preload at last scale 1"}
      - {name: geocell_strain_filled_pct, value: 0.75608725811235844, definition: "geocell.csv mean_tensile_strain stage preload at last scale 100"}
      - {name: cyclic_mm, value: 5.2653061999999862, definition: "timeseries.csv sleeper_dz stage cyclic at last minus stage_start scale -1000"}
      - {name: geocell_strain_cycled_pct, value: 0.80271327404313875, definition: "geocell.csv mean_tensile_strain stage cyclic at last scale 100"}
      - {name: porosity_end, value: 0.42271046000000001, definition: "porosity.csv porosity_mean stage cyclic at last scale 1"}
      - {name: bonds_broken, value: 168, definition: "timeseries.csv bonds_broken stage * at last scale 1"}
