#!/usr/bin/env python3
"""mgcd-pack under mpirun (ctest label "mpi"; README "On a cluster", docs/distributed.md).

Against one-process runs of the same scenarios:
  equal      mpirun -np 2 and -np 3 (auto grid, and 1x2x1 on 2 ranks) end with the one-process
             summary.json (state_hash, packing density, contacts, profile) and history.csv
             (also where the creep rule ends the run, at its one-process step);
             series.pvd lists one .pvtu per frame naming every rank's piece, and the last
             frame read back with VTK's parallel reader holds the one-process frame's particles
             and arrays
  signal     SIGTERM to one rank of 2: every rank stops at the same step, the checkpoint is
             written, exit 143, "end": "interrupted"; the checkpoint resumes in its folder on 3
             ranks and, copied, on one process, both to the uninterrupted state_hash (and the
             resumed folder's history.csv is the uninterrupted one)
  interrupt  SIGINT to mpirun (which sends the ranks SIGTERM): the same clean stop
  kill       SIGKILL of one rank of 2: the job ends with an error, not a hang, and the last
             checkpoint is intact (it resumes on one process to the uninterrupted state_hash)
  errors     a bad scenario, a bad --decomposition, and an I/O error on rank 1 alone: exit 2
             on every rank with one "mgcd-pack: error: ..." line (rank 0's), not a hang; a
             blow-up stops every rank at the one-process step with its message (exit 3)

  test_mgcd_pack_mpi.py MGCD_PACK MPIEXEC [--keep DIR]
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

# 300 spheres of 5 cm and 200 of 2.5 cm: grown over 4000 steps, settling to 6000.
EQUAL = """seed = 3
[[species]]
radius = 0.05
count = 300
[[species]]
radius = 0.025
count = 200
[run]
growing_steps = 4000
total_steps = 6000
[measure]
below_top = 0.1
[output]
frame_interval = 1000
checkpoint_interval = 2000
progress_interval = 0
history_interval = 500
"""
# The creep rule (loose: it ends the run soon after the growing stage), judged by rank 0 on its
# history rows and obeyed by every rank.
CREEP = EQUAL.replace("total_steps = 6000", "total_steps = 30000\nsettle_min_steps = 500\n"
                      "creep_phi_change = 0.05\ncreep_window = 0.25")
# A bad state: 600 spheres grown too fast blow up (an overlap runaway at step 1600).
BLOW_UP = EQUAL.replace("count = 200", "count = 300").replace("growing_steps = 4000",
                                                              "growing_steps = 2000")
# Long enough to be stopped mid-run: 400 spheres, 20,000 steps, a checkpoint every 500.
LONG = """seed = 5
[[species]]
radius = 0.05
count = 400
[run]
growing_steps = 5000
total_steps = 20000
[measure]
below_top = 0.1
[output]
frame_interval = 2000
checkpoint_interval = 500
progress_interval = 0
history_interval = 1000
"""
# The same, 400,000 steps: a run that is still going when mpirun forwards a Ctrl-C (on an idle
# machine LONG's 20,000 steps can end between the first checkpoint and the forwarded signal).
UNENDING = LONG.replace("total_steps = 20000", "total_steps = 400000")
FIGURES = ["state_hash", "scenario_hash", "particles", "steps", "packing_density", "profile",
           "contacts", "wall_contacts", "max_overlap", "max_overlap_ratio", "neighbor_builds",
           "end", "exit_code"]
# The kinetic energies are sums of the same per-particle terms grouped differently (one process:
# per leaf of slots; ranks: per particle, docs/distributed.md "Determinism"): equal to 1e-12.
ENERGIES = ["kinetic_energy", "kinetic_energy_translational", "kinetic_energy_rotational"]
TIMEOUT = 300
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAILED: {what}", file=sys.stderr)
    return ok


class Runner:
    def __init__(self, pack, mpiexec, work):
        self.pack, self.mpiexec, self.work = pack, mpiexec, work
        self.env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                        OMPI_MCA_rmaps_base_oversubscribe="1")
        self.env.pop("MGCD_THREADS", None)

    def args(self, ranks, scenario, out, *extra):
        cmd = [self.pack, os.path.join(self.work, scenario), "--out", os.path.join(self.work, out),
               "--threads", "1", "--quiet", *extra]
        if ranks == 0:
            return cmd
        return [self.mpiexec, "-np", str(ranks), "--oversubscribe", *cmd]

    def run(self, ranks, scenario, out, *extra):
        return subprocess.run(self.args(ranks, scenario, out, *extra), env=self.env,
                              capture_output=True, text=True, timeout=TIMEOUT)

    def start(self, ranks, scenario, out, *extra):
        return subprocess.Popen(self.args(ranks, scenario, out, *extra), env=self.env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def path(self, *parts):
        return os.path.join(self.work, *parts)


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)


def read(path):
    with open(path) as f:
        return f.read()


def complete(path):
    """A VTK XML file (binary appended data) that ends with its closing tag."""
    if not os.path.exists(path):
        return False
    with open(path, "rb") as f:
        return f.read().rstrip().endswith(b"</VTKFile>")


def error_lines(stderr):
    return [l for l in stderr.splitlines() if l.startswith("mgcd-pack: error: ")]


def expect_ok(r, what):
    return check(r.returncode == 0, f"{what}: exit {r.returncode}: {r.stderr[-2000:]}")


def expect_figures(got, ref, what):
    for k in FIGURES:
        check(got.get(k) == ref.get(k), f"{what}: summary {k} = {got.get(k)!r}, one process {ref.get(k)!r}")
    for k in ENERGIES:
        a, b = got.get(k), ref.get(k)
        check(isinstance(a, float) and isinstance(b, float) and abs(a - b) <= 1e-12 * abs(b),
              f"{what}: summary {k} = {a!r}, one process {b!r}")


def rank_pids(mpirun_pid):
    """{rank: pid} of mpirun's children (OpenMPI starts the local ranks itself)."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            if ppid != mpirun_pid:
                continue
            with open(f"/proc/{d}/environ", "rb") as f:
                env = dict(e.split(b"=", 1) for e in f.read().split(b"\0") if b"=" in e)
            if b"OMPI_COMM_WORLD_RANK" in env:
                out[int(env[b"OMPI_COMM_WORLD_RANK"])] = int(d)
        except (OSError, ValueError, IndexError):
            continue
    return out


