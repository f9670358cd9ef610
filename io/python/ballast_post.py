"""Post-processing of ballast runs: merged HDF5 snapshots (``ballast merge RUN_DIR``) and the
time-series CSV, as numpy arrays.

    import ballast_post as bp
    snap = bp.load_snapshot("out/run/merged/step_000012000.h5")
    series = bp.load_timeseries("out/run/timeseries.csv")
    speed = np.linalg.norm(snap.spheres["velocity"], axis=1)

Needs h5py and numpy (Debian: python3-h5py python3-numpy); plotting helpers need matplotlib.
"""

from __future__ import annotations

import dataclasses
import pathlib
import re
import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np

__all__ = ["Snapshot", "load_snapshot", "merged_snapshots", "load_timeseries", "check_xdmf"]


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def _group(h5: h5py.Group) -> dict[str, np.ndarray]:
    return {name: item[()] for name, item in h5.items() if isinstance(item, h5py.Dataset)}


@dataclasses.dataclass
class Snapshot:
    """One merged snapshot: attributes and each group's datasets as numpy arrays."""

    path: pathlib.Path
    attrs: dict
    spheres: dict[str, np.ndarray]   # sorted by global ID: id, position (n, 3), velocity, radius, ...
    bonds: dict[str, np.ndarray]     # sorted by (a, b): a, b, vertices (n, 2), broken, section, state
    breaks: dict[str, np.ndarray]    # sorted by (step, a, b): time, step, position, mode (1 tension, 2 shear)
    walls: dict[str, np.ndarray]     # name, displacement, velocity, force, drive_kind, drive
    scenario_text: str

    @property
    def step(self) -> int:
        return int(self.attrs["step"])

    @property
    def time(self) -> float:
        return float(self.attrs["time"])

    def sphere_index(self, ids) -> np.ndarray:
        """Row of each global sphere ID in the sphere arrays (IDs are sorted)."""
        ids = np.asarray(ids)
        rows = np.searchsorted(self.spheres["id"], ids)
        if np.any(rows >= len(self.spheres["id"])) or np.any(self.spheres["id"][np.minimum(rows, len(self.spheres["id"]) - 1)] != ids):
            raise KeyError("sphere ID not in the snapshot")
        return rows


def load_snapshot(path) -> Snapshot:
    """Reads a merged snapshot file written by ``ballast merge``."""
    path = pathlib.Path(path)
    with h5py.File(path, "r") as f:
        attrs = {k: (_text(v) if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
        if attrs.get("format") != "ballast-merged":
            raise ValueError(f"{path}: not a merged ballast snapshot (format {attrs.get('format')!r})")
        walls = _group(f["walls"])
        for key in ("name", "drive_kind", "drive_columns"):
            walls[key] = np.array([_text(s) for s in walls[key]])
        text = f["scenario/text"][()]
        return Snapshot(path, attrs, _group(f["spheres"]), _group(f["bonds"]), _group(f["breaks"]), walls,
                        _text(text[0]) if len(text) else "")


def merged_snapshots(run_dir) -> list[pathlib.Path]:
    """The merged snapshot files of a run, in step order."""
    return sorted(pathlib.Path(run_dir, "merged").glob("step_*.h5"))


def load_timeseries(path) -> dict[str, np.ndarray]:
    """Reads timeseries.csv into one array per column (``stage`` as strings, the rest floats)."""
    path = pathlib.Path(path)
    with path.open() as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    if not rows:
        raise ValueError(f"{path}: no rows")
    columns = {}
    for k, name in enumerate(header):
        values = [r[k] for r in rows]
        columns[name] = np.array(values) if name == "stage" else np.array(values, dtype=float)
    return columns


def check_xdmf(xmf) -> list[str]:
    """Checks that every DataItem of an XDMF file names an existing dataset of its HDF5 file with
    the stated dimensions, and that topology sizes agree; returns the problems found (empty = valid)."""
    xmf = pathlib.Path(xmf)
    problems = []
    root = ElementTree.parse(xmf).getroot()
    for item in root.iter("DataItem"):
        file_name, _, dataset = item.text.strip().partition(":")
        dims = tuple(int(d) for d in item.get("Dimensions").split())
        h5_path = xmf.parent / file_name
        if not h5_path.exists():
            problems.append(f"{xmf}: {file_name} does not exist")
            continue
        with h5py.File(h5_path, "r") as f:
            if dataset not in f:
                problems.append(f"{xmf}: {dataset} is not in {file_name}")
            elif f[dataset].shape != dims:
                problems.append(f"{xmf}: {dataset} has shape {f[dataset].shape}, XDMF says {dims}")
    for grid in root.iter("Grid"):
        topo = grid.find("Topology")
        item = topo.find("DataItem")
        if item is not None and int(topo.get("NumberOfElements")) != int(item.get("Dimensions").split()[0]):
            problems.append(f"{xmf}: grid {grid.get('Name')} topology size disagrees with its data")
    return problems


def step_of(path) -> int:
    """Step number from a snapshot file or directory name (step_000012000...)."""
    match = re.search(r"step_(\d+)", str(path))
    if not match:
        raise ValueError(f"{path}: no step number in the name")
    return int(match.group(1))
