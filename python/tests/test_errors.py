"""Bad input: a clear ValueError naming the problem (and the box or sphere)."""

import numpy as np
import pytest
from conftest import random_boxes

import mgcd


def test_nan_box_names_index():
    boxes = random_boxes(100, seed=1)
    boxes[37, 4] = np.nan
    with pytest.raises(ValueError, match=r"\b37\b"):
        mgcd.detect(boxes)


def test_inverted_box_names_index():
    boxes = random_boxes(100, seed=1)
    boxes[12, 0] = boxes[12, 3] + 1.0
    for method in ("mgcd", "mgcd-single-insert", "nbs", "boxing", "brute"):
        with pytest.raises(ValueError, match=r"\b12\b"):
            mgcd.detect(boxes, method=method)


def test_infinite_box():
    boxes = random_boxes(10, seed=1)
    boxes[3, 5] = np.inf
    with pytest.raises(ValueError, match=r"\b3\b"):
        mgcd.detect(boxes)


def test_box_too_large_for_period():
    boxes = np.array([[0, 0, 0, 0.6, 0.1, 0.1], [0.5, 0.5, 0.5, 0.6, 0.6, 0.6]])
    with pytest.raises(ValueError, match="half"):
        mgcd.detect(boxes, domain=(0, 0, 0, 1, 1, 1), periodic="x")


def test_bad_arguments():
    boxes = random_boxes(10, seed=1)
    with pytest.raises(ValueError, match="method: 'kd-tree' is unknown"):
        mgcd.detect(boxes, method="kd-tree")
    with pytest.raises(ValueError, match="periodic axes need a domain"):
        mgcd.detect(boxes, periodic="x")
    with pytest.raises(ValueError, match="periodic"):
        mgcd.detect(boxes, domain=(0, 0, 0, 1, 1, 1), periodic="xw")
    with pytest.raises(ValueError, match="domain: expected six numbers"):
        mgcd.detect(boxes, domain=(0, 0, 1))
    with pytest.raises(ValueError, match="domain: axis y"):
        mgcd.detect(boxes, domain=(0, 1, 0, 1, 0, 1))
    with pytest.raises(ValueError, match="periodic axis z needs min < max"):
        mgcd.detect(boxes, domain=(0, 0, 0, 1, 1, 0), periodic="z")
    with pytest.raises(ValueError, match="threads: 0"):
        mgcd.detect(boxes, threads=0)
    with pytest.raises(ValueError, match="storage: 'tree'"):
        mgcd.Detector(storage="tree")
    with pytest.raises(ValueError, match="level_ratio"):
        mgcd.Detector(level_ratio=0.5)
    with pytest.raises(ValueError, match="levels"):
        mgcd.Detector(levels=[0.1, 0.2])
    # the domain as (lo, hi) works
    assert mgcd.detect(boxes, domain=((0, 0, 0), (1, 1, 1))).shape[1] == 2


def test_sphere_errors_name_the_sphere():
    rng = np.random.default_rng(1)
    centers, radii = rng.random((50, 3)), np.full(50, 0.05)
    radii[9] = -0.1
    with pytest.raises(ValueError, match=r"sphere 9: .*radius -0.1"):
        mgcd.detect_spheres(centers, radii)
    radii[9] = 0.05
    centers[4, 1] = np.nan
    with pytest.raises(ValueError, match="sphere 4"):
        mgcd.detect_spheres(centers, radii)
    with pytest.raises(ValueError, match="radii: 49 values for 50 centers"):
        mgcd.detect_spheres(centers, radii[:49])
    with pytest.raises(ValueError, match=r"centers: shape \(50, 2\)"):
        mgcd.detect_spheres(centers[:, :2], radii)


def test_scenario_errors_name_the_key(tmp_path):
    with pytest.raises(ValueError, match=r"material\.k_m: unknown key"):
        mgcd.Scenario.from_dict({"species": [{"radius": 0.05, "count": 10}],
                                 "material": {"k_m": 1.0}})
    with pytest.raises(ValueError, match=r"run\.total_steps"):
        mgcd.Scenario.from_dict({"species": [{"radius": 0.05, "count": 10}],
                                 "run": {"total_steps": 3e5}})
    bad = tmp_path / "bad.toml"
    bad.write_text("[[species]]\nradius = -1\ncount = 3\n")
    with pytest.raises(ValueError, match="bad.toml"):
        mgcd.Scenario.load(bad)
    with pytest.raises(FileNotFoundError, match="missing.toml"):
        mgcd.Scenario.load(tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="unsupported type"):
        mgcd.Scenario.from_dict({"seed": {1, 2}})