def wait_for(pred, what, proc, limit=120.0):
    t0 = time.time()
    while time.time() - t0 < limit:
        if pred():
            return True
        if proc.poll() is not None:
            check(False, f"{what}: the run ended (exit {proc.returncode}) first: {proc.stderr.read()[-2000:]}")
            return False
        time.sleep(0.02)
    check(False, f"{what}: not seen within {limit} s")
    return False


def checkpoint_written(folder):
    return lambda: os.path.exists(os.path.join(folder, "checkpoint.bin"))


def finish(proc, what, limit=TIMEOUT):
    try:
        _, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        check(False, f"{what}: mpirun did not end within {limit} s (a hang)")
        return None, ""
    return proc.returncode, err


def check_series(folder, ranks, particles, what, ref_frame=None):
    """series.pvd lists only complete frames; each .pvtu names one piece per rank (a count in
    `ranks`: a resumed run's older frames have the earlier run's), all present;
    the last frame read with VTK's parallel reader has every particle once (and, with ref_frame,
    the one-process frame's points and arrays)."""
    root = ET.parse(os.path.join(folder, "series.pvd")).getroot()
    files = [d.get("file") for d in root.iter("DataSet")]
    if not check(files, f"{what}: series.pvd lists no frame"):
        return
    for f in files:
        full = os.path.join(folder, f)
        if f.endswith(".vtu"):
            check(complete(full), f"{what}: {f} is incomplete")
            continue
        if not check(f.endswith(".pvtu"), f"{what}: {f} is neither .vtu nor .pvtu"):
            continue
        pieces = [p.get("Source") for p in ET.parse(full).getroot().iter("Piece")]
        check(len(pieces) in ranks, f"{what}: {f} names {len(pieces)} pieces, not {sorted(ranks)}")
        for p in pieces:
            piece = os.path.join(os.path.dirname(full), p)
            check(complete(piece), f"{what}: piece {p} of {f} missing or incomplete")
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        print(f"{what}: no VTK Python module: the frames were checked by parsing only")
        return
    last = os.path.join(folder, files[-1])
    reader = vtk.vtkXMLPUnstructuredGridReader() if last.endswith(".pvtu") else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(last)
    reader.Update()
    g = reader.GetOutput()
    ids = vtk_to_numpy(g.GetPointData().GetArray("id"))
    check(g.GetNumberOfPoints() == particles and len(set(ids.tolist())) == particles,
          f"{what}: the last frame has {g.GetNumberOfPoints()} points, {len(set(ids.tolist()))} ids, for {particles} particles")
    if ref_frame is None:
        return
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(ref_frame)
    r.Update()
    w = r.GetOutput()
    a, b = ids.argsort(), vtk_to_numpy(w.GetPointData().GetArray("id")).argsort()
    check((vtk_to_numpy(g.GetPoints().GetData())[a] == vtk_to_numpy(w.GetPoints().GetData())[b]).all(),
          f"{what}: the last frame's points differ from one process's")
    for name in ["id", "radius", "type", "velocity", "omega", "force", "coordination"]:
        x, y = g.GetPointData().GetArray(name), w.GetPointData().GetArray(name)
        check(x is not None and (vtk_to_numpy(x)[a] == vtk_to_numpy(y)[b]).all(),
              f"{what}: the last frame's {name} differs from one process's")


