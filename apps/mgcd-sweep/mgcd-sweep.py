#!/usr/bin/python3
"""mgcd-sweep: run a list of mgcd-pack scenarios, collect their summaries, draw the plots.

A sweep file (TOML) names a base scenario and the points to run, each a set of overrides of the
base's keys (dotted paths; `species.1.count` is the second [[species]] table's count):

    base = "../../mgcd-pack/scenarios/paper_monosize.toml"   # relative to the sweep file
    folder = "runs/sweeps/monosize"      # relative to the working directory (default: runs/sweeps/<stem>)
    plot = "mu"                          # mu | binary | finite_size | none
    results = "../results/monosize.csv"  # optional: a landed copy of results.csv (below)
    [defaults]                           # overrides for every point
    "run.settled_ke_per_particle" = 1e-4
    [[points]]
    name = "mu0-seed1"
    set = { seed = 1, "material.mu_pp" = 0.0 }

`run` writes FOLDER/NAME.toml (the exact scenario of the point) and runs mgcd-pack into
FOLDER/NAME/. It is safe to interrupt (Ctrl-C stops every running point after its checkpoint)
and to run again: a finished point (summary.json with exit code 0) is skipped, an interrupted one
resumes from its checkpoint (bitwise the state of an uninterrupted run), one killed before its
first checkpoint starts over. A point whose scenario text differs from the one it ran with is an
error (nothing is overwritten): use another folder, or --redo NAME. After running, `run` collects:
FOLDER/results.csv (one row per point) and the sweep's plot FOLDER/<plot>.png. With `results`,
the same rows go to that file too, and a point whose run folder is gone counts as done from its
row there if the row was made from the same scenario (sweep_landed.py).

Exit codes: 0 every point done; 1 some point failed or is unfinished; 2 bad sweep file or
command line, or another mgcd-sweep is running the same folder.
"""

from __future__ import annotations

import argparse
import csv
import fcntl
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

# Its modules (settling evidence, landed results, plots, status, TOML) sit beside it, installed too.
sys.path.insert(0, str(Path(__file__).resolve().parent))
import sweep_evidence  # noqa: E402
import sweep_landed  # noqa: E402
import sweep_plots  # noqa: E402
import sweep_status  # noqa: E402
import sweep_toml  # noqa: E402
from sweep_toml import toml_text  # noqa: E402


class SweepError(Exception):
    pass


# ----------------------------------------------------------------------------------------------
# The sweep file
# ----------------------------------------------------------------------------------------------


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def load_sweep(path: Path) -> dict:
    try:
        with open(path, "rb") as f:
            sw = tomllib.load(f)
    except FileNotFoundError:
        raise SweepError(f"sweep file '{path}' not found")
    except IsADirectoryError:
        raise SweepError(f"sweep file '{path}' is a directory")
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise SweepError(f"'{path}': not valid TOML: {e}")
    allowed = {"base", "folder", "plot", "defaults", "points", "settle_check", "phi_at",
               "description", "results"}
    for k in sw:
        if k not in allowed:
            raise SweepError(f"'{path}': unknown key '{k}' (known: {', '.join(sorted(allowed))})")

    def need(key, ok, what):
        if key in sw and not ok(sw[key]):
            raise SweepError(f"'{path}': '{key}' must be {what}, not {sw[key]!r}")

    need("base", lambda v: isinstance(v, str) and v != "", "a file name (a string)")
    need("folder", lambda v: isinstance(v, str) and v != "", "a folder name (a string)")
    need("results", lambda v: isinstance(v, str) and v.endswith(".csv"),
         "a file name ending in .csv (a string)")
    need("plot", lambda v: isinstance(v, str), "a string")
    need("description", lambda v: isinstance(v, str), "a string")
    need("defaults", lambda v: isinstance(v, dict), "a table of scenario keys")
    need("points", lambda v: isinstance(v, list), "an array of tables ([[points]])")
    for key in ("settle_check", "phi_at"):
        need(key, lambda v: isinstance(v, list) and all(_is_number(x) for x in v),
             "an array of numbers")
    if "base" not in sw:
        raise SweepError(f"'{path}': key 'base' (the base scenario file) is required")
    base = (path.parent / sw["base"]).resolve()
    if not base.is_file():
        raise SweepError(f"'{path}': base scenario '{base}' not found")
    plot = sw.get("plot", "none")
    if plot not in ("mu", "binary", "finite_size", "none"):
        raise SweepError(f"'{path}': plot = '{plot}' is not one of mu, binary, finite_size, none")
    points = sw.get("points", [])
    if not points:
        raise SweepError(f"'{path}': no [[points]]")
    names = set()
    for i, p in enumerate(points):
        if not isinstance(p, dict):
            raise SweepError(f"'{path}': points[{i}] must be a table ([[points]]), not {p!r}")
        name = p.get("name")
        if not isinstance(name, str) or not name or "/" in name or name.startswith("."):
            raise SweepError(f"'{path}': points[{i}] needs a name usable as a folder name")
        if name in names:
            raise SweepError(f"'{path}': two points are named '{name}'")
        names.add(name)
        for k in p:
            if k not in ("name", "set"):
                raise SweepError(f"'{path}': point '{name}': unknown key '{k}' (name, set)")
        if not isinstance(p.get("set", {}), dict):
            raise SweepError(f"'{path}': point '{name}': 'set' must be a table of scenario keys")
    folder = Path(sw.get("folder", f"runs/sweeps/{path.stem}"))
    return {
        "file": path,
        "base": base,
        "folder": folder,
        "plot": plot,
        "defaults": sw.get("defaults", {}),
        "points": points,
        "settle_check": sw.get("settle_check", [1e-2, 1e-3, 1e-4]),
        "phi_at": sw.get("phi_at", [0.5, 0.75]),
        "results": path.parent / sw["results"] if "results" in sw else None,
    }


