"""The base costmap's field queries against independent computations."""

import numpy as np

from wbmp.perception.costmap import BaseCostmap, footprint_clearance
from wbmp.robot import load_robot

RES = 0.05


def _costmap(seed=0):
    rng = np.random.default_rng(seed)
    blocked = rng.random((60, 45)) < 0.08
    return BaseCostmap.from_blocked(blocked, np.array([1.0, -2.0]), RES)


def _bilinear(cm, x, y):
    """Textbook bilinear interpolation of the cell-centre values at one point inside the
    band of cell centres, m."""
    gx = (x - cm.origin[0]) / RES - 0.5
    gy = (y - cm.origin[1]) / RES - 0.5
    i, j = int(np.floor(gx)), int(np.floor(gy))
    fx, fy = gx - i, gy - j
    d = cm.dist
    return (
        (1 - fx) * (1 - fy) * d[i, j]
        + fx * (1 - fy) * d[i + 1, j]
        + (1 - fx) * fy * d[i, j + 1]
        + fx * fy * d[i + 1, j + 1]
    )


def test_query_is_bilinear_in_the_map_and_falls_off_outside_it():
    cm = _costmap()
    rng = np.random.default_rng(1)
    nx, ny = cm.shape
    lo = cm.origin + 0.5 * RES
    hi = cm.origin + (np.array([nx, ny]) - 0.5) * RES
    xy = rng.uniform(lo, hi, (500, 2))
    want = np.array([_bilinear(cm, x, y) for x, y in xy])
    assert np.allclose(cm.query(xy), want, atol=1e-12)
    # outside the band of centres: the nearest centre's value minus the distance to it
    out = np.array([[lo[0] - 0.3, lo[1] + 0.4], [hi[0] + 0.2, hi[1] + 0.1]])
    near = np.clip(out, lo, hi)
    want = cm.query(near) - np.linalg.norm(out - near, axis=1)
    assert np.allclose(cm.query(out), want, atol=1e-9)


def test_query_equals_the_value_of_query_with_gradient_exactly():
    cm = _costmap(2)
    xy = np.random.default_rng(3).uniform([-1.0, -4.0], [5.0, 2.0], (5000, 2))
    v, _ = cm.query_with_gradient(xy)
    assert np.array_equal(cm.query(xy), v)


def test_footprint_clearance_is_the_smallest_circle_distance():
    cm = _costmap(4)
    circles = load_robot("robuter_ulm").footprint_circles
    rng = np.random.default_rng(5)
    poses = np.c_[rng.uniform(1.5, 3.5, 50), rng.uniform(-1.5, -0.3, 50), rng.uniform(-4, 4, 50)]
    got = footprint_clearance(cm, circles, poses)
    for pose, g in zip(poses, got, strict=True):
        c, s = np.cos(pose[2]), np.sin(pose[2])
        pts = pose[:2] + circles[:, :2] @ np.array([[c, s], [-s, c]])
        assert np.isclose(g, (cm.query(pts) - circles[:, 2]).min(), atol=1e-12)