def test_equal(t):
    r = t.run(0, "equal.toml", "equal_1")
    if not expect_ok(r, "one process"):
        return
    ref = summary(t.path("equal_1"))
    ref_history = read(t.path("equal_1", "history.csv"))
    ref_frame = t.path("equal_1", "frames", "frame_000006.vtu")
    for ranks, extra in [(2, []), (3, []), (2, ["--decomposition", "1x2x1"])]:
        what = f"{ranks} ranks {' '.join(extra) or 'auto'}"
        out = f"equal_{ranks}{'_'.join(extra).replace('-', '')}"
        r = t.run(ranks, "equal.toml", out, *extra)
        if not expect_ok(r, what):
            continue
        got = summary(t.path(out))
        expect_figures(got, ref, what)
        check(got["ranks"] == ranks, f"{what}: summary ranks = {got['ranks']}")
        d = got["decomposition"] or {}
        grid = d.get("grid", [])
        check(len(grid) == 3 and grid[0] * grid[1] * grid[2] == ranks, f"{what}: grid {grid}")
        if extra:
            check(grid == [1, 2, 1], f"{what}: grid {grid}, asked 1x2x1")
        check(0 < d.get("ghost_fraction", 0) < 5 and d.get("ghost_bytes_per_step", 0) > 0,
              f"{what}: ghost fraction {d.get('ghost_fraction')}, bytes {d.get('ghost_bytes_per_step')}")
        cuts = d.get("cuts", [])
        check(len(cuts) == 3 and all(len(c) == g + 1 and c[0] == 0 and c == sorted(c)
                                     for c, g in zip(cuts, grid)),
              f"{what}: cuts {cuts} for grid {grid}")
        check(isinstance(d.get("balances"), int), f"{what}: balances {d.get('balances')}")
        waits = d.get("wait_seconds", {})
        check(sorted(waits) == ["builds", "figures", "ghost_update", "rebuild_test"] and
              all(len(v) == ranks and all(x >= 0 for x in v) for v in waits.values()) and
              sum(waits["builds"]) > 0,
              f"{what}: wait_seconds {waits}")
        check(read(t.path(out, "history.csv")) == ref_history, f"{what}: history.csv differs")
        check(got["frames"] == ref["frames"], f"{what}: {got['frames']} frames, one process {ref['frames']}")
        check_series(t.path(out), {ranks}, ref["particles"], what, ref_frame)


