"""mgcd-sweep's plots: phi against mu (monosize), against N_s / N_b (binary, with the paper's
Fig. 6 points and the Furnas envelope), and against 1 / L (a finite-size series, with a linear
fit extrapolated to the paper's box and to an infinite one). Each takes the rows of collect()
and writes FOLDER/<kind>.png (atomically); finite_size also FOLDER/finite_size_fit.json."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from sweep_evidence import line_fit

PAPER_MONOSIZE = 0.636
PAPER_BINARY_MAX = 0.824  # at N_s / N_b = 300, N_b = 2000 (the paper, Fig. 6)
PAPER_N_BIG = 2000


def furnas(x_s: float, phi0: float) -> float:
    """Furnas's upper bound for a binary mix of very different sizes (small volume share x_s)."""
    coarse = phi0 / (1.0 - x_s) if x_s < 1.0 else math.inf
    fine = 1.0 / ((1.0 - x_s) + x_s / phi0)
    return min(coarse, fine)


def predict(fit: dict, x: float) -> tuple[float, float | None]:
    """The fitted value at x and its standard error (None with two points)."""
    y = fit["intercept"] + fit["slope"] * x
    if fit["s"] is None:
        return y, None
    return y, fit["s"] * math.sqrt(1.0 / fit["points"] + (x - fit["x_mean"]) ** 2 / fit["sxx"])


def finite_size_fit(done: list[dict]) -> dict | None:
    """phi = phi_inf + a / L over the done points (L: the box side in big diameters), evaluated
    at the paper's N_b = 2000 (its L from the same composition: L grows as N_b^(1/3)) and at
    1 / L = 0."""
    pts = [r for r in done if r.get("side_in_big_diameters")]
    if len({float(r["side_in_big_diameters"]) for r in pts}) < 2:
        return None
    xs = [1.0 / float(r["side_in_big_diameters"]) for r in pts]
    ys = [float(r["phi"]) for r in pts]
    fit = line_fit(xs, ys)
    ref = max(pts, key=lambda r: int(r["n_big"]))
    l_paper = float(ref["side_in_big_diameters"]) * (PAPER_N_BIG / int(ref["n_big"])) ** (1 / 3)
    at_paper, err_paper = predict(fit, 1.0 / l_paper)
    at_inf, err_inf = predict(fit, 0.0)
    return {"model": "phi = phi_inf + a / L, L = box side / big diameter, least squares",
            "points": [{"point": r["point"], "n_big": int(r["n_big"]), "inv_L": x, "phi": y}
                       for r, x, y in zip(pts, xs, ys)],
            "phi_inf": at_inf, "phi_inf_se": err_inf, "a": fit["slope"],
            "residual_s": fit["s"], "L_paper": l_paper, "phi_at_paper_N_big": at_paper,
            "phi_at_paper_N_big_se": err_paper, "paper": PAPER_BINARY_MAX}


def save(fig, folder: Path, kind: str) -> Path:
    """Writes fig to FOLDER/<kind>.png atomically (a temporary file, then a rename)."""
    out = folder / f"{kind}.png"
    tmp = out.with_name(out.stem + ".tmp.png")
    fig.savefig(tmp)
    os.replace(tmp, out)
    return out


def _mu(ax, done: list[dict]) -> None:
    by_mu: dict[float, list[float]] = {}
    for r in done:
        by_mu.setdefault(float(r["mu_pp"]), []).append(float(r["phi"]))
    mus = sorted(by_mu)
    means = [sum(by_mu[m]) / len(by_mu[m]) for m in mus]
    for m in mus:
        ax.plot([m] * len(by_mu[m]), by_mu[m], "o", color="0.6", ms=4)
    ax.plot(mus, means, "s-", color="C0", label="mgcd (mean over seeds; grey: each seed)")
    ax.axhspan(0.631, 0.641, color="C3", alpha=0.08, lw=0)
    ax.axhline(PAPER_MONOSIZE, color="C3", ls="--", lw=1, label="paper, monosize: 0.636 ± 0.005")
    ax.set_xlabel("particle-particle friction μ")
    ax.set_ylabel("packing density φ (Eq. 17)")
    ax.set_title(f"Monosize packing, {done[0]['n_big']} spheres R = {done[0]['r_big'] * 100:g} cm")


