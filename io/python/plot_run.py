#!/usr/bin/env python3
"""Example: plots a run's time series (kinetic energy and wall stresses against time) and one
field of its last merged snapshot (sphere speed against height), as PNG files.

    python3 io/python/plot_run.py out/run [--output-dir out/run/plots]
"""

import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import ballast_post as bp  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir")
    parser.add_argument("--output-dir", default=None)
    args = parser.parse_args()
    run = pathlib.Path(args.run_dir)
    out = pathlib.Path(args.output_dir) if args.output_dir else run / "plots"
    out.mkdir(parents=True, exist_ok=True)

    series = bp.load_timeseries(run / "timeseries.csv")
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    ax1.plot(series["time"], series["kinetic"], label="kinetic")
    ax1.plot(series["time"], series["bond_strain"], label="bond strain")
    ax1.set_ylabel("energy (J)")
    ax1.legend()
    for name in series:
        if name.endswith("_stress") and np.any(series[name] != 0.0):
            ax2.plot(series["time"], series[name] / 1e3, label=name[: -len("_stress")])
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("wall stress (kPa)")
    if ax2.lines:
        ax2.legend()
    fig.tight_layout()
    fig.savefig(out / "timeseries.png", dpi=100)
    plt.close(fig)

    snapshots = bp.merged_snapshots(run)
    if not snapshots:
        print(f"{run}: no merged snapshots (run `ballast merge {run}` first)", file=sys.stderr)
        return 1
    snap = bp.load_snapshot(snapshots[-1])
    speed = np.linalg.norm(snap.spheres["velocity"], axis=1)
    fig, ax = plt.subplots(figsize=(6, 5))
    sc = ax.scatter(snap.spheres["position"][:, 2], speed, c=snap.spheres["radius"], s=6)
    fig.colorbar(sc, label="radius (m)")
    ax.set_xlabel("height z (m)")
    ax.set_ylabel("speed (m/s)")
    ax.set_title(f"step {snap.step}, t = {snap.time:.4g} s, {int(snap.bonds['broken'].sum())} broken bonds")
    fig.tight_layout()
    fig.savefig(out / "field.png", dpi=100)
    plt.close(fig)
    print(f"wrote {out / 'timeseries.png'} and {out / 'field.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
