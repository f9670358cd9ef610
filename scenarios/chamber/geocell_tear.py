#!/usr/bin/python3
"""How a bonded sheet (the geocell's cell wall) tore: the path of its breaks, the bonds that were
most loaded before, and whether stones pressed on the break sites.

usage: geocell_tear.py SNAPSHOT_DIR BREAKS_CSV STEP_FROM STEP_TO [--material NAME] [--stones NAME]
                       [--link MM] [--top K]

SNAPSHOT_DIR is a checkpoint taken before the breaks (all rank_*.h5 of one step); BREAKS_CSV a
run's breaks.csv. The breaks with STEP_FROM <= step < STEP_TO between two spheres of --material
(default geocell_wall) are taken in the order they happened, and it reports:
  - the chain: each break's distance to the nearest earlier one (a crack runs when most are
    within --link mm, default 5) and where the path starts and ends;
  - the --top (default 5) most loaded intact bonds of that material in the snapshot, with the
    axial and bending parts of the tensile criterion (bond_utilisation.py's u), and the first
    breaks' utilisation there: a crack starts at the most loaded bonds and its next bonds break
    at a lower one, loaded by the ones that went;
  - the clearance from each break site to the nearest sphere of --stones (default ballast),
    against that of the material's spheres in general: negative inside a stone.
"""
import argparse
import csv
import glob
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bond_utilisation import utilisation  # noqa: E402


def material_names(scenario_text):
    """Material names in the order of the scenario's `materials:` list (the snapshot's indices)."""
    names, inside = [], False
    for line in scenario_text.splitlines():
        stripped = line.strip()
        if line.startswith("materials:"):
            inside = True
        elif inside and stripped.startswith("- "):
            body = stripped[2:].strip().lstrip("{")
            name = body.split("name:", 1)[1].split(",")[0].strip().strip("}'\"") if "name:" in body else ""
            names.append(name)
        elif inside and stripped and not stripped.startswith("#") and not line.startswith(" "):
            break
    return names


def read_snapshot(snapshot):
    paths = sorted(glob.glob(os.path.join(snapshot, "rank_*.h5")))
    if not paths:
        sys.exit(f"geocell_tear: no rank_*.h5 in {snapshot}")
    parts = {k: [] for k in ("id", "position", "radius", "material", "a", "b", "broken", "section", "state")}
    for path in paths:
        with h5py.File(path, "r") as f:
            for k in ("id", "position", "radius", "material"):
                parts[k].append(f["spheres/" + k][:])
            for k in ("a", "b", "broken", "section", "state"):
                parts[k].append(f["bonds/" + k][:])
            scol = [c.decode() for c in f["bonds/section_columns"][:]]
            tcol = [c.decode() for c in f["bonds/state_columns"][:]]
            text = f["scenario/text"][0]
            names = material_names(text.decode() if isinstance(text, bytes) else str(text))
            step = int(f.attrs["step"])
    snap = {k: np.concatenate(v) for k, v in parts.items()}
    snap["section"] = {c: snap["section"][:, k] for k, c in enumerate(scol)}
    snap["state"] = {c: snap["state"][:, k] for k, c in enumerate(tcol)}
    snap["names"], snap["step"] = names, step
    order = np.argsort(snap["id"], kind="stable")
    snap["order"], snap["sorted_id"] = order, snap["id"][order]
    return snap


def index_of(snap, ids):
    """Rows of sphere IDs in the snapshot (-1 where absent)."""
    ids = np.asarray(ids)
    pos = np.clip(np.searchsorted(snap["sorted_id"], ids), 0, len(snap["sorted_id"]) - 1)
    found = snap["sorted_id"][pos] == ids
    return np.where(found, snap["order"][pos], -1)


def material_index(snap, name):
    if name not in snap["names"]:
        sys.exit(f"geocell_tear: no material '{name}' in the snapshot's scenario (has {', '.join(snap['names'])})")
    return snap["names"].index(name)


def read_breaks(path, step_from, step_to):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if step_from <= int(r["step"]) < step_to]
    rows.sort(key=lambda r: int(r["step"]))
    return rows


def chain_distances(points):
    """Distance from each point to the nearest earlier one (inf for the first)."""
    out = np.full(len(points), np.inf)
    for k in range(1, len(points)):
        out[k] = np.min(np.linalg.norm(points[:k] - points[k], axis=1))
    return out


def clearance(points, centres, radii, chunk=32):
    """Distance from each point to the nearest sphere surface (negative inside a sphere)."""
    out = np.empty(len(points))
    for s in range(0, len(points), chunk):
        p = points[s:s + chunk]
        d = np.linalg.norm(centres[None, :, :] - p[:, None, :], axis=2) - radii[None, :]
        out[s:s + chunk] = d.min(axis=1)
    return out


