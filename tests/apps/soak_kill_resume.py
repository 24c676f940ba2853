#!/usr/bin/env python3
"""Kill-and-resume soak of mgcd-pack (ctest label "soak"; docs/reliability.md).

Runs a small scenario once uninterrupted (the reference), then again in another folder where it
is killed with SIGKILL K times at chosen moments and resumed from its last checkpoint each time
(in its own folder, alternating 1 and 2 threads). The moments cycle through:
  checkpoint  while a checkpoint is being written (a .checkpoint.bin.tmp.* file exists)
  frame       while a frame is being written (a .frame_*.tmp.* file in frames/)
  pvd         while the .pvd is being rewritten (a .series.pvd.tmp.* file)
  time        a random moment (0-60 ms after the run passed a new checkpoint)
Watched moments are caught by polling the folder; one that is not seen within a short time is
killed at a random moment instead (and counted as such).

After every kill: series.pvd is well-formed XML that lists only complete frame files (each ends
with </VTKFile>), none of them a temporary file; checkpoint.bin (once one was written) is a
complete checkpoint of a multiple of checkpoint_interval steps. At the end: summary.json's
state_hash, scenario_hash and packing density equal the reference's; history.csv and the
frame list (times and files) equal the reference's; no temporary file is ever listed, and
none is left at the end (a resumed run removes those its killed predecessors left).

  soak_kill_resume.py MGCD_PACK [--kills K] [--seed S] [--keep DIR]
"""
import argparse
import json
import os
import random
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

SCENARIO = """seed = 11
[[species]]
radius = 0.05
count = 300
[[species]]
radius = 0.025
count = 200
[run]
growing_steps = 8000
total_steps = 80000
[measure]
below_top = 0.1
[output]
frame_interval = 500
checkpoint_interval = 1000
progress_interval = 0
history_interval = 250
"""
CHECKPOINT_INTERVAL = 1000
TOTAL_STEPS = 80000
MOMENTS = ["checkpoint", "frame", "pvd", "time"]


def fail(msg, who="soak"):
    print(f"{who}: FAILED: {msg}", file=sys.stderr)
    sys.exit(1)


def checkpoint_step(path):
    """The step of a complete checkpoint file (header 24 bytes, then hash and step), or None."""
    # The size of the file that was opened, not of the path: while the run goes on, a newer
    # checkpoint may be renamed over the path between the read and a stat of the path.
    try:
        with open(path, "rb") as f:
            head = f.read(40)
            size = os.fstat(f.fileno()).st_size
    except FileNotFoundError:
        return None
    if len(head) < 40 or head[:8] != b"MGCDCKPT":
        fail(f"{path} is not a checkpoint (first bytes {head[:8]!r})")
    (payload,) = struct.unpack("<Q", head[16:24])
    if size != 24 + payload + 8:
        fail(f"{path} is incomplete: {size} bytes, its header announces {24 + payload + 8}")
    return struct.unpack("<Q", head[32:40])[0]


def pvd_entries(run):
    """(time, file) of series.pvd, after checking it is valid XML listing complete frames."""
    path = os.path.join(run, "series.pvd")
    if not os.path.exists(path):
        return []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        fail(f"{path} is not valid XML: {e}")
    if root.tag != "VTKFile" or root.get("type") != "Collection":
        fail(f"{path}: root is <{root.tag} type={root.get('type')}>")
    out = []
    for ds in root.iter("DataSet"):
        f = ds.get("file")
        if ".tmp" in f:
            fail(f"{path} lists a temporary file {f}")
        full = os.path.join(run, f)
        if not os.path.exists(full):
            fail(f"{path} lists {f}, which does not exist")
        with open(full, "rb") as fh:
            fh.seek(max(0, os.path.getsize(full) - 64))
            if b"</VTKFile>" not in fh.read():
                fail(f"{path} lists {f}, which is incomplete")
        out.append((float(ds.get("timestep")), f))
    return out


def temp_files(run):
    found = []
    for d in (run, os.path.join(run, "frames")):
        if os.path.isdir(d):
            found += [os.path.join(d, n) for n in os.listdir(d) if ".tmp." in n]
    return found


def watched(run, moment):
    if moment == "checkpoint":
        return any(n.startswith(".checkpoint.bin.tmp.") for n in os.listdir(run))
    if moment == "pvd":
        return any(n.startswith(".series.pvd.tmp.") for n in os.listdir(run))
    frames = os.path.join(run, "frames")
    return os.path.isdir(frames) and any(n.startswith(".frame_") for n in os.listdir(frames))