def set_key(doc: dict, dotted: str, value, where: str) -> None:
    parts = dotted.split(".")
    node = doc
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        if isinstance(node, list):
            if not part.isdigit() or int(part) >= len(node):
                raise SweepError(f"{where}: '{dotted}': '{part}' is not an index of that list "
                                 f"(it has {len(node)} entries)")
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                node = node.setdefault(part, {})
        else:
            raise SweepError(f"{where}: '{dotted}': '{parts[i - 1]}' is a value, not a table")


def point_scenario(sweep: dict, point: dict) -> dict:
    try:
        with open(sweep["base"], "rb") as f:
            doc = tomllib.load(f)
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise SweepError(f"'{sweep['file']}': base scenario '{sweep['base']}' is not valid TOML: {e}")
    where = f"'{sweep['file']}': point '{point['name']}'"
    for k, v in sweep["defaults"].items():
        set_key(doc, k, v, f"'{sweep['file']}': [defaults]")
    for k, v in point.get("set", {}).items():
        set_key(doc, k, v, where)
    # Paths in the scenario are relative to the base's folder; the point file lives elsewhere.
    init = doc.get("initial")
    if isinstance(init, dict) and isinstance(init.get("file"), str):
        init["file"] = str((sweep["base"].parent / init["file"]).resolve())
    output = doc.setdefault("output", {})
    if not isinstance(output, dict):
        raise SweepError(f"{where}: 'output' must be a table ([output]), not {output!r}")
    output.pop("folder", None)
    return doc


def point_text(sweep: dict, point: dict, header: str) -> str:
    """The point's scenario as TOML text; an error names the sweep file and the point."""
    doc = point_scenario(sweep, point)
    try:
        return toml_text(doc, header)
    except (SweepError, sweep_toml.WriteError) as e:
        raise SweepError(f"'{sweep['file']}': point '{point['name']}': {e}")


# ----------------------------------------------------------------------------------------------
# Running
# ----------------------------------------------------------------------------------------------


def read_summary(run_dir: Path) -> dict | None:
    try:
        with open(run_dir / "summary.json") as f:
            return json.load(f)
    except (FileNotFoundError, json.JSONDecodeError):
        return None


def point_state(run_dir: Path) -> str:
    s = read_summary(run_dir)
    # (A run stopped by mgcd-pack --until exits 0 too, with end "until": it goes on.)
    if s is not None and s.get("exit_code") == 0 and s.get("end") != "until":
        return "done"
    if s is not None and s.get("exit_code") == 3:
        return "failed"
    if (run_dir / "checkpoint.bin").is_file():
        return "resumable"
    if run_dir.exists() and any(run_dir.iterdir()):
        return "restart"
    return "pending"


# The scenario keys that only decide when a run ends or what it writes (mgcd-pack leaves them
# out of the scenario hash, so a checkpoint resumes under other values): a point whose file
# differs from its run's only in these is continued -- extended, or judged by the new criterion
# -- rather than refused.
RUN_END_KEYS = {"total_steps", "settled_ke_per_particle", "settle_min_steps", "max_speed",
                "max_overlap_ratio", "creep_phi_change", "creep_window", "creep_ke_per_particle"}


