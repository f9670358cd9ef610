"""The chamber folder's analysis scripts against inputs whose answer is known.

    python3 tests/scenarios/chamber/test_chamber_scripts.py
"""

import contextlib
import csv
import io
import math
import pathlib
import sys
import tempfile
import unittest

import numpy as np

CHAMBER = pathlib.Path(__file__).resolve().parents[3] / "scenarios" / "chamber"
sys.path.insert(0, str(CHAMBER))
import chamber_summary  # noqa: E402
import cycle_envelope  # noqa: E402
import geocell_tear  # noqa: E402
import wall_contacts  # noqa: E402


def waveform(s):
    """80 kPa mean, 70 kPa first harmonic and a 10 kPa second harmonic: not a pure sine."""
    return 80.0 + 70.0 * np.sin(2 * math.pi * s) + 10.0 * np.cos(4 * math.pi * s)


class CycleEnvelopeTest(unittest.TestCase):
    def test_fitted_peaks_leave_out_the_drift(self):
        s = (np.arange(400) + 0.5) / 400
        lo, hi, rms = cycle_envelope.fit_peaks(s, waveform(s) + 30.0 * (s - 0.5))
        dense = waveform(np.linspace(0.0, 1.0, 100001))
        self.assertAlmostEqual(hi, dense.max(), delta=0.05)
        self.assertAlmostEqual(lo, dense.min(), delta=0.05)
        self.assertLess(rms, 1e-9)

    @staticmethod
    def write_run(run, rows_per_cycle, cycles=3, period=0.02, area=0.05):
        """A cyclic run's timeseries.csv and measure.csv: the waveform, and 1 mm of settlement a cycle."""
        with open(run / "timeseries.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["step", "time", "stage", "sleeper_fz", "sleeper_dz", "sleeper_vz", "sleeper_stress"])
            for k in range(1, cycles * rows_per_cycle + 1):
                t = k * period / rows_per_cycle
                kpa = float(waveform(np.array([t / period]))[0])
                # The sleeper steps 1 mm down at each cycle's load minimum (phase n - 1/4).
                down = math.floor(k / rows_per_cycle + 0.25 + 1e-9)
                w.writerow([k, t, "cyclic", kpa * 1e3 * area, -1e-3 * down, 0.1, -kpa * 1e3])
        with open(run / "measure.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["step", "displacement", "cycle"])
            for n in range(1, cycles + 1):
                w.writerow([n * rows_per_cycle, 1e-3 * n, n])

    @staticmethod
    def envelope_lines(args):
        out = io.StringIO()
        argv = sys.argv
        sys.argv = ["cycle_envelope.py"] + args
        try:
            with contextlib.redirect_stdout(out):
                cycle_envelope.main()
        finally:
            sys.argv = argv
        return out.getvalue().splitlines()

    def test_a_run_directory_gives_each_cycles_peaks_and_settlement(self):
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            self.write_run(run, rows_per_cycle=100)
            dense = waveform(np.linspace(0.0, 1.0, 100001))
            # With the measure's settlement, then (a run under way) from the sleeper's travel.
            for extra in ([], ["--frequency", "50"]):
                if extra:
                    (run / "measure.csv").unlink()
                lines = self.envelope_lines([str(run), "--cycles", "2"] + extra)
                second = next(l for l in lines if l.split() and l.split()[0] == "2").split()
                self.assertAlmostEqual(float(second[1]), dense.min(), delta=0.2)
                self.assertAlmostEqual(float(second[3]), dense.max(), delta=0.2)
                self.assertAlmostEqual(float(second[-1]), 2.0)  # settlement, mm
                self.assertIn("3 cycles, period 0.02 s", lines[0])

    def test_the_settlement_plot_is_written(self):
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            self.write_run(run, rows_per_cycle=100)
            self.envelope_lines([str(run), "--plot", str(run / "settlement.png")])
            self.assertEqual((run / "settlement.png").read_bytes()[:8], b"\x89PNG\r\n\x1a\n")

    def test_a_sparsely_sampled_run_keeps_its_settlement_and_leaves_the_fit_blank(self):
        # 10 rows a cycle (output.timeseries_every = 133 at 1,333 steps a cycle) are too few for
        # the eight coefficients of the fit; the settlement and the raw range still come out.
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            self.write_run(run, rows_per_cycle=10)
            lines = self.envelope_lines([str(run), "--cycles", "2"])
            second = next(l for l in lines if l.split() and l.split()[0] == "2").split()
            self.assertEqual(second[1], "nan")
            self.assertAlmostEqual(float(second[-1]), 2.0)
            self.assertLess(float(second[4]), 30.0)   # raw 2 % of the samples, near the trough
            self.assertIn("no fitted peaks", lines[-1])


    def test_a_run_in_pieces_reads_as_the_whole_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = pathlib.Path(tmp)
            period, rows_per_cycle, cycles, area = 0.02, 100, 3, 0.05
            header = ["step", "time", "stage", "sleeper_fz", "sleeper_dz", "sleeper_vz", "sleeper_stress"]

            def row(k):
                t = k * period / rows_per_cycle
                kpa = float(waveform(np.array([t / period]))[0])
                down = math.floor(k / rows_per_cycle + 0.25 + 1e-9)
                return [k, t, "cyclic", kpa * 1e3 * area, -1e-3 * down, 0.1, -kpa * 1e3]

            def write_pieces(pieces):
                for name, rows in pieces.items():
                    (tmp / name).mkdir()
                    with open(tmp / name / "timeseries.csv", "w", newline="") as f:
                        w = csv.writer(f)
                        w.writerow(header)
                        w.writerows(rows)

            # The whole run, and the same run stopped at row 130 and restarted: the restart writes
            # its first row again, and the first piece has a preparation stage before the cycles.
            write_pieces({"whole": [row(k) for k in range(1, cycles * rows_per_cycle + 1)],
                          "a": [[0, 0.0, "prep", 0, 0, 0, 0]] + [row(k) for k in range(1, 131)],
                          "b": [row(k) for k in range(130, cycles * rows_per_cycle + 1)]})

            def table(dirs, extra):
                return self.envelope_lines([str(tmp / d) for d in dirs] + ["--cycles", "1,2,3"] + extra)[1:]

            whole = table(["whole"], ["--frequency", "50"])
            self.assertEqual(table(["a", "b"], ["--frequency", "50"]), whole)
            # A piece that ran on past the checkpoint its continuation started from (here to row
            # 160, continued from row 130 on another trajectory, with 20 % more force): from row
            # 130 on the continuation counts, so cycle 2 is fitted to its rows 130-160.
            def other(k):
                r = row(k)
                r[3] *= 1.2
                r[6] *= 1.2
                return r
            write_pieces({"a2": [[0, 0.0, "prep", 0, 0, 0, 0]] + [row(k) for k in range(1, 161)],
                          "b2": [other(k) for k in range(130, cycles * rows_per_cycle + 1)],
                          "whole2": [row(k) for k in range(1, 130)] + [other(k) for k in range(130, cycles * rows_per_cycle + 1)]})
            joined = table(["a2", "b2"], ["--frequency", "50"])
            self.assertEqual(joined, table(["whole2"], ["--frequency", "50"]))
            self.assertNotEqual(joined, whole)
            self.assertAlmostEqual(float(whole[3].split()[-1]), 3.0)  # N = 3: 3 mm
            with self.assertRaises(SystemExit) as stop:
                table(["a", "b"], [])
            self.assertIn("needs --frequency", str(stop.exception))


class BreaksByThirdTest(unittest.TestCase):
    def test_only_ballast_breaks_of_the_loading_count(self):
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            (run / "bodies.csv").write_text("body,template\n1,t1\n2,t2\n")
            breaks = [(0.5, 0.25, 1), (0.5, 0.15, 2), (0.5, 0.05, 1), (0.5, 0.04, 2),
                      (0.5, 0.25, 9),  # a geocell body: not ballast
                      (0.1, 0.25, 1)]  # before the loading started
            (run / "breaks.csv").write_text("time,z,body\n" + "".join(f"{t},{z},{b}\n" for t, z, b in breaks))
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                chamber_summary.breaks_by_third(str(run), 0.3, 0.2)
            self.assertIn("300 mm deep", out.getvalue())
            self.assertIn("1 / 1 / 2 (of 4)", out.getvalue())


def write_sheet_snapshot(path, wall_fn):
    """One rank file: a row of ten 1 mm wall spheres along x, bonded in a chain (bond k joins
    spheres k and k + 1, tension wall_fn[k] in N), and two 10 mm stones, one 3 mm off the row's
    sphere 2 and one far away."""
    import h5py
    n = 10
    pos = [[2e-3 * k, 0.0, 0.1] for k in range(n)] + [[4e-3, 0.0, 0.1 + 1e-3 + 3e-3 + 10e-3], [1.0, 1.0, 1.0]]
    with h5py.File(path, "w") as f:
        f.attrs["step"] = 1000
        f["spheres/id"] = np.arange(1, n + 3)
        f["spheres/position"] = np.array(pos)
        f["spheres/radius"] = np.array([1e-3] * n + [10e-3, 10e-3])
        f["spheres/material"] = np.array([1] * n + [0, 0], dtype=np.int32)
        f["bonds/a"] = np.arange(1, n)
        f["bonds/b"] = np.arange(2, n + 1)
        f["bonds/broken"] = np.zeros(n - 1, dtype=np.uint8)
        scol = ["radius", "kn", "ks", "sigma_c", "cohesion", "tan_phi", "beta", "overlap0", "contact_kn"]
        tcol = ["fn", "fs_x", "fs_y", "fs_z", "mt", "mb_x", "mb_y", "mb_z", "un", "up"]
        section = np.zeros((n - 1, len(scol)))
        section[:, 0], section[:, 3], section[:, 4], section[:, 6] = 1e-3, 8.7e6, 3.98e7, 1.0
        state = np.zeros((n - 1, len(tcol)))
        state[:, 0] = wall_fn
        f["bonds/section"], f["bonds/state"] = section, state
        f["bonds/section_columns"] = np.array([c.encode() for c in scol])
        f["bonds/state_columns"] = np.array([c.encode() for c in tcol])
        f["scenario/text"] = np.array([b"name: sheet\nmaterials:\n  - {name: ballast, density: 2500}\n"
                                       b"  - {name: geocell_wall, density: 950}   # HDPE\nwalls: []\n"])


class GeocellTearTest(unittest.TestCase):
    def test_material_names_follow_the_list_order(self):
        text = "materials:\n  - {name: ballast, density: 2500}\n  # a note\n  - {name: geocell_wall}\ncontacts:\n  - {name: x}\n"
        self.assertEqual(geocell_tear.material_names(text), ["ballast", "geocell_wall"])

    def test_chain_and_clearance(self):
        pts = np.array([[0.0, 0, 0], [0.002, 0, 0], [0.010, 0, 0], [0.003, 0, 0]])
        d = geocell_tear.chain_distances(pts)
        self.assertTrue(np.isinf(d[0]))
        np.testing.assert_allclose(d[1:], [0.002, 0.008, 0.001])
        c = geocell_tear.clearance(np.array([[0.0, 0, 0], [0.5, 0, 0]]), np.array([[0.1, 0, 0], [0.0, 0.02, 0]]),
                                   np.array([0.05, 0.03]))
        np.testing.assert_allclose(c, [-0.01, 0.35])

    def test_a_crack_from_the_hot_bond(self):
        # Bond 4 carries 0.9 sigma_c in tension, the rest 0.1; the breaks run from it along the row.
        area = math.pi * 1e-6
        fn = np.full(9, 0.1 * 8.7e6 * area)
        fn[4] = 0.9 * 8.7e6 * area
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            (run / "snap").mkdir()
            write_sheet_snapshot(run / "snap" / "rank_0000.h5", fn)
            with open(run / "breaks.csv", "w") as f:
                f.write("time,step,x,y,z,mode,sigma,tau,bond_radius,id_a,id_b,body,body_load\n")
                for step, a in ((2000, 5), (2010, 6), (2020, 4), (2030, 7)):
                    x = 2e-3 * (a - 1) + 1e-3
                    f.write(f"0,{step},{x},0,0.1,tension,8.7e6,0,0.001,{a},{a + 1},0,0\n")
                f.write("0,9000,0,0,0.1,tension,8.7e6,0,0.001,1,2,0,0\n")  # after the window
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                geocell_tear.main([str(run / "snap"), str(run / "breaks.csv"), "1000", "5000"])
            text = out.getvalue()
            self.assertIn("4 'geocell_wall' breaks", text)
            self.assertIn("100 % of the breaks within 5 mm", text)
            self.assertIn("u 0.900 (+0.900 + 0.000) at (9, 0, 100) mm", text.splitlines()[4])
            self.assertIn("step 2000: u 0.900", text)
            self.assertIn("step 2010: u 0.100", text)
            # Break sites lie 3 mm from the near stone's surface at best; the median site is further.
            self.assertIn("inside a stone 0 %", text)


class WallContactsTest(unittest.TestCase):
    def test_the_cell_list_finds_the_pairs_brute_force_finds(self):
        rng = np.random.default_rng(3)
        xa, xb = rng.uniform(0, 0.1, (300, 3)), rng.uniform(0, 0.1, (200, 3))
        i, j, d = wall_contacts.pairs_within(xa, xb, 0.012)
        dist = np.linalg.norm(xa[:, None, :] - xb[None, :, :], axis=2)
        self.assertEqual(sorted(zip(i.tolist(), j.tolist())), sorted(zip(*np.nonzero(dist < 0.012))))
        np.testing.assert_allclose(d, dist[i, j])

    def test_overlaps_and_forces_of_a_stone_on_the_wall_and_between_stones(self):
        # A 1 mm wall sphere with a 10 mm stone sphere 0.5 mm into it; stones of bodies 2 and 3
        # overlapping by 0.1 mm; a mate of body 3 deep inside its neighbour (not a contact).
        import h5py
        pos = [[0, 0, 0.1], [0.0105, 0, 0.1], [0.1, 0, 0.1], [0.1199, 0, 0.1], [0.1199, 0.015, 0.1]]
        with tempfile.TemporaryDirectory() as run:
            run = pathlib.Path(run)
            with h5py.File(run / "rank_0000.h5", "w") as f:
                f.attrs["step"] = 500
                f["spheres/position"] = np.array(pos)
                f["spheres/radius"] = np.array([1e-3] + [10e-3] * 4)
                f["spheres/material"] = np.array([1, 0, 0, 0, 0], dtype=np.int32)
                f["spheres/body"] = np.array([0, 1, 2, 3, 3])
                f["scenario/text"] = np.array([b"materials:\n  - {name: ballast}\n  - {name: geocell_wall}\n"])
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                wall_contacts.main([str(run)])
            text = out.getvalue()
        self.assertIn("stone-wall contacts: 1, 1 stone spheres on 1 wall spheres", text)
        self.assertIn("overlap 50 / 90 / 99 / 100 %: 0.50 / 0.50 / 0.50 / 0.50 mm = 0.50 / 0.50", text)
        self.assertIn("deeper than the wall sphere's radius: 0.0 %", text)
        # k = pi (1 mm)^2 1.5e6 Pa / 11 mm = 428.4 N/m, times 0.5 mm.
        self.assertIn("force per contact 50 / 90 / 99 / 100 %: 0.214 /", text)
        # k = pi (10 mm)^2 1.2e9 Pa / 20 mm = 1.885e7 N/m, times 0.1 mm; the mates do not count.
        self.assertIn("stone-stone contacts (different bodies): 1, force 50 / 90 / 99 / 100 %: 1.88e+03", text)


if __name__ == "__main__":
    unittest.main()
