#!/usr/bin/python3
"""mgcd-sweep end to end: runs tiny sweeps of mgcd-pack in a scratch folder.

    test_mgcd_sweep.py SWEEP_SCRIPT MGCD_PACK [unittest args]

Checks: a sweep runs every point and collects results.csv and its plot; a second run redoes
nothing; an interrupted sweep resumes its point from the checkpoint and ends in the bitwise state
of an uninterrupted run; a changed point is refused without overwriting; a point whose folder
is gone counts as done from the landed results of the same scenario; bad sweep files name the
problem; the time-step plot (sweep_dt.py) pairs a bed's runs across CSVs.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

SWEEP = ""
PACK = ""

TINY = """seed = 3
[[species]]
radius = 0.05
count = 300
[run]
growing_steps = 4000
total_steps = 6000
[measure]
below_top = 0.1
[output]
frame_interval = 0
checkpoint_interval = 2000
progress_interval = 0
"""


def have_matplotlib() -> bool:
    try:
        import matplotlib  # noqa: F401
        return True
    except ImportError:
        return False


class SweepTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="mgcd-sweep-test-")
        self.dir = Path(self.tmp.name)
        (self.dir / "base.toml").write_text(TINY)

    def tearDown(self):
        self.tmp.cleanup()

    def write_sweep(self, points: str, extra: str = "", name: str = "s.toml") -> Path:
        p = self.dir / name
        p.write_text(f'base = "base.toml"\nfolder = "out"\n{extra}\n{points}')
        return p

    def sweep(self, *args, check_rc=None) -> subprocess.CompletedProcess:
        r = subprocess.run([sys.executable, SWEEP, *args], cwd=self.dir, capture_output=True,
                           text=True, timeout=300)
        if check_rc is not None:
            self.assertEqual(r.returncode, check_rc, r.stdout + r.stderr)
        return r

    def results(self) -> list[dict]:
        with open(self.dir / "out" / "results.csv") as f:
            return list(csv.DictReader(f))

    def test_runs_collects_and_skips_what_is_done(self):
        s = self.write_sweep(
            '[[points]]\nname = "mu0"\nset = { "material.mu_pp" = 0.0 }\n'
            '[[points]]\nname = "mu0.5"\nset = { "material.mu_pp" = 0.5, seed = 4 }\n',
            extra='plot = "mu"')
        self.sweep("run", str(s), "-j", "2", "--threads", "1", "--pack", PACK, check_rc=0)
        rows = self.results()
        self.assertEqual([r["point"] for r in rows], ["mu0", "mu0.5"])
        for r in rows:
            self.assertEqual(r["state"], "done")
            self.assertGreater(float(r["phi"]), 0.1)
            self.assertLess(float(r["phi"]), 0.75)
            self.assertEqual(int(r["steps"]), 6000)
        self.assertEqual(float(rows[1]["mu_pp"]), 0.5)
        # The point's scenario file is the base with the overrides.
        text = (self.dir / "out" / "mu0.5.toml").read_text()
        self.assertIn("mu_pp = 0.5", text)
        self.assertIn("seed = 4", text)
        summary = json.loads((self.dir / "out" / "mu0.5" / "summary.json").read_text())
        self.assertEqual(summary["particles"], 300)
        if have_matplotlib():
            self.assertGreater((self.dir / "out" / "mu.png").stat().st_size, 1000)
        # Nothing is run twice.
        mtime = (self.dir / "out" / "mu0" / "summary.json").stat().st_mtime_ns
        r = self.sweep("run", str(s), "--pack", PACK, check_rc=0)
        self.assertIn("mu0: done, skipped", r.stdout)
        self.assertEqual((self.dir / "out" / "mu0" / "summary.json").stat().st_mtime_ns, mtime)

    def test_interrupted_sweep_resumes_to_the_uninterrupted_state(self):
        long_run = TINY.replace("total_steps = 6000", "total_steps = 200000").replace(
            "checkpoint_interval = 2000", "checkpoint_interval = 1000")
        (self.dir / "base.toml").write_text(long_run)
        s = self.write_sweep('[[points]]\nname = "a"\nset = { seed = 7 }\n')
        proc = subprocess.Popen([sys.executable, SWEEP, "run", str(s), "--threads", "1",
                                 "--pack", PACK], cwd=self.dir, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        ck = self.dir / "out" / "a" / "checkpoint.bin"
        deadline = time.monotonic() + 120
        while not ck.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertTrue(ck.exists(), "no checkpoint appeared")
        # A second runner on the same folder is refused while the first runs.
        second = self.sweep("run", str(s), "--pack", PACK, check_rc=2)
        self.assertIn("another mgcd-sweep is running the points in 'out'", second.stderr)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 1, out)
        self.assertIn("run the same command again to resume", out)
        status = self.sweep("status", str(s), check_rc=0).stdout
        self.assertRegex(status, r"a\s+resumable")
        r = self.sweep("run", str(s), "--threads", "2", "--pack", PACK, check_rc=0)
        self.assertIn("a: resuming", r.stdout)
        resumed = json.loads((self.dir / "out" / "a" / "summary.json").read_text())
        self.assertIsNotNone(resumed["resumed_from_step"])
        # The reference: the same point's scenario run straight through.
        ref = subprocess.run([PACK, str(self.dir / "out" / "a.toml"), "--out",
                              str(self.dir / "ref"), "--quiet", "--threads", "1"],
                             capture_output=True, text=True)
        self.assertEqual(ref.returncode, 0, ref.stderr)
        reference = json.loads((self.dir / "ref" / "summary.json").read_text())
        self.assertEqual(resumed["state_hash"], reference["state_hash"])
        self.assertEqual(resumed["packing_density"], reference["packing_density"])
        self.assertEqual((self.dir / "out" / "a" / "history.csv").read_text(),
                         (self.dir / "ref" / "history.csv").read_text())

    def test_a_changed_point_is_refused_and_nothing_is_overwritten(self):
        s = self.write_sweep('[[points]]\nname = "a"\nset = { seed = 1 }\n')
        self.sweep("run", str(s), "--pack", PACK, check_rc=0)
        before = (self.dir / "out" / "a" / "summary.json").read_bytes()
        s = self.write_sweep('[[points]]\nname = "a"\nset = { seed = 2 }\n')
        r = self.sweep("run", str(s), "--pack", PACK, check_rc=2)
        self.assertIn("point 'a': its scenario changed", r.stderr)
        self.assertIn("--redo a", r.stderr)
        self.assertEqual((self.dir / "out" / "a" / "summary.json").read_bytes(), before)
        self.assertIn("seed = 1", (self.dir / "out" / "a.toml").read_text())
        # --redo runs it again with the new scenario.
        self.sweep("run", str(s), "--pack", PACK, "--redo", "a", check_rc=0)
        self.assertIn("seed = 2", (self.dir / "out" / "a.toml").read_text())

    def test_a_point_whose_run_end_keys_changed_is_extended(self):
        s = self.write_sweep('[[points]]\nname = "a"\nset = { seed = 5 }\n'
                             '[[points]]\nname = "b"\nset = { seed = 6 }\n')
        self.sweep("run", str(s), "--pack", PACK, "--only", "a", check_rc=0)
        self.assertFalse((self.dir / "out" / "b").exists(), "--only a ran b")
        s = self.write_sweep('[[points]]\nname = "a"\n'
                             'set = { seed = 5, "run.total_steps" = 7000 }\n'
                             '[[points]]\nname = "b"\nset = { seed = 6 }\n')
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertIn("a: ran to its step limit, step 6000; the sweep file now asks for "
                      "total_steps = 7000", out)
        r = self.sweep("run", str(s), "--pack", PACK, "--only", "a", check_rc=0)
        self.assertIn("a: done, but its run-end keys changed: continuing it", r.stdout)
        self.assertIn("a: resuming", r.stdout)
        extended = json.loads((self.dir / "out" / "a" / "summary.json").read_text())
        self.assertEqual(extended["steps"], 7000)
        self.assertEqual(extended["resumed_from_step"], 6000)
        ref = subprocess.run([PACK, str(self.dir / "out" / "a.toml"), "--out",
                              str(self.dir / "ref"), "--quiet", "--threads", "1"],
                             capture_output=True, text=True)
        self.assertEqual(ref.returncode, 0, ref.stderr)
        reference = json.loads((self.dir / "ref" / "summary.json").read_text())
        self.assertEqual(extended["state_hash"], reference["state_hash"])
        r = self.sweep("run", str(s), "--pack", PACK, "--only", "nope", check_rc=2)
        self.assertIn("--only: no point named nope", r.stderr)

    def test_a_point_whose_folder_is_gone_counts_as_done_from_the_landed_results(self):
        points = '[[points]]\nname = "a"\nset = { seed = 5 }\n'
        s = self.write_sweep(points, extra='results = "landed/s.csv"')
        self.sweep("run", str(s), "--pack", PACK, check_rc=0)
        landed = self.dir / "landed" / "s.csv"
        with open(landed) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([(r["point"], r["state"]) for r in rows], [("a", "done")])
        phi, sha = rows[0]["phi"], rows[0]["scenario_sha"]
        self.assertEqual(len(sha), 16)
        # The run folder is gone (another machine, a purged scratch disk).
        run = self.dir / "out" / "a"
        for f in sorted(run.rglob("*"), reverse=True):
            f.unlink() if f.is_file() else f.rmdir()
        run.rmdir()
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertRegex(out, r"a\s+landed")
        self.assertIn("a: done elsewhere", out)
        r = self.sweep("run", str(s), "--pack", PACK, check_rc=0)
        self.assertIn("a: landed in", r.stdout)
        self.assertFalse(run.exists() and any(run.iterdir()), "a landed point was run again")
        self.assertEqual([(x["point"], x["state"], x["phi"]) for x in self.results()],
                         [("a", "landed", phi)])
        with open(landed) as f:
            self.assertEqual([(x["state"], x["phi"]) for x in csv.DictReader(f)],
                             [("done", phi)])
        # A row made from another scenario is not taken: the point is pending.
        s = self.write_sweep(points.replace("seed = 5", "seed = 6"),
                             extra='results = "landed/s.csv"')
        self.assertRegex(self.sweep("status", str(s), check_rc=0).stdout, r"a\s+pending")
        # --redo runs a landed point again.
        s = self.write_sweep(points, extra='results = "landed/s.csv"')
        r = self.sweep("run", str(s), "--pack", PACK, "--redo", "a", check_rc=0)
        self.assertIn("a: starting", r.stdout)
        self.assertEqual([(x["state"], x["phi"]) for x in self.results()], [("done", phi)])
        bad = self.write_sweep(points, extra='results = 3', name="bad.toml")
        self.assertIn("'results' must be a file name ending in .csv",
                      self.sweep("status", str(bad), check_rc=2).stderr)

    def test_status_says_when_a_bed_hit_its_step_limit_before_its_stopping_rule(self):
        s = self.write_sweep('[[points]]\nname = "c"\n'
                             'set = { "run.creep_phi_change" = 1e-12, "run.creep_window" = 0.2, '
                             '"run.creep_ke_per_particle" = 1e-30 }\n')
        self.sweep("run", str(s), "--pack", PACK, check_rc=0)
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertIn("c: ended at its step limit (6000 steps) before its stopping rule held", out)
        self.assertIn("raise its run.total_steps", out)

    def test_status_says_what_a_folder_lacks_and_what_to_run(self):
        (self.dir / "base.toml").write_text(TINY.replace("frame_interval = 0",
                                                         "frame_interval = 2000"))
        s = self.write_sweep('[[points]]\nname = "a"\n[[points]]\nname = "b"\n')
        self.sweep("run", str(s), "--pack", PACK, "--only", "a", check_rc=0)
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertNotIn("a: ", out.split("\n", 3)[-1])  # nothing missing for a
        self.assertIn("b: its run folder out/b is missing or empty", out)
        run = self.dir / "out" / "a"
        (run / "history.csv").unlink()
        frames = sorted((run / "frames").glob("frame_*.vtu"))
        frames[1].unlink()
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertIn("history.csv is missing", out)
        self.assertIn(f"1 of the {len(frames)} frames series.pvd lists are gone", out)
        self.assertIn("--redo a", out)
        for f in run.iterdir():
            if f.is_file():
                f.unlink()
        for f in (run / "frames").iterdir():
            f.unlink()
        (run / "frames").rmdir()
        run.rmdir()
        out = self.sweep("status", str(s), check_rc=0).stdout
        self.assertIn("a: its run folder", out)
        self.assertIn("is missing or empty", out)
        self.assertIn("--only a", out)

    def test_the_finite_size_fit_extrapolates_a_line_in_one_over_l(self):
        sys.path.insert(0, str(Path(SWEEP).resolve().parent))
        import sweep_plots
        # phi = 0.83 - 0.5 / L exactly, at L = 10, 12.6, 15.9 big diameters (N_b = 100, 200,
        # 400 at a fixed composition: L grows as N_b^(1/3)).
        rows = [{"point": f"nb{n}", "state": "done", "n_big": n,
                 "side_in_big_diameters": 10.0 * (n / 100) ** (1 / 3),
                 "phi": 0.83 - 0.5 / (10.0 * (n / 100) ** (1 / 3))} for n in (100, 200, 400)]
        fit = sweep_plots.finite_size_fit(rows)
        self.assertAlmostEqual(fit["phi_inf"], 0.83, places=12)
        self.assertAlmostEqual(fit["a"], -0.5, places=10)
        self.assertAlmostEqual(fit["phi_inf_se"], 0.0, places=10)
        self.assertAlmostEqual(fit["L_paper"], 10.0 * 20 ** (1 / 3), places=10)
        self.assertAlmostEqual(fit["phi_at_paper_N_big"], 0.83 - 0.5 / fit["L_paper"], places=10)
        # Noise gives an uncertainty that grows away from the points.
        rows[1]["phi"] += 0.003
        fit = sweep_plots.finite_size_fit(rows)
        self.assertGreater(fit["phi_inf_se"], fit["phi_at_paper_N_big_se"])
        self.assertGreater(fit["phi_at_paper_N_big_se"], 0.0)
        self.assertIsNone(sweep_plots.finite_size_fit(rows[:1]))
        if have_matplotlib():
            png = sweep_plots.plot("finite_size", self.dir, rows)
            self.assertGreater(png.stat().st_size, 1000)
            self.assertTrue((self.dir / "finite_size_fit.json").is_file())

    def test_the_time_step_check_pairs_the_same_bed_across_result_files(self):
        sys.path.insert(0, str(Path(SWEEP).resolve().parent))
        import sweep_dt
        cols = ["point", "state", "dt", "phi", "phi_bulk"] + list(sweep_dt.BED_KEYS)

        def row(point, dt, phi, n_big=200, seed=1, state="done"):
            return {"point": point, "state": state, "dt": dt, "phi": phi, "phi_bulk": 0.83,
                    "n_big": n_big, "r_big": 0.05, "n_small": 300 * n_big, "r_small": 0.005,
                    "seed": seed, "mu_pp": 0.0, "below_top": 0.14}

        def write(name, rows, columns=cols):
            p = self.dir / name
            with open(p, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
                w.writeheader()
                w.writerows(rows)
            return p

        a = write("a.csv", [row("nb200", 1e-5, 0.815), row("nb400", 1e-5, 0.823, n_big=400),
                            row("nb200-seed2", 1e-5, 0.814, seed=2)])
        b = write("b.csv", [row("nb200", 5e-6, 0.808), row("again", 5e-6, 0.9),
                            row("nb400", 5e-6, "", n_big=400, state="pending"),
                            row("nb200-seed2", 5e-6, 0.813, seed=2, state="landed")])
        groups = sweep_dt.beds(sweep_dt.read_rows([a, b]))
        # nb400 has one finished step only; a second row at a bed's dt does not replace the first.
        self.assertEqual(sorted(len(v) for v in groups.values()), [2, 2])
        phis = {int(k[4]): [(float(r["dt"]), float(r["phi"])) for r in v]
                for k, v in groups.items()}
        self.assertEqual(phis[1], [(1e-5, 0.815), (5e-6, 0.808)])
        self.assertEqual(phis[2], [(1e-5, 0.814), (5e-6, 0.813)])
        bad = write("bad.csv", [row("x", 1e-5, 0.8)], columns=cols[:-1])
        with self.assertRaisesRegex(sweep_dt.DtError, "bad.csv' line 2: no column below_top"):
            sweep_dt.read_rows([bad])
        self.assertEqual(sweep_dt.main([str(self.dir / "dt.png"), str(a)]), 1)  # one step each
        if have_matplotlib():
            self.assertEqual(sweep_dt.main([str(self.dir / "dt.png"), str(a), str(b)]), 0)
            self.assertGreater((self.dir / "dt.png").stat().st_size, 1000)

    def test_the_bulk_density_leaves_out_the_floor_and_plane_layers(self):
        sys.path.insert(0, str(Path(SWEEP).resolve().parent))
        import sweep_evidence
        # Bins of 0.05 m: a loose floor bin, a bulk of 0.83, a loose region under the plane (0.6).
        phi = [0.70, 0.80, 0.83, 0.83, 0.83, 0.83, 0.78, 0.70]
        summary = {"profile": {"dz": 0.05, "z_lo": [0.05 * k for k in range(8)], "phi": phi},
                   "packing_density": {"plane": 0.4}}
        # R_max = 0.025: the bins in [0.05, 0.35] -> 0.80, 0.83 x 4, 0.78.
        self.assertAlmostEqual(sweep_evidence.bulk_density(summary, 0.025),
                               (0.80 + 4 * 0.83 + 0.78) / 6, places=12)
        # R_max = 0.05: [0.1, 0.3] -> the four bulk bins only.
        self.assertAlmostEqual(sweep_evidence.bulk_density(summary, 0.05), 0.83, places=12)
        self.assertIsNone(sweep_evidence.bulk_density(summary, 0.2))  # no bin clear of both
        self.assertIsNone(sweep_evidence.bulk_density(None, 0.05))

    def test_a_point_mgcd_pack_refuses_is_reported_with_its_message(self):
        s = self.write_sweep('[[points]]\nname = "ok"\n'
                             '[[points]]\nname = "typo"\nset = { "run.totl_steps" = 5 }\n')
        r = self.sweep("run", str(s), "--pack", PACK, check_rc=1)
        self.assertIn("typo: mgcd-pack exit 2", r.stdout)
        self.assertIn("totl_steps", r.stdout)
        self.assertRegex(r.stdout, r"ok\s+done")

    def test_bad_sweep_files_name_the_problem(self):
        cases = [
            ('[[points]]\nname = "a"\n', 'bogus = 1', "unknown key 'bogus'"),
            ("", "", "no [[points]]"),
            ('[[points]]\nname = "a"\n[[points]]\nname = "a"\n', "", "two points are named 'a'"),
            ('[[points]]\nname = "a"\nset = { "species.5.count" = 3 }\n', "",
             "'5' is not an index of that list (it has 1 entries)"),
            ('[[points]]\nname = "a"\n', 'plot = "pie"', "plot = 'pie' is not one of"),
        ]
        for points, extra, says in cases:
            with self.subTest(says=says):
                s = self.write_sweep(points, extra)
                r = self.sweep("status", str(s), check_rc=2)
                self.assertIn("mgcd-sweep: error: ", r.stderr)
                self.assertIn(says, r.stderr)
        s = self.dir / "nobase.toml"
        s.write_text('base = "missing.toml"\n[[points]]\nname = "a"\n')
        r = self.sweep("status", str(s), check_rc=2)
        self.assertIn("missing.toml' not found", r.stderr)
        self.assertFalse((self.dir / "out").exists())


if __name__ == "__main__":
    SWEEP, PACK = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    unittest.main(argv=[sys.argv[0], *sys.argv[3:]])
