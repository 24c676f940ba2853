#!/usr/bin/python3
"""mgcd.detect_spheres raced against scipy.spatial.cKDTree on sphere packings.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/bench_scipy.py race \
        --out python/bench/results [--sizes 1e4,1e5,1e6] [--cases mono,pl10,pl100]
    ... bench_scipy.py overhead --detect build/release/apps/mgcd-detect/mgcd-detect
    ... bench_scipy.py gil
    /usr/bin/python3 python/bench/plot_scipy.py python/bench/results

race: spheres with centres uniform in a cube, volume fraction 0.1, radii monosize (mono) or a
power law n(r) ~ r^-3 with r_max / r_min = 10 (pl10) or 100 (pl100). Per case and thread count
the two sides run in turn (interleaved), `--repeats` times; medians are reported.
  mgcd   Detector.detect_spheres (broad phase + exact test): "cold" is a new Detector per call,
         "warm" one Detector reused (the median of the calls after the first).
  scipy  what a user does: build the tree (counted), query_pairs(2 r_max, output_type="ndarray")
         (SciPy's query_pairs has no workers=: one thread, timed once per case and size and
         shown in each thread count's row), then the exact test |d| <= r_i + r_j
         in NumPy, in chunks of 2^22 pairs; with threads > 1 also query_ball_point(workers=t)
         over chunks of points, pairs i < j kept, the same exact test. The sort into mgcd's
         (i, j) order, used to check that the pair sets are equal, is not counted.
SciPy is not run where its candidate pairs (within 2 r_max) would exceed --scipy-max-pairs (the
count is predicted from the density); such rows say so and give the prediction.

overhead: mgcd.detect on 10^3 monosize boxes (a warm Detector, the median of many calls, timed
around the Python call) against mgcd-detect --repeat on the same file (the warm median the C++
detector reports).

gil: two Python threads each detecting its own 10^6 spheres at threads=1, against the same two
calls one after the other (the GIL is released during detection).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

import mgcd

PHI = 0.1
CASES = {"mono": 1.0, "pl10": 10.0, "pl100": 100.0}
CHUNK = 1 << 22


def spheres(case: str, n: int, seed: int = 1):
    """Centres, radii and the cube edge of a case (r_min = 1)."""
    rng = np.random.default_rng(seed)
    ratio = CASES[case]
    if ratio == 1.0:
        r = np.ones(n)
    else:
        a, b = 1.0, ratio ** -2.0
        r = (a - rng.random(n) * (a - b)) ** -0.5
    length = (np.sum(4.0 / 3.0 * np.pi * r ** 3) / PHI) ** (1.0 / 3.0)
    return rng.random((n, 3)) * length, r, length


def predicted_candidates(r: np.ndarray, length: float) -> float:
    """Pairs within 2 r_max of each other, for uniform centres: N^2/2 * ball / volume."""
    n = len(r)
    return 0.5 * n * n * (4.0 / 3.0 * np.pi * (2.0 * r.max()) ** 3) / length ** 3


def touching(c, r, pairs):
    ci, cj = c[pairs[:, 0]], c[pairs[:, 1]]
    d = ci - cj
    reach = r[pairs[:, 0]] + r[pairs[:, 1]]
    return d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2] <= reach * reach


def exact_filter(c, r, cand):
    kept = [cand[k:k + CHUNK][touching(c, r, cand[k:k + CHUNK])] for k in range(0, len(cand), CHUNK)]
    return np.concatenate(kept) if kept else np.zeros((0, 2), np.int64)


def scipy_query_pairs(c, r):
    from scipy.spatial import cKDTree

    tree = cKDTree(c)
    cand = tree.query_pairs(2.0 * r.max(), output_type="ndarray")
    return exact_filter(c, r, cand), len(cand)


def scipy_ball_point(c, r, workers):
    from scipy.spatial import cKDTree

    tree = cKDTree(c)
    reach = 2.0 * r.max()
    kept, candidates, step = [], 0, 1 << 15
    for start in range(0, len(c), step):
        lists = tree.query_ball_point(c[start:start + step], reach, workers=workers,
                                      return_sorted=False)
        lens = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        j = np.fromiter((v for x in lists for v in x), dtype=np.int64, count=int(lens.sum()))
        i = np.repeat(np.arange(start, start + len(lists), dtype=np.int64), lens)
        upper = i < j
        cand = np.column_stack([i[upper], j[upper]])
        candidates += len(cand)
        kept.append(exact_filter(c, r, cand))
    return np.concatenate(kept), candidates


def sorted_pairs(p):
    return p[np.lexsort((p[:, 1], p[:, 0]))]


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def race(args):
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = []
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    threads = [int(t) for t in args.threads.split(",")]
    # warm-up: imports, first-touch and thread pools are not counted
    c0, r0, _ = spheres("mono", 20000, seed=99)
    mgcd.Detector().detect_spheres(c0, r0)
    scipy_query_pairs(c0, r0)
    scipy_ball_point(c0[:1000], r0[:1000], 2)
    for case in args.cases.split(","):
        for n in sizes:
            c, r, length = spheres(case, n)
            pred = predicted_candidates(r, length)
            query_pairs_times = None  # query_pairs has no workers=: timed in the first row only
            first_reference = None
            for t in threads:
                warm_det = mgcd.Detector()
                reference = None
                cold, warm, sq, sb = [], [], [], []
                scipy_ok = pred <= args.scipy_max_pairs
                # one SciPy run where it takes minutes (beyond 3e7 candidate pairs)
                scipy_repeats = args.scipy_repeats if pred <= 3e7 else 1
                ball_ok = t > 1 and pred <= args.ball_max_pairs
                cand_q = cand_b = None
                for rep in range(args.repeats):
                    s, p = timed(lambda: mgcd.Detector().detect_spheres(c, r, threads=t))
                    cold.append(s)
                    s, p = timed(lambda: warm_det.detect_spheres(c, r, threads=t))
                    if rep > 0 or args.repeats == 1:
                        warm.append(s)
                    reference = p
                    if first_reference is None:
                        first_reference = p
                    assert np.array_equal(p, first_reference), f"{case} {n}: threads changed the pairs"
                    if scipy_ok and rep < scipy_repeats and query_pairs_times is None:
                        s, (q, cand_q) = timed(lambda: scipy_query_pairs(c, r))
                        sq.append(s)
                        assert np.array_equal(sorted_pairs(q), reference), f"{case} {n}: pair sets differ"
                        del q
                    if ball_ok and rep < scipy_repeats:
                        s, (q, cand_b) = timed(lambda: scipy_ball_point(c, r, t))
                        sb.append(s)
                        assert np.array_equal(sorted_pairs(q), reference), f"{case} {n}: pair sets differ"
                        del q
                if query_pairs_times is None and sq:
                    query_pairs_times, query_pairs_candidates = sq, cand_q
                elif query_pairs_times is not None:
                    sq, cand_q = query_pairs_times, query_pairs_candidates
                med = lambda v: statistics.median(v) if v else float("nan")
                row = {
                    "case": case, "n": n, "ratio": CASES[case], "threads": t,
                    "contacts": len(reference), "scipy_candidates": cand_q if cand_q is not None else "",
                    "predicted_candidates": f"{pred:.4g}",
                    "mgcd_cold_s": med(cold), "mgcd_warm_s": med(warm),
                    "scipy_query_pairs_s": med(sq), "scipy_ball_point_s": med(sb),
                    "repeats": args.repeats, "scipy_repeats": len(sq),
                }
                best_scipy = min([v for v in (row["scipy_query_pairs_s"], row["scipy_ball_point_s"])
                                  if v == v], default=float("nan"))
                row["scipy_best_s"] = best_scipy
                row["speedup_cold"] = best_scipy / row["mgcd_cold_s"]
                row["speedup_warm"] = best_scipy / row["mgcd_warm_s"]
                row["same_pairs"] = "checked" if (sq or sb) else "scipy not run"
                rows.append(row)
                print(json.dumps(row), flush=True)
    # Rows of earlier runs for other cases stay (the cases can be run one at a time).
    csv_file = out_dir / "scipy_race.csv"
    key = lambda row: (row["case"], str(row["n"]), str(row["threads"]))
    new_keys = {key(row) for row in rows}
    old = []
    if csv_file.exists():
        with open(csv_file, newline="") as f:
            old = [row for row in csv.DictReader(f) if key(row) not in new_keys]
    with open(csv_file, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(old + rows)
    meta = {"python": sys.version.split()[0], "mgcd": mgcd.__version__,
            "hardware_threads": mgcd.hardware_threads(), "args": vars(args)}
    try:
        import scipy
        meta["scipy"] = scipy.__version__
        meta["numpy"] = np.__version__
    except ImportError:
        pass
    (out_dir / f"scipy_race_{args.cases.replace(',', '_')}.json").write_text(
        json.dumps(meta, indent=2) + "\n")


def overhead(args):
    with tempfile.TemporaryDirectory() as tmp:
        boxes_file = Path(tmp) / "boxes.npy"
        boxes_exe = Path(args.detect).parent.parent / "mgcd-boxes" / "mgcd-boxes"
        subprocess.run([str(boxes_exe), "--workload", "monosize", "--n", str(args.n), "--seed", "1",
                        "--out", str(boxes_file)], check=True, capture_output=True)
        boxes = np.load(boxes_file)
        for threads in (1, None):
            py_times, cpp = [], []
            det = mgcd.Detector()
            for rnd in range(args.rounds):
                # interleaved: one C++ run of --repeat calls, then as many Python calls
                stats = Path(tmp) / "stats.json"
                cmd = [args.detect, "--boxes", str(boxes_file), "--pairs", str(Path(tmp) / "p.npy"),
                       "--repeat", str(args.calls), "--stats", str(stats), "--force", "--quiet"]
                if threads:
                    cmd += ["--threads", str(threads)]
                subprocess.run(cmd, check=True)
                cpp.append(json.loads(stats.read_text())["seconds"]["warm"]["total"])
                det.detect(boxes, threads=threads)
                ts = []
                for _ in range(args.calls):
                    t = time.perf_counter()
                    det.detect(boxes, threads=threads)
                    ts.append(time.perf_counter() - t)
                py_times.append(statistics.median(ts))
            p, c = statistics.median(py_times), statistics.median(cpp)
            print(json.dumps({"n": args.n, "threads": threads or "all", "python_us": p * 1e6,
                              "cpp_us": c * 1e6, "ratio": p / c, "rounds": args.rounds,
                              "calls": args.calls, "python_rounds_us": [x * 1e6 for x in py_times],
                              "cpp_rounds_us": [x * 1e6 for x in cpp]}))


def gil(args):
    inputs = [spheres("mono", args.n, seed=s)[:2] for s in (1, 2)]
    dets = [mgcd.Detector(), mgcd.Detector()]
    for d, (c, r) in zip(dets, inputs):
        d.detect_spheres(c, r, threads=1)  # warm
    seq, par = [], []
    for _ in range(args.rounds):
        t = time.perf_counter()
        for d, (c, r) in zip(dets, inputs):
            d.detect_spheres(c, r, threads=1)
        seq.append(time.perf_counter() - t)
        ths = [threading.Thread(target=d.detect_spheres, args=(c, r), kwargs={"threads": 1})
               for d, (c, r) in zip(dets, inputs)]
        t = time.perf_counter()
        for th in ths:
            th.start()
        for th in ths:
            th.join()
        par.append(time.perf_counter() - t)
    s, p = statistics.median(seq), statistics.median(par)
    print(json.dumps({"n": args.n, "sequential_s": s, "two_threads_s": p, "speedup": s / p,
                      "rounds": args.rounds, "sequential_all": seq, "two_threads_all": par}))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("race")
    r.add_argument("--out", default="python/bench/results")
    r.add_argument("--sizes", default="1e4,1e5,1e6")
    r.add_argument("--cases", default="mono,pl10,pl100")
    r.add_argument("--threads", default="1,2")
    r.add_argument("--repeats", type=int, default=3)
    r.add_argument("--scipy-repeats", type=int, default=3)
    r.add_argument("--scipy-max-pairs", type=float, default=3e8)
    r.add_argument("--ball-max-pairs", type=float, default=3e7)
    o = sub.add_parser("overhead")
    o.add_argument("--detect", required=True, help="the mgcd-detect binary")
    o.add_argument("--n", type=int, default=1000)
    o.add_argument("--calls", type=int, default=200)
    o.add_argument("--rounds", type=int, default=5)
    g = sub.add_parser("gil")
    g.add_argument("--n", type=int, default=1_000_000)
    g.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    {"race": race, "overhead": overhead, "gil": gil}[args.what](args)


if __name__ == "__main__":
    main()
