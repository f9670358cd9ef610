#!/usr/bin/python3
"""Settlement against N (log axis) for runs of one chamber at different steps per cycle P.

usage: plot_time_scaling.py OUT.png TITLE:P=RUN_DIR,P=RUN_DIR,... [TITLE:...]

Each TITLE:... group is one panel; RUN_DIR holds the measure.csv of a cyclic run (`measure: test:
cyclic`), whose rows are the permanent settlement at the end of each cycle.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def settlement(run_dir):
    rows = list(csv.DictReader(open(os.path.join(run_dir, "measure.csv"))))
    return [int(r["cycle"]) for r in rows], [1000.0 * float(r["displacement"]) for r in rows]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    panels = []
    for arg in sys.argv[2:]:
        title, _, runs = arg.partition(":")
        panels.append((title, [r.split("=", 1) for r in runs.split(",")]))
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False)
    for ax, (title, runs) in zip(axes[0], panels):
        for p, run_dir in runs:
            n, s = settlement(run_dir)
            ax.plot(n, s, marker="o", markersize=2, label=f"P = {p}")
        ax.set_xscale("log")
        ax.set_xlabel("number of cycles N")
        ax.set_ylabel("permanent settlement (mm)")
        ax.set_title(title)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
