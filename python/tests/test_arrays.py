"""Zero-copy input (checked by pointer), conversions, and outputs that own their memory."""

import numpy as np
import pytest
from conftest import random_boxes

import mgcd


def address(a: np.ndarray) -> int:
    return a.__array_interface__["data"][0]


def test_float64_c_contiguous_is_read_in_place():
    boxes = random_boxes(3000, seed=1)
    det = mgcd.Detector()
    det.detect(boxes)
    assert det.last_input_address == address(boxes)
    # a C-contiguous row slice is still a view into the same buffer, read in place
    part = boxes[1000:2000]
    det.detect(part)
    assert det.last_input_address == address(part) == address(boxes) + 1000 * 6 * 8


def test_spheres_are_read_in_place():
    rng = np.random.default_rng(2)
    centers, radii = rng.random((500, 3)), np.full(500, 0.02)
    det = mgcd.Detector()
    det.detect_spheres(centers, radii)
    assert det.last_input_address == address(centers)


@pytest.mark.parametrize("convert", [
    lambda b: b.astype(np.float32),
    lambda b: np.asfortranarray(b),
    lambda b: np.repeat(b, 2, axis=0)[::2],          # strided rows
    lambda b: (b * 1000).astype(np.int64),
    lambda b: b.tolist(),
], ids=["float32", "fortran", "strided", "int64", "list"])
def test_other_layouts_are_converted_once(convert):
    boxes = random_boxes(2000, seed=3)
    arg = convert(boxes)
    det = mgcd.Detector()
    got = det.detect(arg)
    expected = mgcd.detect(np.array(arg, dtype=np.float64, order="C"))
    np.testing.assert_array_equal(got, expected)
    if isinstance(arg, np.ndarray):
        assert det.last_input_address != address(arg)


@pytest.mark.parametrize("bad", [
    np.zeros((4, 6), dtype=np.complex128),
    np.zeros((4, 6), dtype=bool),
    np.array([["a"] * 6] * 4),
    np.zeros((4, 6), dtype=object),
], ids=["complex", "bool", "str", "object"])
def test_non_real_dtypes_are_refused(bad):
    with pytest.raises(ValueError, match="boxes: dtype"):
        mgcd.detect(bad)


@pytest.mark.parametrize("shape", [(10,), (10, 5), (10, 6, 1), (60,)])
def test_wrong_shapes_are_refused(shape):
    with pytest.raises(ValueError, match=r"boxes: shape .* \(expected \(N, 6\)\)"):
        mgcd.detect(np.zeros(shape))


def test_pairs_own_their_memory():
    boxes = random_boxes(3000, seed=4)
    pairs = mgcd.detect(boxes)
    assert pairs.flags.owndata and pairs.base is None
    assert pairs.flags.c_contiguous and pairs.flags.writeable
    assert not np.shares_memory(pairs, boxes)
    again = mgcd.detect(boxes)  # the next call's array is a new one
    assert address(again) != address(pairs)
    np.testing.assert_array_equal(again, pairs)
    p, s = mgcd.detect(boxes, domain=(0, 0, 0, 1, 1, 1), periodic="x")
    assert p.flags.owndata and s.flags.owndata and s.base is None
