"""mgcd-sweep status: for each point, how far its run got and what is missing from its folder,
with the command that completes it. Reads only what the run folder holds (summary.json, the
checkpoint's header, history.csv, series.pvd and its frames); changes nothing."""

from __future__ import annotations

import fcntl
import re
import struct
import time
import tomllib
from pathlib import Path

# A point whose history.csv changed this recently, in a folder an mgcd-sweep holds, is taken to
# be the one running (a row is written every output.history_interval steps).
RECENT_SECONDS = 900.0

_MAGIC = b"MGCDCKPT"


def checkpoint_step(path: Path) -> int | None:
    """The step of a checkpoint (its header: magic, u32 version, u32 byte order, u64 payload
    bytes, u64 scenario hash, u64 step), or None when it is absent or not a checkpoint."""
    try:
        with open(path, "rb") as f:
            head = f.read(40)
    except OSError:
        return None
    if len(head) < 40 or head[:8] != _MAGIC:
        return None
    order = struct.unpack_from("<I", head, 12)[0]
    endian = "<" if order == 0x01020304 else ">"
    return struct.unpack_from(endian + "Q", head, 32)[0]


def history_last_step(path: Path) -> int | None:
    try:
        lines = [ln for ln in path.read_text().splitlines()[1:] if ln.strip()]
    except (OSError, UnicodeDecodeError):
        return None
    try:
        return int(lines[-1].split(",", 1)[0]) if lines else None
    except ValueError:
        return None


def missing_frames(run_dir: Path) -> tuple[int, list[str]]:
    """The frames series.pvd lists, and those of them that are not on disk."""
    try:
        text = (run_dir / "series.pvd").read_text()
    except (OSError, UnicodeDecodeError):
        return 0, []
    files = re.findall(r'file="([^"]+)"', text)
    return len(files), [f for f in files if not (run_dir / f).is_file()]


