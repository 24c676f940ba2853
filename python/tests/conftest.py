"""Shared by the mgcd Python tests: the app binaries, seeded workloads and brute-force oracles."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import mgcd


def app(name: str) -> str:
    """The path of an app binary of the build tree (from the environment ctest sets)."""
    path = os.environ.get(f"MGCD_{name.upper()}_EXE", "")
    if not path or not Path(path).is_file():
        pytest.skip(f"MGCD_{name.upper()}_EXE not set: run under ctest")
    return path


def run_app(name: str, *args, check=True) -> subprocess.CompletedProcess:
    return subprocess.run([app(name), *map(str, args)], capture_output=True, text=True,
                          check=check, timeout=120)


def cubes(centres: np.ndarray, sides: np.ndarray) -> np.ndarray:
    """(N, 6) boxes of the given centres and sides."""
    h = 0.5 * np.asarray(sides, dtype=np.float64)[:, None]
    return np.ascontiguousarray(np.hstack([centres - h, centres + h]))


def random_boxes(n: int, seed: int, size=(0.01, 0.06)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return cubes(rng.random((n, 3)), rng.uniform(*size, n))


def bimodal_boxes(n_big: int, n_small: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    sides = np.concatenate([np.full(n_big, 0.1), np.full(n_small, 0.01)])
    rng.shuffle(sides)
    return cubes(rng.random((n_big + n_small, 3)), sides)


def power_law_sides(n: int, s_min: float, ratio: float, seed: int) -> np.ndarray:
    """n(s) ~ s^-3 on [s_min, ratio s_min] (inverse CDF)."""
    u = np.random.default_rng(seed).random(n)
    a, b = s_min ** -2.0, (ratio * s_min) ** -2.0
    return (a - u * (a - b)) ** -0.5


def brute_pairs(boxes: np.ndarray, domain=None, periodic: str = ""):
    """Every overlapping pair (i < j) by testing all of them, with minimum-image shifts."""
    n = len(boxes)
    lo, hi = boxes[:, :3], boxes[:, 3:]
    out_i, out_j, out_s = [], [], []
    period = np.zeros(3)
    if periodic:
        d = np.asarray(domain, dtype=np.float64).reshape(6)
        for a in periodic:
            k = "xyz".index(a)
            period[k] = d[3 + k] - d[k]
    centre = 0.5 * (lo + hi)
    for i in range(n - 1):
        j = np.arange(i + 1, n)
        shift = np.zeros((len(j), 3))
        for k in range(3):
            if period[k] > 0:
                # j's image nearest to i
                shift[:, k] = np.round((centre[i, k] - centre[j, k]) / period[k])
        jl = lo[j] + shift * period
        jh = hi[j] + shift * period
        ok = np.all((jl <= hi[i]) & (lo[i] <= jh), axis=1)
        out_i.append(np.full(ok.sum(), i))
        out_j.append(j[ok])
        out_s.append(shift[ok])
    if not out_i:
        return np.zeros((0, 2), np.int64), np.zeros((0, 3), np.int8)
    pairs = np.column_stack([np.concatenate(out_i), np.concatenate(out_j)]).astype(np.int64)
    return pairs, np.concatenate(out_s).astype(np.int8)


def touching(centers, radii, pairs, shifts=None, period=None):
    """The exact sphere test of each pair, written as mgcd writes it (no fused multiply-add)."""
    ci, cj = centers[pairs[:, 0]], centers[pairs[:, 1]]
    if shifts is not None:
        cj = cj + shifts * np.asarray(period)
    d = ci - cj
    reach = radii[pairs[:, 0]] + radii[pairs[:, 1]]
    return d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2] <= reach * reach


TINY_SCENARIO = """seed = 3
[[species]]
radius = 0.05
count = 300
[run]
growing_steps = 4000
total_steps = 6000
[measure]
below_top = 0.1
[output]
frame_interval = 1000
checkpoint_interval = 0
progress_interval = 0
"""


@pytest.fixture
def tiny_scenario_file(tmp_path) -> Path:
    p = tmp_path / "tiny.toml"
    p.write_text(TINY_SCENARIO)
    return p


@pytest.fixture
def tiny_scenario(tiny_scenario_file) -> mgcd.Scenario:
    return mgcd.Scenario.load(tiny_scenario_file)