def step_part(doc: dict) -> dict:
    """The scenario without its run-end, measure, output and threads keys."""
    d = {k: v for k, v in doc.items() if k not in ("output", "measure", "threads")}
    if isinstance(d.get("run"), dict):
        d["run"] = {k: v for k, v in d["run"].items() if k not in RUN_END_KEYS}
    return d


def toml_or_none(text: str) -> dict | None:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return None


def prepare(sweep: dict, redo: set[str]) -> list[tuple[dict, Path, Path, bool]]:
    """Writes each point's scenario file; the jobs with a flag: its run-end keys changed."""
    folder = sweep["folder"]
    folder.mkdir(parents=True, exist_ok=True)
    header = (f"# point of sweep '{sweep['file']}' (base '{sweep['base']}'), written by "
              f"mgcd-sweep; the run is in the folder of the same name")
    jobs = []
    for p in sweep["points"]:
        text = point_text(sweep, p, header)
        scen = folder / f"{p['name']}.toml"
        run_dir = folder / p["name"]
        if p["name"] in redo and run_dir.exists():
            shutil.rmtree(run_dir)
        old_text = scen.read_text() if scen.exists() else None
        old_doc = toml_or_none(old_text) if old_text is not None else None
        new_doc = tomllib.loads(text)
        # A file that differs only in comments (a run folder copied from another sweep) is no
        # change.
        changed = old_text is not None and old_doc != new_doc
        ran = run_dir.exists() and any(run_dir.iterdir())
        if changed and ran and (old_doc is None or step_part(old_doc) != step_part(new_doc)):
            raise SweepError(
                f"point '{p['name']}': its scenario changed since it ran ('{scen}' differs "
                f"from the sweep file's in keys that change the steps); nothing was "
                f"overwritten: use another folder, or --redo {p['name']}")
        if old_text != text:
            tmp = scen.with_suffix(".toml.tmp")
            tmp.write_text(text)
            os.replace(tmp, scen)
        jobs.append((p, scen, run_dir, changed and ran))
    return jobs


def point_cost(scen: dict) -> float:
    spheres = sum(int(sp.get("count", 0)) for sp in scen.get("species", []))
    return float(spheres) * float(scen.get("run", {}).get("total_steps", 0))


def command(pack: str, scen: Path, run_dir: Path, threads: int) -> list[str]:
    state = point_state(run_dir)
    cmd = [pack, str(scen), "--out", str(run_dir), "--threads", str(threads), "--quiet"]
    if state == "resumable" or (state == "done" and (run_dir / "checkpoint.bin").is_file()):
        cmd += ["--resume", str(run_dir / "checkpoint.bin")]
    elif state == "restart":
        cmd += ["--force"]
    return cmd


def last_line(path: Path) -> str:
    try:
        lines = [ln for ln in path.read_text().splitlines() if ln.strip()]
    except FileNotFoundError:
        return "no log"
    return lines[-1] if lines else "no output"


