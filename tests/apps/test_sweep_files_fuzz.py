#!/usr/bin/env python3
"""Property test of mgcd-sweep's sweep-file reader on random and mutated sweep files (the
Python counterpart of the libFuzzer targets in tests/fuzz; docs/reliability.md).

Each case is a shipped sweep file (apps/mgcd-sweep/sweeps/*.toml) mutated at random -- as a
document (values replaced by other TOML types, keys dropped or invented, points duplicated,
dotted scenario keys pointed elsewhere) or as text (bytes flipped, inserted, deleted, lines
swapped). Properties, for every case:
  - load_sweep and, for each point, point_text (what `run` writes) either succeed or raise
    SweepError, whose message names the sweep file (what `mgcd-sweep` prints as one line,
    exit 2); never another exception (a traceback);
  - a point's scenario text that toml_text writes parses back (tomllib) to the same document.

  test_sweep_files_fuzz.py MGCD_SWEEP_PY [--cases N] [--seed S]     (or under pytest:
  MGCD_SWEEP_PY=... python3 -m pytest tests/apps/test_sweep_files_fuzz.py)
"""
import argparse
import copy
import importlib.util
import os
import random
import sys
import tempfile
import tomllib
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
SHIPPED = sorted((REPO / "apps" / "mgcd-sweep" / "sweeps").glob("*.toml"))


