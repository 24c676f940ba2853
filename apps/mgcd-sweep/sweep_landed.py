"""A sweep's landed results: a copy of its results.csv kept outside the run folders.

A sweep file may name one (`results = "../results/fig6_curve400.csv"`, relative to the sweep
file), for example in a folder under version control. `run` and `collect` rewrite it with every
row of results.csv, and a point whose run folder is gone (a scratch disk purged, another
machine) counts as done from its row there, provided the row was made from the same scenario:
each row carries `scenario_sha`, a digest of the point's exact scenario, and a row whose digest
differs is not taken (the point is pending again). `--redo NAME` runs such a point again.
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
from pathlib import Path

# Columns read back as text whatever they look like.
TEXT_COLUMNS = {"point", "state", "end", "scenario_sha"}


def scenario_sha(doc: dict) -> str:
    """A digest of a point's scenario (its keys and values, not its comments)."""
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _value(v: str | None):
    if v is None or v == "":
        return None
    for kind in (int, float):
        try:
            return kind(v)
        except ValueError:
            pass
    return {"True": True, "False": False}.get(v, v)


def read(path: Path | None) -> dict[str, dict]:
    """The finished points' rows of the landed file, by point name ({} without one)."""
    if path is None:
        return {}
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except FileNotFoundError:
        return {}
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        raise ValueError(f"landed results '{path}' cannot be read: {e}")
    out = {}
    for r in rows:
        if r.get("point") and r.get("state") in ("done", "landed") and r.get("scenario_sha"):
            out[r["point"]] = {k: (v if k in TEXT_COLUMNS else _value(v))
                               for k, v in r.items() if k is not None}
    return out


def landed_row(name: str, state: str, sha: str, landed: dict[str, dict]) -> dict | None:
    """Point `name`'s landed row when its run folder is gone (state pending) and the row was
    made from the same scenario (digest `sha`); else None. `run` skips such a point, `collect`
    reports its row."""
    old = landed.get(name)
    if state != "pending" or old is None or old.get("scenario_sha") != sha:
        return None
    return {**old, "state": "landed"}


def take(row: dict, landed: dict[str, dict]) -> dict:
    """The row to report for a point: its landed row (landed_row), else the row itself."""
    return landed_row(row["point"], row["state"], row["scenario_sha"], landed) or row


def write(path: Path, keys: list[str], rows: list[dict]) -> None:
    """Rewrites the landed file atomically; a landed row is written back as done."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({**r, "state": "done" if r["state"] == "landed" else r["state"]})
    os.replace(tmp, path)