def start(pack, scenario, run, threads, resume):
    args = [pack, scenario, "--out", run, "--quiet", "--threads", str(threads)]
    args += ["--resume", os.path.join(run, "checkpoint.bin")] if resume else ["--force"]
    return subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pack")
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--keep", help="work in this folder and keep it")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = a.keep or tempfile.mkdtemp(prefix="mgcd-soak-")
    os.makedirs(work, exist_ok=True)
    try:
        scenario = os.path.join(work, "soak.toml")
        with open(scenario, "w") as f:
            f.write(SCENARIO)
        ref = os.path.join(work, "ref")
        t0 = time.monotonic()
        r = subprocess.run([a.pack, scenario, "--out", ref, "--quiet", "--threads", "2", "--force"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"reference run: exit {r.returncode}: {r.stderr}")
        ref_seconds = time.monotonic() - t0
        ref_summary = json.load(open(os.path.join(ref, "summary.json")))

        run = os.path.join(work, "run")
        hits = {m: 0 for m in MOMENTS}
        missed = 0
        kills = 0
        resumed = False
        while kills < a.kills:
            last = checkpoint_step(os.path.join(run, "checkpoint.bin")) if resumed else None
            p = start(a.pack, scenario, run, 1 + kills % 2, resumed)
            moment = MOMENTS[kills % len(MOMENTS)]
            # Let the run pass a checkpoint newer than the one it resumed from, so that every
            # attempt makes progress, then wait for the moment.
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline and p.poll() is None:
                step = checkpoint_step(os.path.join(run, "checkpoint.bin"))
                if step is not None and (last is None or step > last):
                    break
                time.sleep(0.001)
            caught = False
            if moment == "time":
                time.sleep(rng.uniform(0.0, 0.06))
                caught = True
            else:
                until = time.monotonic() + 0.25
                while time.monotonic() < until and p.poll() is None:
                    if watched(run, moment):
                        caught = True
                        break
            if p.poll() is not None:
                err = p.stderr.read().decode()
                if p.returncode != 0:
                    fail(f"attempt {kills + 1} exited {p.returncode} before the kill: {err}")
                break  # reached the end before the kill: the loop below checks it
            p.send_signal(signal.SIGKILL)
            p.wait()
            p.stderr.close()
            kills += 1
            if caught:
                hits[moment] += 1
            else:
                missed += 1
            pvd_entries(run)
            step = checkpoint_step(os.path.join(run, "checkpoint.bin"))
            if step is not None and step % CHECKPOINT_INTERVAL != 0:
                fail(f"checkpoint at step {step}, not a multiple of {CHECKPOINT_INTERVAL}")
            resumed = step is not None
        if kills < a.kills:
            fail(f"the run ended after {kills} kills (caught {hits}, missed {missed}); the "
                 f"scenario is too short for {a.kills}")

        # The last attempt runs to the end.
        p = start(a.pack, scenario, run, 2, resumed)
        _, err = p.communicate()
        if p.returncode != 0:
            fail(f"final resume: exit {p.returncode}: {err.decode()}")
        s = json.load(open(os.path.join(run, "summary.json")))
        for key in ("state_hash", "scenario_hash", "packing_density", "steps"):
            if s[key] != ref_summary[key]:
                fail(f"summary.json {key}: {s[key]} after {kills} kills, {ref_summary[key]} uninterrupted")
        got, want = pvd_entries(run), pvd_entries(ref)
        if got != want:
            fail(f"series.pvd lists {len(got)} frames, the reference {len(want)} (or other times/files)")
        if open(os.path.join(run, "history.csv")).read() != open(os.path.join(ref, "history.csv")).read():
            fail("history.csv differs from the uninterrupted run's")
        # Each resume removes what killed writers left; the last run ended normally.
        leftovers = temp_files(run)
        if leftovers:
            fail(f"temporary files left after the final run: {leftovers}")
        print(f"soak: {kills} kills survived (during a checkpoint write {hits['checkpoint']}, a frame "
              f"write {hits['frame']}, a .pvd rewrite {hits['pvd']}, at a random time "
              f"{hits['time']}; watched moments not caught, killed at once instead: {missed}); "
              f"final state_hash {s['state_hash']} equals the uninterrupted run's; "
              f"{len(got)} frames listed, all complete, as the reference's; history.csv equal; "
              f"no temporary file left; reference run {ref_seconds:.1f} s")
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