def tensile_parts(section, state):
    """Axial and bending parts of the tensile criterion, as fractions of sigma_c."""
    r = section["radius"]
    area, inertia = np.pi * r * r, 0.25 * np.pi * r ** 4
    mb = np.sqrt(state["mb_x"] ** 2 + state["mb_y"] ** 2 + state["mb_z"] ** 2)
    return state["fn"] / area / section["sigma_c"], section["beta"] * mb * r / inertia / section["sigma_c"]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("snapshot")
    ap.add_argument("breaks")
    ap.add_argument("step_from", type=int)
    ap.add_argument("step_to", type=int)
    ap.add_argument("--material", default="geocell_wall")
    ap.add_argument("--stones", default="ballast")
    ap.add_argument("--link", type=float, default=5.0, help="mm")
    ap.add_argument("--top", type=int, default=5)
    args = ap.parse_args(argv)

    snap = read_snapshot(args.snapshot)
    wall, stone = material_index(snap, args.material), material_index(snap, args.stones)
    mat = snap["material"]
    ia, ib = index_of(snap, snap["a"]), index_of(snap, snap["b"])
    known = (ia >= 0) & (ib >= 0)
    in_wall = known & (mat[np.maximum(ia, 0)] == wall) & (mat[np.maximum(ib, 0)] == wall)
    intact = in_wall & (snap["broken"] == 0)
    u, _, _ = utilisation(snap["section"], snap["state"])
    axial, bending = tensile_parts(snap["section"], snap["state"])
    x = snap["position"]
    mid = lambda k: 0.5 * (x[ia[k]] + x[ib[k]])

    rows = read_breaks(args.breaks, args.step_from, args.step_to)
    pair_key = {(min(a, b), max(a, b)): k for k, (a, b) in enumerate(zip(snap["a"], snap["b"]))}
    picked = []
    for r in rows:
        a, b = int(r["id_a"]), int(r["id_b"])
        k = pair_key.get((min(a, b), max(a, b)))
        if k is not None and in_wall[k]:
            picked.append((r, k))
    if not picked:
        sys.exit(f"geocell_tear: no '{args.material}' breaks in steps [{args.step_from}, {args.step_to}) "
                 f"among the snapshot's bonds")
    sites = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r, _ in picked])
    ks = np.array([k for _, k in picked])
    mm = lambda v: "(" + ", ".join(f"{c * 1e3:.0f}" for c in v) + ")"

    print(f"{len(picked)} '{args.material}' breaks in steps {args.step_from}-{args.step_to}; snapshot step "
          f"{snap['step']} ({intact.sum()} intact bonds of that material)")
    modes = {m: sum(1 for r, _ in picked if r["mode"] == m) for m in sorted({r["mode"] for r, _ in picked})}
    print("modes: " + ", ".join(f"{n} {m}" for m, n in modes.items()))
    link = chain_distances(sites)[1:] * 1e3
    print(f"chain: {np.mean(link <= args.link) * 100:.0f} % of the breaks within {args.link:g} mm of an earlier one "
          f"(median {np.median(link) if len(link) else 0:.1f} mm); from {mm(sites[0])} mm at step "
          f"{picked[0][0]['step']} to {mm(sites[-1])} mm at step {picked[-1][0]['step']}")

    w = np.where(intact)[0]
    print(f"most loaded intact bonds at step {snap['step']} (u; axial + bending of the tensile criterion):")
    for k in w[np.argsort(u[w])[::-1][:args.top]]:
        print(f"  u {u[k]:.3f} ({axial[k]:+.3f} + {bending[k]:.3f}) at {mm(mid(k))} mm")
    print("the first breaks, their u at the snapshot:")
    for (r, k) in picked[:3]:
        print(f"  step {r['step']}: u {u[k]:.3f} ({axial[k]:+.3f} + {bending[k]:.3f}) at {mm(mid(k))} mm")
    later = ks[snap["broken"][ks] == 0]
    print(f"the broken bonds intact at the snapshot: median u {np.median(u[later]):.3f}; all intact: "
          f"{np.median(u[w]):.3f}")

    stones = mat == stone
    rng = np.random.default_rng(0)
    wall_spheres = np.where(mat == wall)[0]
    sample = x[rng.choice(wall_spheres, min(2000, len(wall_spheres)), replace=False)]
    for name, pts in (("break sites", sites), (f"'{args.material}' spheres", sample)):
        c = clearance(pts, x[stones], snap["radius"][stones]) * 1e3
        print(f"clearance to the nearest '{args.stones}' surface, {name}: median {np.median(c):.1f} mm, "
              f"inside a stone {np.mean(c < 0) * 100:.0f} %")


if __name__ == "__main__":
    main()