def folder_locked(folder: Path) -> bool:
    """Whether another mgcd-sweep holds the sweep folder's lock (is running its points)."""
    try:
        with open(folder / ".mgcd-sweep.lock", "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            fcntl.flock(lock, fcntl.LOCK_UN)
        return False
    except FileNotFoundError:
        return False
    except OSError:
        return True


def running(run_dir: Path, locked: bool) -> bool:
    try:
        age = time.time() - (run_dir / "history.csv").stat().st_mtime
    except OSError:
        return False
    return locked and age < RECENT_SECONDS


def stops_by_rule(scen_file: Path) -> bool:
    """Whether the point's scenario ends its run by a settling or creep rule (so that the
    step limit is a cap, not the protocol)."""
    try:
        run = tomllib.loads(scen_file.read_text()).get("run", {})
    except (OSError, tomllib.TOMLDecodeError):
        return False
    return any(float(run.get(k, 0) or 0) > 0
               for k in ("creep_phi_change", "settled_ke_per_particle"))


def report(name: str, state: str, run_dir: Path, scen_file: Path, total_steps: int,
           summary: dict | None, run_cmd: str, locked: bool = False) -> list[str]:
    """What a user needs to know about one point, one line each (empty when nothing is
    missing)."""
    out = []
    if state in ("resumable", "restart", "running") and running(run_dir, locked):
        ck = checkpoint_step(run_dir / "checkpoint.bin")
        at = history_last_step(run_dir / "history.csv")
        return [f"running: step {at} of at most {total_steps}"
                + (f", last checkpoint at step {ck}" if ck is not None else ", no checkpoint yet")]
    if state == "landed":
        return [f"done elsewhere: its row comes from the sweep's landed results (its run folder "
                f"{run_dir} is gone, its scenario is the same); `{run_cmd} --redo {name}` runs "
                f"it again"]
    if not scen_file.is_file():
        out.append(f"its scenario file {scen_file} is missing (`run` writes it again)")
    if state == "pending":
        if scen_file.is_file():
            out.append(f"its run folder {run_dir} is missing or empty (not started yet, or "
                       f"deleted): `{run_cmd} --only {name}` runs it from step 0 "
                       f"(up to {total_steps} steps)")
        else:
            out.append(f"not started: `{run_cmd} --only {name}` runs it (up to {total_steps} "
                       f"steps)")
        return out
    ck = checkpoint_step(run_dir / "checkpoint.bin")
    hist = history_last_step(run_dir / "history.csv")
    if state == "resumable":
        lost = f"; the {hist - ck} steps after it are run again" if hist and hist > ck else ""
        out.append(f"interrupted: checkpoint at step {ck} of {total_steps}{lost}; "
                   f"`{run_cmd} --only {name}` resumes it")
    elif state == "restart":
        out.append(f"no checkpoint in {run_dir} (killed before its first, or deleted): "
                   f"`{run_cmd} --only {name}` starts it over")
    elif state == "failed":
        why = (summary or {}).get("end_message", "see its log")
        out.append(f"blew up: {why}; `{run_cmd} --only {name} --retry-failed` runs it again "
                   f"from the start")
    if state == "done" and (summary or {}).get("end") == "step limit":
        ran = (summary or {}).get("steps")
        if isinstance(ran, int) and ran < total_steps:
            out.append(f"ran to its step limit, step {ran}; the sweep file now asks for "
                       f"total_steps = {total_steps}: `{run_cmd} --only {name}` continues it "
                       f"from its checkpoint")
        elif stops_by_rule(scen_file):
            out.append(f"ended at its step limit ({ran} steps) before its stopping rule held "
                       f"(still creeping, or not settled): raise its run.total_steps in the "
                       f"sweep file and `{run_cmd} --only {name}` continues it")
    if state == "done":
        for f, why in (("history.csv", f"its settling evidence); `{run_cmd} --redo {name}` runs "
                                       f"it again"),
                       ("checkpoint.bin", "the result stands; the run can no longer be extended "
                                          "without it)")):
            if not (run_dir / f).is_file():
                out.append(f"{run_dir / f} is missing ({why}")
        listed, gone = missing_frames(run_dir)
        if not (run_dir / "series.pvd").is_file():
            out.append(f"{run_dir / 'series.pvd'} is missing (no ParaView series); "
                       f"`{run_cmd} --redo {name}` writes it again")
        elif gone:
            out.append(f"{len(gone)} of the {listed} frames series.pvd lists are gone "
                       f"(first: {gone[0]}); `{run_cmd} --redo {name}` writes them again")
    return out


def print_table(rows: list[dict]) -> None:
    print(f"{'point':<24} {'state':<10} {'phi':>8} {'end':<11} {'steps':>8} {'wall s':>8}")
    for r in rows:
        phi = f"{r['phi']:.4f}" if r.get("phi") is not None else "-"
        wall = f"{r['wall_seconds']:.0f}" if r.get("wall_seconds") is not None else "-"
        print(f"{r['point']:<24} {r['state']:<10} {phi:>8} {str(r.get('end') or '-'):<11} "
              f"{str(r.get('steps') or '-'):>8} {wall:>8}")


def mark_running(sweep: dict, rows: list[dict]) -> None:
    """The state "running" for the point an mgcd-sweep is running now (for the table)."""
    locked = folder_locked(sweep["folder"])
    for p, r in zip(sweep["points"], rows):
        if r["state"] in ("resumable", "restart") and running(sweep["folder"] / p["name"], locked):
            r["state"] = "running"
            r["steps"] = history_last_step(sweep["folder"] / p["name"] / "history.csv")
            r["phi"] = r["end"] = r["wall_seconds"] = None  # an earlier process's, if any


def print_missing(sweep: dict, rows: list[dict], totals: list[int],
                  summaries: list[dict | None]) -> None:
    """Under the table: what each point's folder lacks and the command that completes it."""
    run_cmd = f"mgcd-sweep run {sweep['file']}"
    locked = folder_locked(sweep["folder"])
    if locked:
        print(f"[sweep] an mgcd-sweep is running the points in '{sweep['folder']}' now")
    for p, r, total, summary in zip(sweep["points"], rows, totals, summaries):
        run_dir = sweep["folder"] / p["name"]
        for line in report(p["name"], r["state"], run_dir, sweep["folder"] / f"{p['name']}.toml",
                           total, summary, run_cmd, locked):
            print(f"[sweep] {p['name']}: {line}")