def load_module(path):
    spec = importlib.util.spec_from_file_location("mgcd_sweep", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def random_value(rng, depth=0):
    kinds = ["int", "float", "str", "bool", "list", "table", "big", "nan", "empty"]
    if depth > 1:
        kinds = kinds[:4]
    k = rng.choice(kinds)
    if k == "int":
        return rng.choice([0, 1, -1, 7, 2**63 - 1, -(2**63)])
    if k == "float":
        return rng.choice([0.0, -0.0, 1e-300, 1e300, 0.5, -2.5])
    if k == "str":
        return rng.choice(["", "x", "mu", "../x", ".hidden", "a/b", "species.0.count", "é", "\n"])
    if k == "bool":
        return rng.choice([True, False])
    if k == "list":
        return [random_value(rng, depth + 1) for _ in range(rng.randrange(3))]
    if k == "table":
        return {rng.choice(["name", "set", "seed", "x", "run.dt"]): random_value(rng, depth + 1)
                for _ in range(rng.randrange(3))}
    if k == "big":
        return 10**30  # tomllib reads it; mgcd-pack's TOML cannot hold it
    if k == "nan":
        return float("nan")
    return {}


def mutate_doc(rng, doc, base):
    doc = copy.deepcopy(doc)
    doc["base"] = str(base)  # the mutated file lives in a temporary folder
    for _ in range(rng.randrange(1, 4)):
        what = rng.randrange(8)
        points = doc.get("points")
        if what == 0:
            doc[rng.choice(["base", "folder", "plot", "defaults", "points", "settle_check",
                            "phi_at", "description", "extra"])] = random_value(rng)
        elif what == 1 and doc:
            doc.pop(rng.choice(sorted(doc)))
        elif what == 2 and isinstance(points, list) and points:
            points[rng.randrange(len(points))] = random_value(rng)
        elif what == 3 and isinstance(points, list) and points and isinstance(points[0], dict):
            p = rng.choice([p for p in points if isinstance(p, dict)] or [{}])
            p[rng.choice(["name", "set", "other"])] = random_value(rng)
        elif what == 4 and isinstance(points, list) and points:
            points.append(copy.deepcopy(rng.choice(points)))
        elif what == 5 and isinstance(points, list) and points and isinstance(points[0], dict):
            p = rng.choice([p for p in points if isinstance(p, dict)] or [{}])
            s = p.setdefault("set", {})
            if isinstance(s, dict):
                key = rng.choice(["seed", "material.mu_pp", "species.0.count", "species.7.count",
                                  "species.x.count", "seed.x", "run", "output.folder.x",
                                  "initial.file", "a.b.c.d", ""])
                s[key] = random_value(rng)
        elif what == 6:
            d = doc.setdefault("defaults", {})
            if isinstance(d, dict):
                d[rng.choice(["run.dt", "seed", "species.0", "output"])] = random_value(rng)
        else:
            doc["plot"] = rng.choice(["mu", "binary", "none", "pie", 3])
    return doc


def toml_write(mod, doc):
    """The document as TOML text (None when mgcd-sweep's writer cannot express it)."""
    try:
        return mod.toml_text(doc, "# mutated")
    except Exception:  # noqa: BLE001 -- a writer limitation of this test, not a finding
        return None


def mutate_text(rng, text):
    b = bytearray(text.encode())
    for _ in range(rng.randrange(1, 6)):
        op = rng.randrange(4)
        i = rng.randrange(len(b) + 1)
        if op == 0 and b:
            b[min(i, len(b) - 1)] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[i:i] = rng.choice([b"=", b"[", b"]", b'"', b"\n", b"[[points]]\n", b"\x00", b"\xff"])
        elif op == 2 and b:
            del b[i:i + rng.randrange(1, 20)]
        else:
            lines = bytes(b).split(b"\n")
            if len(lines) > 2:
                a, c = rng.randrange(len(lines)), rng.randrange(len(lines))
                lines[a], lines[c] = lines[c], lines[a]
                b = bytearray(b"\n".join(lines))
    return bytes(b)


def check_case(mod, path):
    try:
        sweep = mod.load_sweep(path)
        for point in sweep["points"]:
            text = mod.point_text(sweep, point, "# point")
            doc = mod.point_scenario(sweep, point)
            back = tomllib.loads(text)
            assert back == doc, f"{path}: toml_text did not round-trip:\n{text}"
    except mod.SweepError as e:
        assert str(path) in str(e), f"the message does not name the file: {e}"
        return "refused"
    return "accepted"


def run_cases(sweep_py, cases, seed):
    mod = load_module(sweep_py)
    rng = random.Random(seed)
    originals = []
    for f in SHIPPED:
        text = f.read_text()
        doc = tomllib.loads(text)
        originals.append((f, text, doc, (f.parent / doc["base"]).resolve()))
    counts = {"accepted": 0, "refused": 0, "unwritable": 0}
    with tempfile.TemporaryDirectory(prefix="mgcd-sweepfuzz-") as tmp:
        path = Path(tmp) / "case.toml"
        for k in range(cases):
            f, text, doc, base = rng.choice(originals)
            if k % 2 == 0:
                out = toml_write(mod, mutate_doc(rng, doc, base))
                if out is None:
                    counts["unwritable"] += 1
                    continue
                data = out.encode()
            else:
                data = mutate_text(rng, text.replace(doc["base"], str(base)))
            path.write_bytes(data)
            try:
                counts[check_case(mod, path)] += 1
            except AssertionError:
                raise
            except Exception as e:  # the finding: a traceback instead of a clear error
                raise AssertionError(f"case {k} ({'document' if k % 2 == 0 else 'text'} "
                                     f"mutation of {f.name}) raised {type(e).__name__}: {e}\n"
                                     f"--- file:\n{data.decode(errors='replace')}") from e
    return counts


# The inputs this test found bugs with, minimized (each raised a traceback, or wrote a scenario
# that lost or garbled a key, before the fix in mgcd-sweep.py).
REGRESSIONS = [
    ("not UTF-8", b'base = "BASE"\n\xff\n[[points]]\nname = "a"\n', "not valid TOML"),
    ("points not tables", b'base = "BASE"\npoints = [1]\n', "points[0] must be a table"),
    ("base not a string", b"base = 3\n[[points]]\nname = 'a'\n", "'base' must be a file name"),
    ("set not a table", b'base = "BASE"\n[[points]]\nname = "a"\nset = 2\n', "'set' must be a table"),
    ("output not a table", b'base = "BASE"\n[[points]]\nname = "a"\nset = { output = 7 }\n',
     "'output' must be a table"),
    ("a key TOML cannot write bare", b'base = "BASE"\n[[points]]\nname = "a"\n'
     b'set = { "run.a b" = 1, "run.q\\"" = "\\u007f" }\n', None),
    ("a sub-table of [[species]]", b'base = "BASE"\n[[points]]\nname = "a"\n'
     b'set = { "species.0.extra.x" = 1 }\n', None),
]


def check_regressions(mod):
    base = str((REPO / "apps" / "mgcd-pack" / "scenarios" / "default.toml").resolve())
    with tempfile.TemporaryDirectory(prefix="mgcd-sweepfuzz-") as tmp:
        path = Path(tmp) / "case.toml"
        for what, data, says in REGRESSIONS:
            path.write_bytes(data.replace(b"BASE", base.encode()))
            try:
                outcome = check_case(mod, path)
            except Exception as e:
                raise AssertionError(f"regression '{what}': {type(e).__name__}: {e}") from e
            assert outcome == ("refused" if says else "accepted"), f"regression '{what}': {outcome}"
            if says:
                try:
                    mod.load_sweep(path)
                    for p in mod.load_sweep(path)["points"]:
                        mod.point_text(mod.load_sweep(path), p, "#")
                except mod.SweepError as e:
                    assert says in str(e), f"regression '{what}': {e}"


def test_regressions():
    check_regressions(load_module(os.environ.get(
        "MGCD_SWEEP_PY", str(REPO / "apps" / "mgcd-sweep" / "mgcd-sweep.py"))))


def test_sweep_files_fuzz():
    sweep_py = os.environ.get("MGCD_SWEEP_PY", str(REPO / "apps" / "mgcd-sweep" / "mgcd-sweep.py"))
    counts = run_cases(sweep_py, int(os.environ.get("MGCD_SWEEP_FUZZ_CASES", "2000")), 1)
    assert counts["accepted"] > 0 and counts["refused"] > 0, counts


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep_py")
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    check_regressions(load_module(a.sweep_py))
    c = run_cases(a.sweep_py, a.cases, a.seed)
    print(f"sweep files: {len(REGRESSIONS)} regressions pass; {a.cases} cases: {c['accepted']} accepted, {c['refused']} refused with "
          f"a message naming the file, {c['unwritable']} not writable as TOML (skipped); "
          f"no other exception")