def _binary(ax, done: list[dict]) -> None:
    pts = sorted(done, key=lambda r: float(r["ns_over_nb"]))
    xs = [float(r["ns_over_nb"]) for r in pts]
    ax.plot(xs, [float(r["phi"]) for r in pts], "o-", color="C0",
            label=f"mgcd, N_b = {pts[0]['n_big']}")
    ratio = pts[0]["r_big"] / pts[0]["r_small"] if pts[0]["r_small"] else 10.0
    grid = [i * max(xs + [500.0]) / 400.0 for i in range(401)]
    env = [furnas(g / (g + ratio ** 3), PAPER_MONOSIZE) for g in grid]
    ax.plot(grid, env, "-", color="0.5", lw=1, label=f"Furnas envelope (φ₀ = {PAPER_MONOSIZE})")
    ax.plot([0, 300], [PAPER_MONOSIZE, PAPER_BINARY_MAX], "D", color="C3", ms=6,
            label="paper: 0.636 at 0, maximum 0.824 at 300")
    best = max(pts, key=lambda r: float(r["phi"]))
    ax.annotate(f"max {float(best['phi']):.3f} at {float(best['ns_over_nb']):g}",
                (float(best["ns_over_nb"]), float(best["phi"])), textcoords="offset points",
                xytext=(8, -14))
    ax.set_xlabel("N_s / N_b")
    ax.set_ylabel("packing density φ (Eq. 17)")
    ax.set_title(f"Binary packing, size ratio {ratio:g} (paper Fig. 6)")
    ax.set_ylim(0.55, 0.9)


def _finite_size(ax, done: list[dict], folder: Path) -> None:
    pts = sorted((r for r in done if r.get("side_in_big_diameters")),
                 key=lambda r: float(r["side_in_big_diameters"]))
    xs = [1.0 / float(r["side_in_big_diameters"]) for r in pts]
    ax.plot(xs, [float(r["phi"]) for r in pts], "o", color="C0", label="mgcd, Eq. 17 (settled beds)")
    bulk = [(x, float(r["phi_bulk"])) for r, x in zip(pts, xs) if r.get("phi_bulk")]
    if bulk:
        ax.plot([b[0] for b in bulk], [b[1] for b in bulk], "^", color="C2",
                label="mgcd, bulk (a big diameter clear of floor and plane)")
    for r, x in zip(pts, xs):
        ax.annotate(f"N_b = {r['n_big']}", (x, float(r["phi"])), textcoords="offset points",
                    xytext=(6, -12), fontsize=7)
    fit = finite_size_fit(pts)
    x_paper = None
    if fit is not None:
        x_paper = 1.0 / fit["L_paper"]
        grid = [i * max(xs) * 1.05 / 100.0 for i in range(101)]
        ax.plot(grid, [fit["phi_inf"] + fit["a"] * g for g in grid], "-", color="C0", lw=1,
                label=f"fit φ∞ + a/L: φ∞ = {fit['phi_inf']:.4f}"
                + (f" ± {fit['phi_inf_se']:.4f}" if fit["phi_inf_se"] is not None else ""))
        ax.errorbar([x_paper], [fit["phi_at_paper_N_big"]],
                    yerr=[fit["phi_at_paper_N_big_se"] or 0.0], fmt="s", color="C0", mfc="white",
                    label=f"fit at N_b = {PAPER_N_BIG}: {fit['phi_at_paper_N_big']:.4f}")
        tmp = folder / "finite_size_fit.json.tmp"
        tmp.write_text(json.dumps(fit, indent=1) + "\n")
        os.replace(tmp, folder / "finite_size_fit.json")
    if x_paper is not None:
        ax.plot([x_paper], [PAPER_BINARY_MAX], "D", color="C3", ms=6,
                label=f"paper: {PAPER_BINARY_MAX} at N_b = {PAPER_N_BIG}")
    ax.axhline(PAPER_BINARY_MAX, color="C3", ls="--", lw=0.8)
    ax.set_xlim(left=0.0)
    ax.set_xlabel("1 / L (L: box side in big-sphere diameters)")
    ax.set_ylabel("packing density φ (Eq. 17)")
    ax.set_title("Binary, size ratio 10, N_s / N_b = 300: finite size")


def plot(kind: str, folder: Path, rows: list[dict]) -> Path | None:
    done = [r for r in rows if r["state"] in ("done", "landed") and r.get("phi") is not None]
    if not done:
        return None
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    if kind == "mu":
        _mu(ax, done)
    elif kind == "binary":
        _binary(ax, done)
    else:
        _finite_size(ax, done, folder)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    out = save(fig, folder, kind)
    plt.close(fig)
    return out
