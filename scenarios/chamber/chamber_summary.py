#!/usr/bin/python3
"""Summary of a chamber run: sleeper pressure vs settlement, normal stiffness, breakages, porosity.

usage: chamber_summary.py RUN_DIR [--area A] [--plot FILE.png] [--sleeper-lo Z]

Settlement is the sleeper's downward travel since the start of the first loading stage
(monotonic, preload or cyclic); pressure is its vertical contact force over its area (m^2,
default 0.0875, the 250 x 350 mm sleeper). Normal stiffness = pressure / settlement (kPa/mm, the
seed's definition: 19.7 kPa/mm for Test 1), as the secant at the last row and a least-squares
slope through the origin. Breakages are counted from the start of loading (bonds broken while
pouring are reported apart).

With --sleeper-lo (the z of the sleeper box's underside in the scenario, m) it also splits the
ballast breakages of the loading (bodies listed in bodies.csv) by thirds of the layer's depth
under the seated sleeper. The seed's layers are 100 mm thirds of a 300 mm layer; ours is ~250 mm
deep, so its 200-300 mm band is mostly the sleeper's own travel, and thirds compare like with like.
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
    ap.add_argument("--sleeper-lo", type=float)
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
    if a.sleeper_lo is not None:
        breaks_by_third(a.run, a.sleeper_lo + float(load[0]["sleeper_dz"]), float(load[0]["time"]))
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


def breaks_by_third(run, depth, start):
    """Ballast breakages from `start` (s) by thirds of the seated layer, `depth` m deep."""
    bodies_csv = os.path.join(run, "bodies.csv")
    bodies = {r["body"] for r in csv.DictReader(open(bodies_csv))} if os.path.exists(bodies_csv) else None
    z = [float(r["z"]) for r in csv.DictReader(open(os.path.join(run, "breaks.csv")))
         if float(r["time"]) >= start and (bodies is None or r["body"] in bodies)]
    third = depth / 3.0
    counts = [sum(1 for v in z if v >= 2 * third), sum(1 for v in z if third <= v < 2 * third),
              sum(1 for v in z if v < third)]
    which = "ballast bodies" if bodies is not None else "all bonds (no bodies.csv)"
    print(f"layer {1e3 * depth:.0f} mm deep under the seated sleeper; breakages of {which} by third, "
          f"top / middle / bottom: {counts[0]} / {counts[1]} / {counts[2]} (of {len(z)})")


if __name__ == "__main__":
    main()
