#!/usr/bin/python3
"""Per-cycle stress envelope, settlement and sleeper speed of a cyclic chamber run.

usage: cycle_envelope.py RUN_DIR [RUN_DIR...] [--wall sleeper] [--area A] [--stage cyclic]
                         [--cycles 1,10,100] [--frequency F] [--plot settlement.png]

Reads RUN_DIR/timeseries.csv (the wall's force, displacement and velocity columns) and
RUN_DIR/measure.csv (`measure: test: cyclic`, the permanent settlement per cycle), whose cycle
count over the stage's duration gives the frequency. A run still under way has no measure.csv
yet: give --frequency (Hz), and the settlement is the wall's downward travel since the stage's
first row, read as the measure does at each cycle's load minimum (phase n - 1/4). Per cycle it fits the
stress with a mean, a drift and three harmonics (as the cycle servo does) and prints the fitted
peaks, the raw 2-98 % range, the fit's rms residual and the settlement; then a summary over the
second half of the cycles, with the 95th-percentile sleeper speed.

A run continued by restarts lives in several directories: give them in order, the one holding the
stage's start first. Their rows join by step: a later piece replaces the earlier ones' rows from
its own first step on, since a continuation starts at its checkpoint, which may lie before the
step where the earlier piece stopped. The settlement comes from the sleeper's travel, so
--frequency is needed.
"""
import argparse
import csv
import math
import os

import numpy as np


def fit_peaks(phase, stress):
    """Peaks of mean + drift + three harmonics fitted to (phase in [0, 1), stress), without drift."""
    def columns(s):
        return [np.ones_like(s), s - 0.5] + [g(2 * math.pi * h * s) for h in (1, 2, 3) for g in (np.sin, np.cos)]
    a = np.stack(columns(phase), 1)
    c, *_ = np.linalg.lstsq(a, stress, rcond=None)
    residual = float(np.sqrt(np.mean((a @ c - stress) ** 2)))
    c[1] = 0.0
    s = np.linspace(0.0, 1.0, 256, endpoint=False) + 0.5 / 256
    y = np.stack(columns(s), 1) @ c
    return float(y.min()), float(y.max()), residual


