#!/usr/bin/env python3
"""Figures of a `ballast loop` run: measured vs simulated (declared model and chosen model) per
curve, and the residuals before and after, from RUN_DIR/points.csv.

usage: plot_loop.py RUN_DIR   (writes RUN_DIR/measured_vs_simulated.png and RUN_DIR/residuals.png)
"""
import csv
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_points(path):
    curves = OrderedDict()
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            c = curves.setdefault(row["label"], {"held_out": row["held_out"] == "1", "x": [], "y": [], "s": [], "base": [], "chosen": []})
            c["x"].append(float(row["x"]))
            c["y"].append(float(row["measured"]))
            c["s"].append(float(row["sigma"]))
            c["base"].append(float(row["base"]))
            c["chosen"].append(float(row["chosen"]))
    return curves


def main(run_dir):
    curves = read_points(f"{run_dir}/points.csv")
    log_x = all(x > 0 for c in curves.values() for x in c["x"]) and max(max(c["x"]) for c in curves.values()) > 100 * min(min(c["x"]) for c in curves.values())
    fig, ax = plt.subplots(figsize=(8, 5.5))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (label, c) in enumerate(curves.items()):
        col = colours[k % len(colours)]
        tag = " (held out)" if c["held_out"] else ""
        ax.errorbar(c["x"], c["y"], yerr=c["s"], fmt="o", ms=3, color=col, alpha=0.7, label=f"measured {label}{tag}")
        ax.plot(c["x"], c["base"], "--", color=col, lw=1)
        ax.plot(c["x"], c["chosen"], "-", color=col, lw=1.5)
    if log_x:
        ax.set_xscale("log")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title("measured (points), declared model (dashed), chosen model (solid)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(f"{run_dir}/measured_vs_simulated.png", dpi=120)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for k, (label, c) in enumerate(curves.items()):
        col = colours[k % len(colours)]
        for ax, key in zip(axes, ("base", "chosen")):
            z = [(y - m) / s for y, m, s in zip(c["y"], c[key], c["s"])]
            ax.plot(c["x"], z, "o-", ms=3, lw=0.8, color=col, label=label)
    for ax, title in zip(axes, ("declared model", "chosen model")):
        ax.axhline(0, color="k", lw=0.8)
        ax.axhspan(-2, 2, color="0.9", zorder=0)
        if log_x:
            ax.set_xscale("log")
        ax.set_title(f"residual / sigma: {title}")
        ax.set_xlabel("x")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(f"{run_dir}/residuals.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
