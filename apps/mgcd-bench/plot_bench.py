#!/usr/bin/python3
"""Draws mgcd-bench results as PNG figures in the style of the paper's Figs. 3 and 4.

usage: /usr/bin/python3 apps/mgcd-bench/plot_bench.py RESULTS_DIR
Reads RESULTS_DIR/<preset>/bench.csv for every preset present and writes
RESULTS_DIR/<preset>/<preset>.png. Uses Debian's matplotlib (python3-matplotlib).
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"mgcd": "+", "mgcd-single-insert": "x", "nbs": "^", "boxing": "s", "brute": ".",
           "bullet-dbvt": "v", "bullet-dbvt-incremental": "1", "cgal-box-d": "d",
           "cgal-box-d-best": "D"}


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["status"] == "ok"]


def curves(rows, y, by_series=True):
    out = defaultdict(list)
    for r in rows:
        key = (r["method"], r["series"] if by_series else "")
        out[key].append((float(r["x"]), float(r[y])))
    return {k: sorted(v) for k, v in out.items()}


def draw(ax, rows, y, xlabel, ylabel, logx=True, logy=True, by_series=True):
    for (method, series), pts in sorted(curves(rows, y, by_series).items()):
        xs, ys = zip(*pts)
        label = f"{method} ({series})" if series else method
        ax.plot(xs, ys, marker=MARKERS.get(method, "o"), label=label)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)


def plot_preset(preset, rows, out):
    if preset == "fig3":
        fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
        draw(a, rows, "warm_ns_per_obj", "number of small objects N_s", "time per object (ns, warm)")
        draw(b, rows, "bytes_per_obj", "number of small objects N_s", "memory per object (bytes)")
        a.set_title("(a) time, N_b = 1e4, W_b/W_s = 10")
        b.set_title("(b) memory")
    elif preset == "fig4":
        fig, a = plt.subplots(figsize=(7, 5))
        draw(a, rows, "warm_ns_per_obj", "small object size W_s (W_b = 10)",
             "time per object (ns, warm)", logx=False)
        a.set_title("N_b = 1e4, rho = 0.1, N_s W_s^3 fixed")
    elif preset == "scaling":
        fig, a = plt.subplots(figsize=(7, 5))
        draw(a, rows, "warm_ns_per_obj", "number of objects N", "time per object (ns, warm)")
        a.set_title("scaling in N, rho = 0.1")
    elif preset == "ratio":
        fig, a = plt.subplots(figsize=(7, 5))
        draw(a, rows, "warm_ns_per_obj", "size ratio s_max / s_min", "time per object (ns, warm)")
        a.set_title("truncated power law n(s) ~ s^-3, rho = 0.1")
    elif preset == "threads":
        fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
        base = {}
        for r in rows:
            if float(r["x"]) == 1:
                base[(r["method"], r["series"])] = float(r["warm_ns_per_obj"])
        sp = []
        for r in rows:
            k = (r["method"], r["series"])
            if k in base and float(r["warm_ns_per_obj"]) > 0:
                s = dict(r)
                s["speedup"] = base[k] / float(r["warm_ns_per_obj"])
                s["efficiency"] = s["speedup"] / float(r["x"])
                sp.append(s)
        draw(a, sp, "speedup", "threads", "speedup over 1 thread", logx=False, logy=False)
        draw(b, sp, "efficiency", "threads", "parallel efficiency", logx=False, logy=False)
    else:
        return None
    fig.tight_layout()
    path = os.path.join(out, f"{preset}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    made = []
    for preset in ["fig3", "fig4", "scaling", "ratio", "threads"]:
        path = os.path.join(root, preset, "bench.csv")
        if os.path.exists(path):
            p = plot_preset(preset, load(path), os.path.join(root, preset))
            if p:
                made.append(p)
    if not made:
        sys.exit(f"plot_bench.py: no bench.csv under {root}")
    for p in made:
        print(p)


if __name__ == "__main__":
    main()
