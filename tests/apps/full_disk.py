#!/usr/bin/env python3
"""mgcd-pack on a full disk (ctest label "soak"; docs/reliability.md).

Two ways to run out of space, each on the same small scenario:
  fsize  RLIMIT_FSIZE (`ulimit -f`): no file may grow past a limit that the checkpoint and the
         frames fit in but the growing history.csv outgrows mid-run (always available);
  tmpfs  a 1 MiB tmpfs as the output folder, filled by the frames (only where this user may
         mount one, e.g. root in a container with CAP_SYS_ADMIN; reported as skipped else).
Each must end with exit code 2 and one clear line "mgcd-pack: error: ..." naming the file that
could not be written; the last checkpoint must be intact (resuming it into a folder with space
ends with the uninterrupted run's state_hash); series.pvd valid XML listing complete frames;
no temporary file left behind.

  full_disk.py MGCD_PACK [--keep DIR]
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import soak_kill_resume as soak  # noqa: E402  (the checks of the series and the checkpoint)

SCENARIO = """seed = 5
[[species]]
radius = 0.05
count = 400
[run]
growing_steps = 5000
total_steps = 15000
[measure]
below_top = 0.1
[output]
frame_interval = 500
checkpoint_interval = 1000
progress_interval = 0
history_interval = 10
"""


def fail(msg):
    soak.fail(msg, "full_disk")


def check_stopped(name, r, run, ref_summary, pack, scenario, work):
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    if r.returncode != 2:
        fail(f"{name}: exit {r.returncode} (signal {-r.returncode} if negative), expected 2; "
             f"stderr: {r.stderr}")
    errors = [l for l in lines if l.startswith("mgcd-pack: error: ")]
    if len(errors) != 1 or ("failed" not in errors[0] and "space" not in errors[0]):
        fail(f"{name}: expected one line 'mgcd-pack: error: ... failed ...', got: {lines}")
    ck = os.path.join(run, "checkpoint.bin")
    step = soak.checkpoint_step(ck)
    if step is None:
        fail(f"{name}: no checkpoint was left (the limit hit before the first one)")
    soak.pvd_entries(run)
    left = soak.temp_files(run)
    if left:
        fail(f"{name}: temporary files left behind: {left}")
    out = os.path.join(work, name + "-resumed")
    r2 = subprocess.run([pack, scenario, "--resume", ck, "--out", out, "--quiet", "--threads", "2"],
                        capture_output=True, text=True)
    if r2.returncode != 0:
        fail(f"{name}: resuming the last checkpoint (step {step}): exit {r2.returncode}: {r2.stderr}")
    s = json.load(open(os.path.join(out, "summary.json")))
    if s["state_hash"] != ref_summary["state_hash"]:
        fail(f"{name}: resumed from step {step}: state_hash {s['state_hash']}, "
             f"uninterrupted {ref_summary['state_hash']}")
    return f"{name}: stopped with '{errors[0]}', checkpoint of step {step} intact " \
           f"(resumed to the uninterrupted state_hash)"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pack")
    ap.add_argument("--keep")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="mgcd-fulldisk-")
    os.makedirs(work, exist_ok=True)
    mounted = None
    try:
        scenario = os.path.join(work, "disk.toml")
        with open(scenario, "w") as f:
            f.write(SCENARIO)
        ref = os.path.join(work, "ref")
        r = subprocess.run([a.pack, scenario, "--out", ref, "--quiet", "--threads", "2"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"reference run: exit {r.returncode}: {r.stderr}")
        ref_summary = json.load(open(os.path.join(ref, "summary.json")))
        sizes = {n: os.path.getsize(os.path.join(ref, n)) for n in ("checkpoint.bin", "history.csv")}
        frame = max(os.path.getsize(os.path.join(ref, "frames", f))
                    for f in os.listdir(os.path.join(ref, "frames")))
        # The checkpoints (their pair lists vary a little) and the frames fit; history.csv
        # outgrows the limit late in the run, after several checkpoints.
        limit = int(1.2 * max(sizes["checkpoint.bin"], frame))
        if not sizes["history.csv"] > 1.1 * limit:
            fail(f"history.csv ({sizes['history.csv']} bytes) would not outgrow {limit}")
        run = os.path.join(work, "fsize")

        def cap():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        r = subprocess.run([a.pack, scenario, "--out", run, "--quiet", "--threads", "2"],
                           capture_output=True, text=True, preexec_fn=cap)
        report = [check_stopped("fsize", r, run, ref_summary, a.pack, scenario, work)]

        mnt = os.path.join(work, "tmpfs")
        os.makedirs(mnt)
        m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", mnt],
                           capture_output=True, text=True)
        if m.returncode == 0:
            mounted = mnt
            run = os.path.join(mnt, "run")
            r = subprocess.run([a.pack, scenario, "--out", run, "--quiet", "--threads", "2"],
                               capture_output=True, text=True)
            report.append(check_stopped("tmpfs", r, run, ref_summary, a.pack, scenario, work))
        else:
            report.append(f"tmpfs: skipped (cannot mount here: {m.stderr.strip()})")
        print("full_disk: " + "; ".join(report))
    finally:
        if mounted:
            subprocess.run(["umount", mounted])
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
