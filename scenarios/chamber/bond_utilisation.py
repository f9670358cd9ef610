#!/usr/bin/python3
"""How close the intact parallel bonds of a snapshot are to failing.

usage: bond_utilisation.py SNAPSHOT_DIR [SNAPSHOT_DIR ...]

For every intact bond of a snapshot (all rank files of one step) it evaluates the strength
criteria of engine/bond/parallel_bond.hpp from the stored section and state:
  tension:  u_t = (fn/A + beta |Mb| rbar / I) / sigma_c
  shear:    u_s = (|Fs|/A + beta |Mt| rbar / J) / (c - (fn/A) tan phi)
and its utilisation u = max(u_t, u_s): a bond breaks at u = 1. The bonds are split by their
tensile strength (one class per distinct sigma_c: ballast and the geocell's wall and junction
bonds) and reported as percentiles and counts above 0.5, 0.8 and 0.9.
"""
import glob
import math
import os
import sys

import h5py
import numpy as np


def load(snapshot):
    sections, states = [], []
    for path in sorted(glob.glob(os.path.join(snapshot, "rank_*.h5"))):
        with h5py.File(path, "r") as f:
            scol = [c.decode() for c in f["bonds/section_columns"][:]]
            tcol = [c.decode() for c in f["bonds/state_columns"][:]]
            keep = f["bonds/broken"][:] == 0
            sections.append({c: f["bonds/section"][:, k][keep] for k, c in enumerate(scol)})
            states.append({c: f["bonds/state"][:, k][keep] for k, c in enumerate(tcol)})
    if not sections:
        sys.exit(f"bond_utilisation: no rank_*.h5 in {snapshot}")
    join = lambda parts: {c: np.concatenate([p[c] for p in parts]) for c in parts[0]}
    return join(sections), join(states)


def utilisation(s, st):
    r = s["radius"]
    area = math.pi * r * r
    inertia = 0.25 * math.pi * r ** 4
    polar = 2.0 * inertia
    mb = np.sqrt(st["mb_x"] ** 2 + st["mb_y"] ** 2 + st["mb_z"] ** 2)
    fs = np.sqrt(st["fs_x"] ** 2 + st["fs_y"] ** 2 + st["fs_z"] ** 2)
    normal = st["fn"] / area
    sigma = normal + s["beta"] * mb * r / inertia
    tau = fs / area + s["beta"] * np.abs(st["mt"]) * r / polar
    shear_limit = s["cohesion"] - normal * s["tan_phi"]
    u_t = sigma / s["sigma_c"]
    u_s = np.where(shear_limit > 0.0, tau / np.maximum(shear_limit, 1e-300), np.inf)
    return np.maximum(u_t, u_s), u_t, u_s


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for snapshot in sys.argv[1:]:
        s, st = load(snapshot)
        u, u_t, u_s = utilisation(s, st)
        print(f"{snapshot}: {len(u)} intact bonds")
        print("| sigma_c (MPa) | bonds | median u | 99 % | 99.9 % | max u | u > 0.5 | u > 0.8 | u > 0.9 | max by tension / shear |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for sc in np.unique(s["sigma_c"]):
            m = s["sigma_c"] == sc
            q = np.percentile(u[m], [50, 99, 99.9])
            print(f"| {sc / 1e6:.1f} | {m.sum()} | {q[0]:.3f} | {q[1]:.3f} | {q[2]:.3f} | {u[m].max():.3f} | "
                  f"{(u[m] > 0.5).sum()} | {(u[m] > 0.8).sum()} | {(u[m] > 0.9).sum()} | "
                  f"{u_t[m].max():.3f} / {u_s[m].max():.3f} |")


if __name__ == "__main__":
    main()
