"""Checks a merged 2-rank run with ballast_post (run by tests/io/snapshot_pipeline.sh).

    BALLAST_RUN_DIR=out/run BALLAST_SOURCE_DIR=. python3 -m unittest tests/io/python/test_post.py
"""

import os
import pathlib
import subprocess
import sys
import unittest

import numpy as np

SOURCE = pathlib.Path(os.environ.get("BALLAST_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[3]))
sys.path.insert(0, str(SOURCE / "io" / "python"))
import ballast_post as bp  # noqa: E402

RUN = pathlib.Path(os.environ["BALLAST_RUN_DIR"])


class MergedSnapshotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.files = bp.merged_snapshots(RUN)
        cls.last = bp.load_snapshot(cls.files[-1])
        cls.series = bp.load_timeseries(RUN / "timeseries.csv")
        # The time-series row of the last snapshot's step: the run's end (the bond step and 600 more).
        rows = np.flatnonzero(cls.series["step"] == cls.last.step)
        assert len(rows) > 0, f"no time-series row at step {cls.last.step}"
        cls.row = {name: column[rows[-1]] for name, column in cls.series.items()}

    def test_every_step_merged_from_two_ranks(self):
        # Every 200 steps, and the end of the run.
        self.assertEqual([bp.step_of(f) for f in self.files], [200, 400, 600, 601])
        for f in self.files:
            snap = bp.load_snapshot(f)
            self.assertEqual(snap.attrs["ranks"], 2)
            self.assertEqual(snap.attrs["units"], "SI")
            self.assertEqual(snap.step, bp.step_of(f))
            self.assertIn("tiny_bonded", snap.scenario_text)

    def test_spheres_sorted_and_complete(self):
        ids = self.last.spheres["id"]
        self.assertTrue(np.all(np.diff(ids) > 0))
        self.assertEqual(len(ids), int(self.row["spheres"]))
        self.assertEqual(self.last.spheres["position"].shape, (len(ids), 3))
        self.assertTrue(np.all(self.last.spheres["radius"] > 0))

    def test_bonds_sorted_and_point_at_their_spheres(self):
        b = self.last.bonds
        keys = np.stack([b["a"], b["b"]], axis=1)
        order = np.lexsort((keys[:, 1], keys[:, 0]))
        self.assertTrue(np.array_equal(order, np.arange(len(order))))
        self.assertTrue(np.array_equal(self.last.spheres["id"][b["vertices"][:, 0]], b["a"]))
        self.assertTrue(np.array_equal(self.last.spheres["id"][b["vertices"][:, 1]], b["b"]))
        # Counts agree with the time series of the same run (last row = last step).
        self.assertEqual(int(b["broken"].sum()), int(self.row["bonds_broken"]))
        self.assertEqual(len(b["a"]), int(self.row["bonds_intact"] + self.row["bonds_broken"]))

    def test_break_events_sorted_and_match_the_csv_log(self):
        e = self.last.breaks
        self.assertGreater(len(e["step"]), 0, "the tiny scenario should break bonds")
        order = np.lexsort((e["b"], e["a"], e["step"]))
        self.assertTrue(np.array_equal(order, np.arange(len(order))))
        log = np.genfromtxt(RUN / "breaks.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        upto = np.atleast_1d(log["step"]) <= self.last.step
        self.assertTrue(np.array_equal(np.atleast_1d(log["id_a"])[upto], e["a"]))
        self.assertTrue(np.array_equal(np.atleast_1d(log["id_b"])[upto], e["b"]))
        self.assertTrue(np.array_equal(np.atleast_1d(log["step"])[upto], e["step"]))

    def test_walls(self):
        self.assertEqual(list(self.last.walls["name"]), ["bottom", "top"])
        self.assertEqual(list(self.last.walls["drive_kind"]), ["velocity", "velocity"])
        self.assertAlmostEqual(self.last.walls["displacement"][1, 2],
                               self.row["top_dz"], delta=1e-12)

    def test_xdmf_matches_datasets(self):
        for f in self.files:
            self.assertEqual(bp.check_xdmf(f.with_suffix(".xmf")), [])

    def test_example_plots(self):
        out = RUN / "plots"
        subprocess.run([sys.executable, str(SOURCE / "io" / "python" / "plot_run.py"), str(RUN),
                        "--output-dir", str(out)], check=True)
        for name in ("timeseries.png", "field.png"):
            png = (out / name).read_bytes()
            self.assertTrue(png.startswith(b"\x89PNG"), name)


if __name__ == "__main__":
    unittest.main()
