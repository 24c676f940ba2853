"""mgcd.detect and mgcd.detect_spheres against the brute-force oracle and the C++ CLI."""

import numpy as np
import pytest
from conftest import (bimodal_boxes, brute_pairs, cubes, power_law_sides, random_boxes, run_app,
                      touching)

import mgcd

METHODS = ["mgcd-single-insert", "mgcd", "nbs", "boxing", "brute"]


def workloads():
    rng = np.random.default_rng(7)
    yield "random", random_boxes(1500, seed=1)
    yield "bimodal", bimodal_boxes(60, 1500, seed=2)
    yield "powerlaw100", cubes(rng.random((2000, 3)), power_law_sides(2000, 0.002, 100, seed=3))
    yield "touching", cubes(np.array([[0, 0, 0], [1, 0, 0], [2, 0.5, 0]], float), np.ones(3))


@pytest.mark.parametrize("name,boxes", list(workloads()), ids=lambda v: v if isinstance(v, str) else "")
def test_detect_equals_brute_force(name, boxes):
    expected, _ = brute_pairs(boxes)
    for method in METHODS:
        got = mgcd.detect(boxes, method=method)
        assert got.dtype == np.int64 and got.shape[1] == 2
        np.testing.assert_array_equal(got, expected, err_msg=f"{name} {method}")


def test_detect_periodic_equals_brute_force():
    rng = np.random.default_rng(11)
    n = 1200
    # centres partly outside [0, 1) on the periodic axes: they are wrapped
    centres = rng.uniform(-0.5, 1.5, (n, 3))
    centres[:, 2] = rng.random(n)
    boxes = cubes(centres, power_law_sides(n, 0.01, 20, seed=5))
    domain = (0, 0, 0, 1, 1, 1)
    expected, shifts = brute_pairs(boxes, domain, "xy")
    for method in METHODS:
        pairs, got_shifts = mgcd.detect(boxes, domain=domain, periodic="xy", method=method)
        np.testing.assert_array_equal(pairs, expected, err_msg=method)
        np.testing.assert_array_equal(got_shifts, shifts, err_msg=method)
        assert got_shifts.dtype == np.int8


def test_detect_equals_cli(tmp_path):
    """The same pairs as mgcd-detect on the same file, open and periodic."""
    boxes_file = tmp_path / "boxes.npy"
    out = run_app("boxes", "--workload", "powerlaw", "--n", 20000, "--ratio", 50, "--seed", 4,
                  "--out", boxes_file, "--domain-out", tmp_path / "domain.txt")
    boxes = np.load(boxes_file)
    run_app("detect", "--boxes", boxes_file, "--pairs", tmp_path / "pairs.npy", "--quiet")
    np.testing.assert_array_equal(mgcd.detect(boxes), np.load(tmp_path / "pairs.npy"))
    assert out.returncode == 0

    pbox = tmp_path / "pboxes.npy"
    run_app("boxes", "--workload", "bimodal", "--n", 20000, "--seed", 9, "--periodic", "xyz",
            "--out", pbox, "--domain-out", tmp_path / "pdomain.txt")
    domain_text = (tmp_path / "pdomain.txt").read_text().strip()
    domain = [float(v) for v in domain_text.split(",")]
    run_app("detect", "--boxes", pbox, "--pairs", tmp_path / "ppairs.npy", "--domain",
            domain_text, "--periodic", "xyz", "--method", "mgcd", "--quiet")
    pairs, _ = mgcd.detect(np.load(pbox), domain=domain, periodic="xyz")
    np.testing.assert_array_equal(pairs, np.load(tmp_path / "ppairs.npy"))


def test_detector_reuse_and_threads():
    boxes = bimodal_boxes(200, 20000, seed=3)
    det = mgcd.Detector("mgcd", storage="hash")
    first = det.detect(boxes, threads=1)
    for threads in (1, 2, None):
        np.testing.assert_array_equal(det.detect(boxes, threads=threads), first)
    np.testing.assert_array_equal(mgcd.Detector(level_ratio=4.0).detect(boxes), first)
    np.testing.assert_array_equal(mgcd.Detector("mgcd", levels=[0.05]).detect(boxes), first)
    st = det.stats
    assert st["method"] == "mgcd" and st["n"] == len(boxes) and st["pairs"] == len(first)
    assert st["candidates"] >= st["pairs"] and len(st["levels"]) == 2
    assert st["seconds"]["total"] > 0


def test_empty_and_single():
    assert mgcd.detect(np.zeros((0, 6))).shape == (0, 2)
    assert mgcd.detect(np.array([[0, 0, 0, 1, 1, 1.0]])).shape == (0, 2)
    pairs, shifts = mgcd.detect(np.zeros((0, 6)), domain=(0, 0, 0, 1, 1, 1), periodic="x")
    assert pairs.shape == (0, 2) and shifts.shape == (0, 3)


def sphere_workload(n, seed, ratio=1.0, phi=0.3):
    rng = np.random.default_rng(seed)
    r = power_law_sides(n, 1.0, ratio, seed) if ratio > 1 else np.ones(n)
    length = (np.sum(4 / 3 * np.pi * r ** 3) / phi) ** (1 / 3)
    return rng.random((n, 3)) * length, r, length


@pytest.mark.parametrize("ratio", [1.0, 10.0])
def test_detect_spheres_equals_brute_force(ratio):
    centers, radii, _ = sphere_workload(1500, seed=int(ratio), ratio=ratio)
    boxes = cubes(centers, 2 * radii)
    cand, _ = brute_pairs(boxes)
    expected = cand[touching(centers, radii, cand)]
    got = mgcd.detect_spheres(centers, radii)
    np.testing.assert_array_equal(got, expected)
    assert 0 < len(got) < len(cand)  # the exact test removed some box pairs


def test_detect_spheres_periodic():
    centers, radii, length = sphere_workload(1200, seed=5, ratio=5.0)
    domain = (0, 0, 0, length, length, length)
    cand, shifts = brute_pairs(cubes(centers, 2 * radii), domain, "xyz")
    keep = touching(centers, radii, cand, shifts, [length] * 3)
    pairs, got_shifts = mgcd.detect_spheres(centers, radii, domain=domain, periodic="xyz")
    np.testing.assert_array_equal(pairs, cand[keep])
    np.testing.assert_array_equal(got_shifts, shifts[keep])
    assert np.any(got_shifts != 0)


def test_detect_spheres_equals_scipy():
    """The race's check in small: cKDTree with r = 2 r_max, filtered exactly, is the same set."""
    spatial = pytest.importorskip("scipy.spatial")
    centers, radii, _ = sphere_workload(5000, seed=8, ratio=10.0, phi=0.1)
    cand = spatial.cKDTree(centers).query_pairs(2 * radii.max(), output_type="ndarray")
    cand = cand[np.lexsort((cand[:, 1], cand[:, 0]))]
    np.testing.assert_array_equal(mgcd.detect_spheres(centers, radii),
                                  cand[touching(centers, radii, cand)])
