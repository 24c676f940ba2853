#!/usr/bin/python3
"""The SciPy race's figure: seconds per call against N, and mgcd's speedup over SciPy.

    /usr/bin/python3 python/bench/plot_scipy.py python/bench/results   # -> results/scipy_race.png
"""

import csv
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"mono": "monosize", "pl10": "power law, ratio 10", "pl100": "power law, ratio 100"}


def num(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return math.nan
    return x


def main():
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "python/bench/results")
    with open(folder / "scipy_race.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    cases = [c for c in LABELS if any(r["case"] == c for r in rows)]
    fig, axes = plt.subplots(2, len(cases), figsize=(4.2 * len(cases), 7.5), squeeze=False)
    for k, case in enumerate(cases):
        ax, sp = axes[0][k], axes[1][k]
        for t, style in (("1", "-"), ("2", "--")):
            sel = sorted((r for r in rows if r["case"] == case and r["threads"] == t),
                         key=lambda r: int(r["n"]))
            n = [int(r["n"]) for r in sel]
            ax.plot(n, [num(r["mgcd_cold_s"]) for r in sel], "o" + style, c="C0",
                    label=f"mgcd, new Detector, {t} thr")
            ax.plot(n, [num(r["mgcd_warm_s"]) for r in sel], "s" + style, c="C2",
                    label=f"mgcd, warm Detector, {t} thr")
            ax.plot(n, [num(r["scipy_best_s"]) for r in sel], "^" + style, c="C3",
                    label=f"SciPy best, {t} thr")
            sp.plot(n, [num(r["speedup_cold"]) for r in sel], "o" + style, c="C0",
                    label=f"new Detector, {t} thr")
            sp.plot(n, [num(r["speedup_warm"]) for r in sel], "s" + style, c="C2",
                    label=f"warm Detector, {t} thr")
        ax.set(xscale="log", yscale="log", title=LABELS[case], xlabel="spheres N",
               ylabel="seconds per call (median)")
        sp.set(xscale="log", yscale="log", xlabel="spheres N", ylabel="SciPy time / mgcd time")
        sp.axhline(10, c="gray", lw=0.8, ls=":")
        sp.axhline(50, c="gray", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
        sp.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    axes[1][0].legend(fontsize=7)
    fig.suptitle("mgcd.detect_spheres vs scipy.spatial.cKDTree (r = 2 r_max, exact filter), "
                 "volume fraction 0.1")
    fig.tight_layout()
    fig.savefig(folder / "scipy_race.png", dpi=100)
    print(f"wrote {folder / 'scipy_race.png'}")


if __name__ == "__main__":
    main()