def run_sweep(sweep: dict, pack: str, jobs_n: int, threads: int, redo: set[str],
              retry_failed: bool, only: set[str] | None = None) -> int:
    sweep["folder"].mkdir(parents=True, exist_ok=True)
    lock = open(sweep["folder"] / ".mgcd-sweep.lock", "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        raise SweepError(f"another mgcd-sweep is running the points in '{sweep['folder']}'; "
                         f"wait for it, or stop it (Ctrl-C) first")
    jobs = prepare(sweep, redo)
    landed = read_landed(sweep)
    todo = []
    for p, scen, run_dir, run_end_changed in jobs:
        if only is not None and p["name"] not in only:
            continue
        st = point_state(run_dir)
        sha = sweep_landed.scenario_sha(point_scenario(sweep, p))
        if p["name"] not in redo and sweep_landed.landed_row(p["name"], st, sha, landed):
            print(f"[sweep] {p['name']}: landed in {sweep['results']}, skipped", flush=True)
            continue
        if st == "done" and run_end_changed:
            print(f"[sweep] {p['name']}: done, but its run-end keys changed: continuing it",
                  flush=True)
        elif st == "done" or (st == "failed" and not retry_failed):
            print(f"[sweep] {p['name']}: {st}, skipped", flush=True)
            continue
        if st == "failed":
            shutil.rmtree(run_dir)
        todo.append((p, scen, run_dir))
    # With -j N > 1, longest first (spheres x steps), so that the points end together rather
    # than one long point running alone at the end; one at a time, in the sweep file's order.
    if jobs_n > 1:
        todo.sort(key=lambda job: -point_cost(point_scenario(sweep, job[0])))
    running: list[tuple[dict, subprocess.Popen, float, Path]] = []
    stopping = False

    def on_signal(sig, _frame):
        nonlocal stopping
        stopping = True
        for _, proc, _, _ in running:
            proc.send_signal(signal.SIGINT)  # mgcd-pack checkpoints and exits 130

    old_int = signal.signal(signal.SIGINT, on_signal)
    old_term = signal.signal(signal.SIGTERM, on_signal)
    bad = 0
    try:
        while (todo and not stopping) or running:
            while todo and not stopping and len(running) < jobs_n:
                p, scen, run_dir = todo.pop(0)
                cmd = command(pack, scen, run_dir, threads)
                run_dir.mkdir(parents=True, exist_ok=True)
                log = open(sweep["folder"] / f"{p['name']}.log", "a")
                log.write(f"$ {' '.join(cmd)}\n")
                log.flush()
                how = "resuming" if "--resume" in cmd else "starting"
                print(f"[sweep] {p['name']}: {how} ({len(todo)} waiting)", flush=True)
                proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT,
                                        start_new_session=True)
                log.close()
                running.append((p, proc, time.monotonic(), run_dir))
            time.sleep(0.5)
            for item in list(running):
                p, proc, t0, run_dir = item
                rc = proc.poll()
                if rc is None:
                    continue
                running.remove(item)
                s = read_summary(run_dir) or {}
                phi = (s.get("packing_density") or {}).get("value")
                wall = time.monotonic() - t0
                if rc == 0:
                    print(f"[sweep] {p['name']}: done in {wall:.0f} s, phi = {phi}, "
                          f"{s.get('end_message', '')}", flush=True)
                else:
                    bad += 1
                    why = s.get("end_message") or last_line(sweep["folder"] / f"{p['name']}.log")
                    print(f"[sweep] {p['name']}: mgcd-pack exit {rc} after {wall:.0f} s: {why}",
                          flush=True)
    finally:
        signal.signal(signal.SIGINT, old_int)
        signal.signal(signal.SIGTERM, old_term)
    if stopping:
        print("[sweep] stopped; run the same command again to resume", flush=True)
    return 1 if (bad or stopping) else 0


# ----------------------------------------------------------------------------------------------
# Collecting and plotting
# ----------------------------------------------------------------------------------------------


def species_of(scen: dict) -> tuple[float, int, float, int]:
    sp = sorted(scen.get("species", []), key=lambda s: -float(s["radius"]))
    big = sp[0]
    small = sp[1] if len(sp) > 1 else {"radius": 0.0, "count": 0}
    return float(big["radius"]), int(big["count"]), float(small["radius"]), int(small["count"])


def box_side(scen: dict, sum_r3: float) -> float | None:
    """The box's side (m): the explicit lx, or the paper's rule from the spheres' volume."""
    box = scen.get("box", {})
    if "lx" in box:
        return float(box["lx"])
    if "initial" in scen:
        return None
    volume = float(box.get("volume_factor", 2.0)) * 4.0 / 3.0 * math.pi * sum_r3
    return (volume / float(box.get("aspect", 2.0))) ** (1.0 / 3.0)


def read_landed(sweep: dict) -> dict[str, dict]:
    try:
        return sweep_landed.read(sweep["results"])
    except ValueError as e:
        raise SweepError(str(e))


def collect(sweep: dict, write: bool = True) -> list[dict]:
    landed = read_landed(sweep)
    rows = []
    for p in sweep["points"]:
        run_dir = sweep["folder"] / p["name"]
        scen = point_scenario(sweep, p)
        rb, nb, rs, ns = species_of(scen)
        vb, vs = nb * rb ** 3, ns * rs ** 3
        s = read_summary(run_dir)
        row = {
            "point": p["name"],
            "state": point_state(run_dir),
            "seed": scen.get("seed"),
            "mu_pp": scen.get("material", {}).get("mu_pp"),
            "dt": scen.get("run", {}).get("dt"),
            "n_big": nb, "r_big": rb, "n_small": ns, "r_small": rs,
            "ns_over_nb": ns / nb if nb else None,
            "x_small": vs / (vb + vs) if vb + vs > 0 else None,
            "below_top": scen.get("measure", {}).get("below_top"),
            "box_side": box_side(scen, nb * rb ** 3 + ns * rs ** 3),
        }
        row["side_in_big_diameters"] = (row["box_side"] / (2.0 * rb)
                                        if row["box_side"] and rb else None)
        if s is not None:
            pd = s.get("packing_density") or {}
            row.update({
                "phi": pd.get("value"), "top": pd.get("top"),
                "airborne": pd.get("airborne"), "highest_top": pd.get("highest_top"),
                "end": s.get("end"),
                "steps": s.get("steps"), "particles": s.get("particles"),
                "threads": s.get("threads"),
                # The run's processes together (a resumed point's earlier ones included).
                "wall_seconds": s.get("run_wall_seconds", s.get("wall_seconds")),
                "kinetic_energy": s.get("kinetic_energy"),
                "particle_steps_per_second": s.get("particle_steps_per_second"),
            })
        # Would stopping earlier have changed phi, had it stopped changing (sweep_evidence.py)?
        row.update(sweep_evidence.evidence(run_dir, nb + ns, (s or {}).get("steps"),
                                           sweep["settle_check"], sweep["phi_at"]))
        row["phi_bulk"] = sweep_evidence.bulk_density(s, rb)
        row["scenario_sha"] = sweep_landed.scenario_sha(scen)
        rows.append(sweep_landed.take(row, landed))
    if rows and write:
        sweep["folder"].mkdir(parents=True, exist_ok=True)
        # The columns of the fullest row first (a point not run yet has no summary columns).
        keys = list(dict.fromkeys(k for r in sorted(rows, key=len, reverse=True) for k in r))
        tmp = sweep["folder"] / "results.csv.tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(rows)
        os.replace(tmp, sweep["folder"] / "results.csv")
        if sweep["results"] is not None:
            sweep_landed.write(sweep["results"], keys, rows)
    return rows


