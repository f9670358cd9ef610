#!/usr/bin/python3
"""Summary of a chamber run: sleeper pressure vs settlement, normal stiffness, breakages, porosity.

usage: chamber_summary.py RUN_DIR [--area A] [--plot FILE.png]

Settlement is the sleeper's downward travel since the start of the first loading stage
(monotonic, preload or cyclic); pressure is its vertical contact force over its area (m^2,
default 0.0875, the 250 x 350 mm sleeper). Normal stiffness = pressure / settlement (kPa/mm, the
seed's definition: 19.7 kPa/mm for Test 1), as the secant at the last row and a least-squares
slope through the origin. Breakages are counted from the start of loading (bonds broken while
pouring are reported apart).
"""
import argparse
import csv
import os

LOADING = ("monotonic", "preload", "cyclic")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--area", type=float, default=0.0875)
    ap.add_argument("--plot")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(os.path.join(a.run, "timeseries.csv"))))
    load = [r for r in rows if r["stage"] in LOADING]
    print(f"rows {len(rows)}, last step {rows[-1]['step']}, stage {rows[-1]['stage']}")
    print(f"bonds intact {rows[-1]['bonds_intact']}, broken {rows[-1]['bonds_broken']}")
    pcsv = os.path.join(a.run, "porosity.csv")
    if os.path.exists(pcsv):
        for p in csv.DictReader(open(pcsv)):
            cols = [float(p[f"porosity_{k}"]) for k in range(12) if f"porosity_{k}" in p]
            seed = sum(cols[:6]) / len(cols[:6])
            inner = sum(cols[6:]) / len(cols[6:]) if len(cols) > 6 else float("nan")
            print(f"porosity after {p['stage']:10s} step {p['step']:>7s}: seed spheres {seed:.3f}, inside {inner:.3f}")
    if not load:
        print("no loading rows yet")
        return
    z0 = float(load[0]["sleeper_dz"])
    b0 = int(load[0]["bonds_broken"])
    print(f"broken before loading {b0}")
    s, p, b = [], [], []
    for r in load:
        s.append(1e3 * (z0 - float(r["sleeper_dz"])))
        p.append(1e-3 * float(r["sleeper_fz"]) / a.area)
        b.append(int(r["bonds_broken"]) - b0)
    print("settlement_mm,pressure_kPa,breakages")
    step = max(1, len(s) // 20)
    for k in list(range(0, len(s), step)) + [len(s) - 1]:
        print(f"{s[k]:.3f},{p[k]:.2f},{b[k]}")
    if s[-1] > 0:
        fit = sum(x * y for x, y in zip(s, p)) / sum(x * x for x in s)
        print(f"normal stiffness: secant {p[-1] / s[-1]:.2f} kPa/mm at {s[-1]:.2f} mm, fit through 0 {fit:.2f} kPa/mm")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.5))
        ax[0].plot(s, p)
        ax[0].set_xlabel("settlement (mm)")
        ax[0].set_ylabel("sleeper pressure (kPa)")
        ax[1].plot(s, b)
        ax[1].set_xlabel("settlement (mm)")
        ax[1].set_ylabel("bond breakages")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)


if __name__ == "__main__":
    main()
