#!/usr/bin/python3
"""The time-step check across sweeps: phi against dt for every bed that was run at more than one
time step, from the result CSVs of several sweeps (a bed's runs at different dt usually sit in
different sweeps: fig6_finite_size.csv at 1e-5 s, fig6_finite_size_dt2.csv at 5e-6 s).

    sweep_dt.py OUT.png RESULTS.csv [RESULTS.csv ...]

A bed is the same scenario but for the step: the same big and small counts and radii, seed, mu_pp
and Eq. 17 plane. Only finished points (state done or landed, with a phi) count; where a bed has
two rows at the same dt (one run landed by two sweeps), the first is kept. Draws Eq. 17's phi
(filled) and the bulk phi (open) against dt, with the +-0.005 band around each bed's phi at its
largest step, and prints one line per bed: its phi at each dt and the change from the largest.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import sweep_plots

TOLERANCE = 0.005  # the check's bound on phi at dt / 2 (issue 18)
BED_KEYS = ("n_big", "r_big", "n_small", "r_small", "seed", "mu_pp", "below_top")


class DtError(Exception):
    pass


def read_rows(paths: list[Path]) -> list[dict]:
    rows = []
    for p in paths:
        try:
            with open(p, newline="") as f:
                got = list(csv.DictReader(f))
        except OSError as e:
            raise DtError(f"'{p}': cannot read it ({e.strerror})") from None
        for k, r in enumerate(got, start=2):
            missing = [c for c in ("point", "state", "dt", "phi") + BED_KEYS if c not in r]
            if missing:
                raise DtError(f"'{p}' line {k}: no column {', '.join(missing)}")
        rows += got
    return rows


def beds(rows: list[dict]) -> dict[tuple, list[dict]]:
    """The finished rows grouped by bed, each group sorted by dt (largest first); only beds with
    at least two distinct steps."""
    groups: dict[tuple, dict[float, dict]] = {}
    for r in rows:
        if r["state"] not in ("done", "landed") or not r["phi"]:
            continue
        key = tuple(float(r[k]) for k in BED_KEYS)
        groups.setdefault(key, {}).setdefault(float(r["dt"]), r)
    return {k: [g[dt] for dt in sorted(g, reverse=True)] for k, g in groups.items() if len(g) > 1}


def describe(key: tuple) -> str:
    bed = dict(zip(BED_KEYS, key))
    return f"N_b = {int(bed['n_big'])}, N_s = {int(bed['n_small']):,}, seed {int(bed['seed'])}"


def plot(groups: dict[tuple, list[dict]], out: Path) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 5.2), dpi=120)
    dts = set()
    for c, (key, runs) in enumerate(sorted(groups.items())):
        color = f"C{c % 10}"
        x = [float(r["dt"]) for r in runs]
        dts.update(x)
        ref = float(runs[0]["phi"])
        ax.axhspan(ref - TOLERANCE, ref + TOLERANCE, color=color, alpha=0.07, lw=0)
        ax.plot(x, [float(r["phi"]) for r in runs], "o-", color=color, label=describe(key))
        bulk = [(xx, float(r["phi_bulk"])) for xx, r in zip(x, runs) if r.get("phi_bulk")]
        if bulk:
            ax.plot(*zip(*bulk), "o--", color=color, mfc="white", lw=0.8, label="bulk")
    ax.set_xscale("log")
    dts = sorted(dts)
    ax.set_xticks(dts, [f"{d:g}" for d in dts])
    ax.minorticks_off()
    ax.set_xlabel("time step dt (s)")
    ax.set_ylabel("packing density φ")
    ax.set_title(f"φ against the time step (bands: ±{TOLERANCE} of φ at the largest step)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2,
              title="filled: Eq. 17 φ; open: bulk φ", title_fontsize=7)
    fig.tight_layout()
    out = sweep_plots.save(fig, out.parent, out.stem)
    plt.close(fig)
    return out


def main(argv: list[str]) -> int:
    if len(argv) < 2 or not argv[0].endswith(".png"):
        print(__doc__.split("\n\n")[1].strip(), file=sys.stderr)
        return 2
    try:
        groups = beds(read_rows([Path(a) for a in argv[1:]]))
    except DtError as e:
        print(f"sweep_dt: {e}", file=sys.stderr)
        return 1
    if not groups:
        print("sweep_dt: no bed was run at two or more time steps in these files", file=sys.stderr)
        return 1
    for key, runs in sorted(groups.items()):
        ref = float(runs[0]["phi"])
        steps = ", ".join(f"{float(r['dt']):g} s {float(r['phi']):.4f}"
                          f" ({float(r['phi']) - ref:+.4f})" for r in runs)
        print(f"{describe(key)}: {steps}")
    print(f"[sweep_dt] {plot(groups, Path(argv[0]))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