def plot(sweep: dict, rows: list[dict]) -> Path | None:
    """The sweep's plot (sweep_plots.py, beside this script), or None."""
    if sweep["plot"] == "none":
        return None
    return sweep_plots.plot(sweep["plot"], sweep["folder"], rows)


def default_pack() -> str:
    here = Path(__file__).resolve().parent
    for cand in (here.parent.parent / "build/release/apps/mgcd-pack/mgcd-pack",
                 here / "mgcd-pack"):
        if cand.is_file():
            return str(cand)
    found = shutil.which("mgcd-pack")
    return found or "mgcd-pack"


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="mgcd-sweep", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run the points that are not done, then collect and plot")
    r.add_argument("sweep", type=Path)
    r.add_argument("-j", "--jobs", type=int, default=1, help="points run at once (default 1)")
    r.add_argument("--threads", type=int, default=0,
                   help="threads per point (default: the cores divided by --jobs)")
    r.add_argument("--pack", default=None, help="the mgcd-pack executable")
    r.add_argument("--redo", action="append", default=[], metavar="NAME",
                   help="discard point NAME's run and run it again")
    r.add_argument("--retry-failed", action="store_true", help="run blown-up points again")
    r.add_argument("--only", action="append", default=None, metavar="NAME",
                   help="run only point NAME (repeatable; the others are collected as they are)")
    for name, what in (("status", "list the points and their state"),
                       ("collect", "write results.csv and the plot from what is done")):
        c = sub.add_parser(name, help=what)
        c.add_argument("sweep", type=Path)
    a = ap.parse_args(argv)
    try:
        sweep = load_sweep(a.sweep)
        code = 0
        if a.cmd == "run":
            if a.jobs < 1:
                raise SweepError("--jobs must be at least 1")
            threads = a.threads or max(1, (os.cpu_count() or 1) // a.jobs)
            pack = a.pack or default_pack()
            if not shutil.which(pack) and not Path(pack).is_file():
                raise SweepError(f"mgcd-pack not found at '{pack}' (build it, or pass --pack)")
            only = None
            if a.only is not None:
                only = set(a.only)
                unknown = sorted(only - {p["name"] for p in sweep["points"]})
                if unknown:
                    raise SweepError(f"--only: no point named {', '.join(unknown)} in "
                                     f"'{sweep['file']}'")
            code = run_sweep(sweep, pack, a.jobs, threads, set(a.redo), a.retry_failed, only)
        rows = collect(sweep, write=a.cmd != "status")
        if a.cmd == "status":
            sweep_status.mark_running(sweep, rows)
        sweep_status.print_table(rows)
        if a.cmd == "status":
            totals = [int(point_scenario(sweep, p).get("run", {}).get("total_steps", 300000))
                      for p in sweep["points"]]
            sweep_status.print_missing(sweep, rows, totals,
                                       [read_summary(sweep["folder"] / p["name"])
                                        for p in sweep["points"]])
        else:
            png = plot(sweep, rows)
            print(f"[sweep] {sweep['folder'] / 'results.csv'}" + (f", {png}" if png else ""))
        return code
    except SweepError as e:
        print(f"mgcd-sweep: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BrokenPipeError:  # `mgcd-sweep status ... | head`: the reader left, nothing is wrong
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
