"""The settling evidence of a point, from its history.csv: would stopping earlier have changed
phi, and had phi stopped changing when the run ended? Columns of results.csv:
  step_ke<T, phi_ke<T   the first settling row whose kinetic energy per particle fell below T,
                        and phi there (for each T of the sweep's settle_check)
  phi_at_F              phi at the first row at or after F x the steps the run made (phi_at)
  phi_change_last_20pct max - min of phi over the rows of the run's last 20 % of steps
  phi_rate_last_20pct   the least-squares slope of phi over those rows, per 10^5 steps
  ke_translational_per_particle_end
                        the last row's translational kinetic energy per particle (J; the
                        creep rule's energy: a frictionless sphere's spin is never damped)
  phi_bulk              the mean of summary.json's phi(z) profile over the bins that lie one
                        largest diameter or more above the floor and below Eq. 17's plane: the
                        bed without its floor layer and the loose region under the plane"""

from __future__ import annotations

import csv
import math
from pathlib import Path


def read_history(run_dir: Path) -> list[dict]:
    try:
        with open(run_dir / "history.csv") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        return []


def line_fit(xs: list[float], ys: list[float]) -> dict:
    """Least squares y = c + m x. With three points or more, the standard errors of c and m and
    of a prediction's mean come from the residuals (s^2 (X^T X)^-1); with two, none."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    m = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    c = my - m * mx
    fit = {"points": n, "intercept": c, "slope": m, "x_mean": mx, "sxx": sxx, "s": None}
    if n > 2:
        fit["s"] = math.sqrt(sum((y - c - m * x) ** 2 for x, y in zip(xs, ys)) / (n - 2))
    return fit


def slope(xs: list[float], ys: list[float]) -> float | None:
    """line_fit's slope, or None with fewer than two distinct x."""
    if len(set(xs)) < 2:
        return None
    return line_fit(xs, ys)["slope"]


def evidence(run_dir: Path, particles: int, steps_run: int | None, settle_check: list[float],
             phi_at: list[float]) -> dict:
    hist = [h for h in read_history(run_dir) if h["stage"] == "settling"]
    n = particles or 1
    out: dict = {}
    for thr in settle_check:
        hit = next((h for h in hist if float(h["kinetic_energy"]) / n < thr), None)
        out[f"step_ke<{thr:g}"] = int(hit["step"]) if hit else None
        out[f"phi_ke<{thr:g}"] = float(hit["packing_density"]) if hit else None
    last = int(hist[-1]["step"]) if hist else 0
    total = steps_run or last
    for frac in phi_at:
        at = next((h for h in hist if int(h["step"]) >= frac * total), None)
        out[f"phi_at_{frac:g}"] = float(at["packing_density"]) if at else None
    tail = [h for h in hist if int(h["step"]) >= 0.8 * last] if hist else []
    phis = [float(h["packing_density"]) for h in tail]
    out["phi_change_last_20pct"] = max(phis) - min(phis) if phis else None
    rate = slope([int(h["step"]) / 1e5 for h in tail], phis)
    out["phi_rate_last_20pct"] = rate
    out["ke_translational_per_particle_end"] = (float(hist[-1]["kinetic_translational"]) / n
                                                if hist else None)
    return out


def bulk_density(summary: dict | None, r_max: float) -> float | None:
    """phi_bulk (see the module's docstring), or None without a profile or bulk bins."""
    if not summary or not summary.get("profile") or not summary.get("packing_density"):
        return None
    prof, plane = summary["profile"], summary["packing_density"].get("plane")
    dz = prof.get("dz")
    if plane is None or not dz:
        return None
    d = 2.0 * r_max
    bins = [p for z, p in zip(prof["z_lo"], prof["phi"]) if z >= d and z + dz <= plane - d]
    return sum(bins) / len(bins) if bins else None