def plot_settlement(out, title, path):
    """Permanent settlement against N on a log axis, as the seed's Fig. 22 shows it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = [o[0] for o in out if not math.isnan(o[6])]
    s = [o[6] for o in out if not math.isnan(o[6])]
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    ax.plot(n, s, linewidth=1.2)
    ax.set_xscale("log")
    ax.set_xlabel("number of cycles N")
    ax.set_ylabel("permanent settlement (mm)")
    ax.set_title(title, fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", nargs="+", help="the run, or its pieces in order")
    ap.add_argument("--wall", default="sleeper")
    ap.add_argument("--area", type=float, help="m^2 (default: the wall's stress column)")
    ap.add_argument("--stage", default="cyclic")
    ap.add_argument("--cycles", default="1,5,10,20,50,100,200,500,1000")
    ap.add_argument("--frequency", type=float, help="Hz; needed without measure.csv")
    ap.add_argument("--plot", metavar="PNG", help="also plot the settlement against N on a log axis")
    args = ap.parse_args()
    rows = []
    for piece in args.run_dir:
        new = [r for r in csv.DictReader(open(os.path.join(piece, "timeseries.csv"))) if r["stage"] == args.stage]
        if new:
            first = int(new[0]["step"])
            rows = [r for r in rows if int(r["step"]) < first] + new
    name = " + ".join(args.run_dir)
    if len(rows) < 2:
        raise SystemExit(f"{name}: no rows in stage '{args.stage}' in timeseries.csv")
    t = np.array([float(r["time"]) for r in rows])
    dt_row = t[1] - t[0]
    measure_csv = os.path.join(args.run_dir[0], "measure.csv")
    if len(args.run_dir) == 1 and os.path.exists(measure_csv):
        settlement = {int(r["cycle"]): 1e3 * float(r["displacement"]) for r in csv.DictReader(open(measure_csv))}
        cycles = max(settlement)
        # The measure's cycles span the stage: its duration over their count is the period.
        period = (t[-1] - t[0] + dt_row) / cycles
    elif args.frequency:
        period = 1.0 / args.frequency
        cycles = int(np.floor((t[-1] - t[0] + dt_row) / period + 1e-9))
        dz = np.array([float(r[f"{args.wall}_dz"]) for r in rows])
        # As the measure does: at the load minimum of cycle n, phase n - 1/4 (the first row there).
        at_minimum = np.floor((t - t[0] + dt_row) / period + 0.25 + 1e-9).astype(int)
        # The rows are in time order, so each cycle's first row at its minimum is a first occurrence.
        minima, first_row = np.unique(at_minimum, return_index=True)
        settlement = {int(n): 1e3 * (dz[0] - dz[i]) for n, i in zip(minima, first_row) if 1 <= n <= cycles}
    elif len(args.run_dir) > 1:
        raise SystemExit(f"{name}: a run in pieces needs --frequency (each piece's measure.csv starts at its restart)")
    else:
        raise SystemExit(f"{measure_csv}: not found (a run under way): give --frequency")
    # Compression positive: the spheres push the sleeper up (+z force), and the time series'
    # stress column is negative in compression.
    if args.area:
        stress = np.array([float(r[f"{args.wall}_fz"]) / args.area / 1e3 for r in rows])
    else:
        stress = np.array([-float(r[f"{args.wall}_stress"]) / 1e3 for r in rows])
    speed = np.array([abs(float(r[f"{args.wall}_vz"])) for r in rows])
    phase = (t - t[0] + dt_row) / period
    index = np.floor(phase + 1e-9).astype(int)
    out = []
    # index is non-decreasing, so each cycle is one slice of the rows.
    bounds = np.searchsorted(index, np.arange(cycles + 1), side="left")
    for n in range(cycles):
        m = slice(bounds[n], bounds[n + 1])
        samples = bounds[n + 1] - bounds[n]
        if samples < 2:
            continue
        # Eight coefficients need twice as many samples to mean anything; with fewer a cycle
        # keeps its raw range and settlement, and its fitted peaks are left blank.
        lo, hi, res = fit_peaks(phase[m] - n, stress[m]) if samples >= 16 else (math.nan,) * 3
        out.append((n + 1, lo, hi, np.percentile(stress[m], 2), np.percentile(stress[m], 98), res,
                    settlement.get(n + 1, float("nan"))))
    if args.plot:
        plot_settlement(out, name, args.plot)
    shown = {int(c) for c in args.cycles.split(",")}
    print(f"{name}: {cycles} cycles, period {period:.6g} s")
    print("   N  fitted peaks (kPa)   raw 2-98 % (kPa)   fit rms (kPa)  settlement (mm)")
    for n, lo, hi, p2, p98, res, s in out:
        if n in shown or n == cycles:
            print(f"{n:4d}  {lo:7.1f} .. {hi:6.1f}   {p2:7.1f} .. {p98:6.1f}   {res:8.1f}     {s:8.2f}")
    late = [o for o in out if o[0] > cycles // 2 and not math.isnan(o[1])]
    if not late:
        print(f"no fitted peaks: fewer than 16 time-series rows a cycle (output.timeseries_every);"
              f" sleeper speed 95th percentile {np.percentile(speed, 95):.3g} m/s")
        return
    print(f"cycles {late[0][0]}-{late[-1][0]}: fitted peaks {min(o[1] for o in late):.1f}-{max(o[1] for o in late):.1f}"
          f" .. {min(o[2] for o in late):.1f}-{max(o[2] for o in late):.1f} kPa,"
          f" mean {np.mean([o[1] for o in late]):.1f} .. {np.mean([o[2] for o in late]):.1f};"
          f" worst fitted upper peak over all cycles {max(o[2] for o in out):.1f} kPa (N = {max(out, key=lambda o: o[2])[0]});"
          f" sleeper speed 95th percentile {np.percentile(speed, 95):.3g} m/s")


if __name__ == "__main__":
    main()
