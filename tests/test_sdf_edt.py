"""The EDT behind the SDF equals scipy's bit for bit, and so does the SDF built on it."""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.perception.sdf import SignedDistanceField, scipy_edt, voxel_edt


def _masks():
    rng = np.random.default_rng(20261219)
    shapes = [(1, 7, 5), (2, 2, 2), (40, 31, 12), (64, 48, 20), (9, 130, 3)]
    for shape in shapes:
        for p in (0.002, 0.05, 0.5, 0.95):
            mask = rng.random(shape) < p
            if not mask.all():  # a distance needs a background voxel
                yield mask
    room = np.ones((60, 50, 24), bool)  # a free room in thick walls, a table, a pillar
    room[3:-3, 3:-3, 1:] = False
    room[20:35, 10:25, 1:15] = True
    room[45:50, 30:36, :] = True
    yield room
    yield ~room


@pytest.mark.parametrize("mask", list(_masks()), ids=lambda m: f"{m.shape}-{m.mean():.3f}")
def test_voxel_edt_is_scipys(mask):
    d = voxel_edt(mask)
    ref = scipy_edt(mask)
    assert d.dtype == np.float64 and d.shape == mask.shape
    assert np.array_equal(d, ref)
    # distances are square roots of whole numbers: zero exactly on the background
    assert np.all(d[~mask] == 0.0) and np.all(d[mask] >= 1.0)
    assert np.allclose(np.rint(d**2), d**2, atol=1e-6)


def test_sdf_of_a_room_matches_the_definition():
    """Free voxels: distance to the nearest occupied centre minus res / 2; occupied: minus
    (distance to the nearest free centre minus res / 2); checked by brute force."""
    rng = np.random.default_rng(7)
    mask = np.zeros((14, 12, 9), bool)
    mask[4:9, 3:7, 0:5] = True  # a block
    mask |= rng.random(mask.shape) < 0.02
    res = 0.05
    sdf = SignedDistanceField.from_occupancy(mask, np.zeros(3), res).values
    idx = np.indices(mask.shape).reshape(3, -1).T
    occ, free = idx[mask.ravel()], idx[~mask.ravel()]
    for p, m in zip(idx, mask.ravel(), strict=True):
        other = free if m else occ
        d = np.sqrt(((other - p) ** 2).sum(axis=1).min()) * res - 0.5 * res
        assert sdf[tuple(p)] == pytest.approx(-d if m else d, abs=1e-12)
