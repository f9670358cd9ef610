#!/usr/bin/python3
"""How hard the stones press on the geocell: the ballast-geocell contacts of one checkpoint
(overlaps and forces) against the contacts between stones.

usage: wall_contacts.py SNAPSHOT_DIR [--wall-emod PA] [--stone-emod PA] [--stones NAME]
                        [--wall-prefix PREFIX]

SNAPSHOT_DIR holds all rank_*.h5 of one step. Spheres of the materials whose names start with
--wall-prefix (default geocell) are the wall, those of --stones (default ballast) the stones. A
contact is a pair that overlaps; its force is the linear law's k overlap with PFC's
deformability stiffness k = pi min(R1, R2)^2 E* / (R1 + R2), E* --wall-emod for stone-wall
(default 1.5e6 Pa, the seed's Table 2) and --stone-emod between stones of different bodies
(default 1.2e9 Pa, Table 1). It prints the overlaps in mm and in wall-sphere radii, the share of
contacts deeper than the wall sphere's radius and diameter, and the wall's force on each stone
sphere that touches it, beside the forces between stones.
"""
import argparse
import glob
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from geocell_tear import material_names  # noqa: E402


def read_spheres(snapshot):
    paths = sorted(glob.glob(os.path.join(snapshot, "rank_*.h5")))
    if not paths:
        sys.exit(f"wall_contacts: no rank_*.h5 in {snapshot}")
    parts = {k: [] for k in ("position", "radius", "material", "body")}
    for path in paths:
        with h5py.File(path, "r") as f:
            for k in parts:
                parts[k].append(f["spheres/" + k][:])
            text = f["scenario/text"][0]
            names = material_names(text.decode() if isinstance(text, bytes) else str(text))
            step = int(f.attrs["step"])
    out = {k: np.concatenate(v) for k, v in parts.items()}
    out["names"], out["step"] = names, step
    return out


def pairs_within(xa, xb, cutoff):
    """Index pairs (i, j) with |xa[i] - xb[j]| < cutoff, and their distances: a cell list of
    cell size `cutoff`, so only the 27 neighbouring cells of each point are searched."""
    lo = np.minimum(xa.min(axis=0), xb.min(axis=0)) - cutoff
    ca = np.floor((xa - lo) / cutoff).astype(np.int64) + 1
    cb = np.floor((xb - lo) / cutoff).astype(np.int64) + 1
    dims = np.maximum(ca.max(axis=0), cb.max(axis=0)) + 2

    def key(c):
        return (c[:, 0] * dims[1] + c[:, 1]) * dims[2] + c[:, 2]

    order = np.argsort(key(cb), kind="stable")
    sorted_keys = key(cb)[order]
    found_i, found_j = [], []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                k = key(ca + np.array([dx, dy, dz]))
                left = np.searchsorted(sorted_keys, k, side="left")
                count = np.searchsorted(sorted_keys, k, side="right") - left
                total = int(count.sum())
                if total == 0:
                    continue
                i = np.repeat(np.arange(len(xa)), count)
                within = np.arange(total) - np.repeat(np.cumsum(count) - count, count)
                found_i.append(i)
                found_j.append(order[np.repeat(left, count) + within])
    if not found_i:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    i, j = np.concatenate(found_i), np.concatenate(found_j)
    d = np.linalg.norm(xa[i] - xb[j], axis=1)
    keep = d < cutoff
    return i[keep], j[keep], d[keep]


def stiffness(r1, r2, emod):
    """PFC's deformability method: k = A E* / L, A = pi min(R1, R2)^2, L = R1 + R2."""
    return np.pi * np.minimum(r1, r2) ** 2 * emod / (r1 + r2)


def percentiles(v, qs=(50, 90, 99, 100)):
    return [float(np.percentile(v, q)) for q in qs] if len(v) else [float("nan")] * len(qs)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("snapshot")
    ap.add_argument("--wall-emod", type=float, default=1.5e6)
    ap.add_argument("--stone-emod", type=float, default=1.2e9)
    ap.add_argument("--stones", default="ballast")
    ap.add_argument("--wall-prefix", default="geocell")
    args = ap.parse_args(argv)
    s = read_spheres(args.snapshot)
    names, mat = s["names"], s["material"]
    if args.stones not in names:
        sys.exit(f"wall_contacts: no material '{args.stones}' in {names}")
    wall = np.isin(mat, [k for k, n in enumerate(names) if n.startswith(args.wall_prefix)])
    stone = mat == names.index(args.stones)
    xw, rw, xs, rs, body = s["position"][wall], s["radius"][wall], s["position"][stone], s["radius"][stone], s["body"][stone]
    print(f"step {s['step']}: {int(wall.sum())} wall spheres, {int(stone.sum())} stone spheres")
    if wall.sum() == 0 or stone.sum() == 0:
        return

    i, j, d = pairs_within(xs, xw, float(rs.max() + rw.max()))
    overlap = rs[i] + rw[j] - d
    touch = overlap > 0
    i, j, overlap = i[touch], j[touch], overlap[touch]
    force = stiffness(rs[i], rw[j], args.wall_emod) * overlap
    print(f"stone-wall contacts: {len(i)}, {len(np.unique(i))} stone spheres on {len(np.unique(j))} wall spheres")
    mm = percentiles(1e3 * overlap)
    radii = percentiles(overlap / rw[j])
    f = percentiles(force)
    print("  overlap 50 / 90 / 99 / 100 %: " + " / ".join(f"{v:.2f}" for v in mm) + " mm = "
          + " / ".join(f"{v:.2f}" for v in radii) + " wall-sphere radii")
    print(f"  deeper than the wall sphere's radius: {100 * np.mean(overlap > rw[j]):.1f} %, "
          f"than its diameter: {100 * np.mean(overlap > 2 * rw[j]):.1f} %")
    print("  force per contact 50 / 90 / 99 / 100 %: " + " / ".join(f"{v:.3g}" for v in f) + " N")
    per_sphere = np.bincount(i, weights=force, minlength=len(xs))
    contacts = np.bincount(i, minlength=len(xs))
    on = contacts > 0
    g = percentiles(per_sphere[on])
    print(f"  the wall's force on a stone sphere touching it (median {int(np.median(contacts[on]))} contacts): "
          "50 / 90 / 99 / 100 %: " + " / ".join(f"{v:.3g}" for v in g) + " N")

    a, b, d2 = pairs_within(xs, xs, float(2 * rs.max()))
    keep = (a < b) & ((body[a] != body[b]) | (body[a] < 0))  # not two spheres of one stone
    a, b, d2 = a[keep], b[keep], d2[keep]
    o2 = rs[a] + rs[b] - d2
    t2 = o2 > 0
    f2 = stiffness(rs[a[t2]], rs[b[t2]], args.stone_emod) * o2[t2]
    h = percentiles(f2)
    print(f"stone-stone contacts (different bodies): {int(t2.sum())}, force 50 / 90 / 99 / 100 %: "
          + " / ".join(f"{v:.3g}" for v in h) + " N")


if __name__ == "__main__":
    main()