def test_creep(t):
    r = t.run(0, "creep.toml", "creep_1")
    if not expect_ok(r, "creep rule, one process"):
        return
    ref = summary(t.path("creep_1"))
    if not check(ref["end"] == "settled" and ref["steps"] < 30000, f"creep rule: one process ended {ref['end']} at {ref['steps']}"):
        return
    r = t.run(2, "creep.toml", "creep_2")
    if expect_ok(r, "creep rule, 2 ranks"):
        got = summary(t.path("creep_2"))
        expect_figures(got, ref, "creep rule, 2 ranks")
        check(got["end_message"] == ref["end_message"], f"creep rule, 2 ranks: {got['end_message']}")
        check(read(t.path("creep_2", "history.csv")) == read(t.path("creep_1", "history.csv")),
              "creep rule, 2 ranks: history.csv differs")


def test_signal(t, ref):
    p = t.start(2, "long.toml", "sig")
    if wait_for(checkpoint_written(t.path("sig")), "signal: the first checkpoint", p):
        pids = rank_pids(p.pid)
        if check(1 in pids, f"signal: rank 1 of mpirun not found ({pids})"):
            os.kill(pids[1], signal.SIGTERM)
    code, err = finish(p, "signal")
    if not check(code == 143, f"signal: mpirun exit {code}, expected 143: {err[-2000:]}"):
        return
    s = summary(t.path("sig"))
    check(s["end"] == "interrupted" and s["exit_code"] == 143 and s["checkpoint"]["step"] == s["steps"],
          f"signal: summary end {s['end']}, exit {s['exit_code']}, checkpoint {s['checkpoint']}, steps {s['steps']}")
    check(0 < s["steps"] < 20000, f"signal: stopped at step {s['steps']}")
    shutil.copytree(t.path("sig"), t.path("sig_copy"))
    ckpt = t.path("sig", "checkpoint.bin")
    r = t.run(3, "long.toml", "sig", "--resume", ckpt)
    if expect_ok(r, "signal: resumed on 3 ranks"):
        got = summary(t.path("sig"))
        expect_figures(got, ref, "resumed on 3 ranks")
        check(got["resumed_from_step"] == s["steps"], f"resumed on 3 ranks: from {got['resumed_from_step']}")
        check(read(t.path("sig", "history.csv")) == read(t.path("long_1", "history.csv")),
              "resumed on 3 ranks: history.csv differs from the uninterrupted run's")
        check_series(t.path("sig"), {2, 3}, ref["particles"], "resumed on 3 ranks")
    r = t.run(0, "long.toml", "sig_copy", "--resume", t.path("sig_copy", "checkpoint.bin"))
    if expect_ok(r, "signal: resumed on one process"):
        expect_figures(summary(t.path("sig_copy")), ref, "resumed on one process")
        check_series(t.path("sig_copy"), {2}, ref["particles"], "resumed on one process")


def test_interrupt(t):
    p = t.start(2, "unending.toml", "int")
    if wait_for(checkpoint_written(t.path("int")), "interrupt: the first checkpoint", p):
        p.send_signal(signal.SIGINT)
    code, err = finish(p, "interrupt")
    if code is None:
        return
    s = summary(t.path("int"))
    check(s["end"] == "interrupted" and s["exit_code"] == 143 and s["checkpoint"]["step"] == s["steps"],
          f"interrupt: summary end {s['end']}, exit {s['exit_code']}, checkpoint {s['checkpoint']}, steps {s['steps']}; {err[-2000:]}")


def test_kill(t, ref):
    p = t.start(2, "long.toml", "kill")
    if not wait_for(checkpoint_written(t.path("kill")), "kill: the first checkpoint", p):
        finish(p, "kill")
        return
    time.sleep(0.3)
    pids = rank_pids(p.pid)
    if check(1 in pids, f"kill: rank 1 of mpirun not found ({pids})"):
        os.kill(pids[1], signal.SIGKILL)
    code, err = finish(p, "kill", limit=120)
    check(code is not None and code != 0, f"kill: mpirun exit {code}")
    check(not os.path.exists(t.path("kill", "summary.json")) or summary(t.path("kill"))["end"] != "step limit",
          "kill: the killed run says it finished")
    r = t.run(0, "long.toml", "kill", "--resume", t.path("kill", "checkpoint.bin"))
    if expect_ok(r, "kill: the last checkpoint resumed on one process"):
        expect_figures(summary(t.path("kill")), ref, "kill: resumed")


def test_errors(t):
    with open(t.path("bad.toml"), "w") as f:
        f.write(EQUAL + "[material]\nk_m = 3\n")
    for what, r, says in [
            ("bad scenario", t.run(3, "bad.toml", "bad"), "k_m: unknown key"),
            ("bad decomposition", t.run(2, "equal.toml", "bad_grid", "--decomposition", "3x1x1"),
             "--decomposition 3x1x1 has 3 bricks for 2 ranks")]:
        lines = error_lines(r.stderr)
        check(r.returncode == 2 and len(lines) == 1 and says in lines[0],
              f"{what}: exit {r.returncode}, error lines {lines}: {r.stderr[-2000:]}")
    r1, r3 = t.run(0, "blow_up.toml", "blow_1"), t.run(3, "blow_up.toml", "blow_3")
    one, three = error_lines(r1.stderr), error_lines(r3.stderr)
    if check(r1.returncode == 3 and len(one) == 1, f"blow-up, one process: exit {r1.returncode}: {r1.stderr[-2000:]}"):
        check(r3.returncode == 3 and len(three) == 1 and three[0].replace("blow_3", "blow_1") == one[0],
              f"blow-up, 3 ranks: exit {r3.returncode}, error lines {three}, one process's {one}")
        expect_figures(summary(t.path("blow_3")), summary(t.path("blow_1")), "blow-up, 3 ranks")
    # An I/O error on rank 1 alone: a folder where its piece of frame 2 goes.
    os.makedirs(t.path("io_error", "frames", "frame_000002_r1.vtu"))
    r = t.run(2, "equal.toml", "io_error", "--force")
    lines = error_lines(r.stderr)
    check(r.returncode == 2 and len(lines) == 1 and "rank 1: " in lines[0] and "frame_000002_r1.vtu" in lines[0],
          f"I/O error on rank 1: exit {r.returncode}, error lines {lines}: {r.stderr[-2000:]}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pack")
    ap.add_argument("mpiexec")
    ap.add_argument("--keep", help="keep the run folders here")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="mgcd_pack_mpi_")
    os.makedirs(work, exist_ok=True)
    for name, text in [("equal.toml", EQUAL), ("creep.toml", CREEP), ("blow_up.toml", BLOW_UP),
                       ("long.toml", LONG), ("unending.toml", UNENDING)]:
        with open(os.path.join(work, name), "w") as f:
            f.write(text)
    t = Runner(os.path.abspath(a.pack), a.mpiexec, work)
    t0 = time.time()
    try:
        test_equal(t)
        test_creep(t)
        r = t.run(0, "long.toml", "long_1")
        if expect_ok(r, "one process, long"):
            ref = summary(t.path("long_1"))
            test_signal(t, ref)
            test_kill(t, ref)
        test_interrupt(t)
        test_errors(t)
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(f"mgcd-pack under mpirun: {len(failures)} failure(s) in {time.time() - t0:.1f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
