"""Signed distance field: brute force, gradients, CasADi agreement, windows (item 7)."""

import casadi as ca
import numpy as np
import pytest
from scipy.spatial import cKDTree

from wbmp.perception.sdf import SignedDistanceField

RES = 0.1
ORIGIN = np.array([-1.0, 0.5, 0.0])


@pytest.fixture(scope="module")
def field():
    rng = np.random.default_rng(4)
    mask = np.zeros((40, 30, 20), bool)
    for _ in range(6):
        lo = rng.integers(0, [34, 24, 14])
        mask[tuple(slice(a, a + s) for a, s in zip(lo, rng.integers(2, 7, 3), strict=True))] = True
    return mask, SignedDistanceField.from_occupancy(mask, ORIGIN, RES)


def centres(idx):
    return ORIGIN + (np.asarray(idx) + 0.5) * RES


def test_voxel_centres_match_brute_force_exactly(field):
    mask, sdf = field
    occ, free = centres(np.argwhere(mask)), centres(np.argwhere(~mask))
    all_idx = np.argwhere(np.ones_like(mask))
    p = centres(all_idx)
    d_out = cKDTree(occ).query(p)[0] - RES / 2
    d_in = cKDTree(free).query(p)[0] - RES / 2
    expect = np.where(mask.reshape(-1), -d_in, d_out)
    assert np.allclose(sdf.query(p), expect, atol=1e-9)
    # a free voxel sharing a face with an obstacle is half a voxel from its surface
    assert np.isclose(np.min(sdf.values[~mask]), RES / 2)


def test_random_points_within_one_voxel_of_brute_force(field):
    mask, sdf = field
    rng = np.random.default_rng(0)
    lo, hi = ORIGIN + RES / 2, ORIGIN + (np.array(mask.shape) - 0.5) * RES
    p = rng.uniform(lo, hi, size=(3000, 3))
    inside = mask[tuple(np.floor((p - ORIGIN) / RES).astype(int).T)]
    occ, free = centres(np.argwhere(mask)), centres(np.argwhere(~mask))
    brute = np.where(
        inside, -(cKDTree(free).query(p)[0] - RES / 2), cKDTree(occ).query(p)[0] - RES / 2
    )
    err = np.abs(sdf.query(p) - brute)
    assert err.max() <= RES
    assert np.all(sdf.query(p)[~inside] > -RES / 2)


def test_gradient_equals_finite_differences(field):
    _, sdf = field
    rng = np.random.default_rng(1)
    p = rng.uniform(ORIGIN + 0.1, ORIGIN + [3.8, 2.8, 1.8], size=(500, 3))
    frac = ((p - ORIGIN) / RES - 0.5) % 1.0
    p = p[np.all((frac > 1e-3) & (frac < 1 - 1e-3), axis=1)]  # trilinear is smooth inside cells
    _, g = sdf.query_with_gradient(p)
    h = 1e-6
    fd = np.stack(
        [(sdf.query(p + h * e) - sdf.query(p - h * e)) / (2 * h) for e in np.eye(3)], axis=1
    )
    assert np.allclose(g, fd, atol=1e-6)


def test_gradient_is_radial_away_from_the_medial_axis():
    res = 0.05
    n = 60
    c = np.array([1.5, 1.5, 1.5])
    ax = (np.arange(n) + 0.5) * res
    X, Y, Z = np.meshgrid(ax, ax, ax, indexing="ij")
    mask = (X - c[0]) ** 2 + (Y - c[1]) ** 2 + (Z - c[2]) ** 2 <= 0.4**2
    sdf = SignedDistanceField.from_occupancy(mask, np.zeros(3), res)
    rng = np.random.default_rng(2)
    dirs = rng.normal(size=(300, 3))
    dirs /= np.linalg.norm(dirs, axis=1)[:, None]
    r = rng.uniform(0.6, 1.3, 300)
    p = c + dirs * r[:, None]
    v, g = sdf.query_with_gradient(p)
    assert np.allclose(v, r - 0.4, atol=res)
    cosang = np.sum(g * dirs, axis=1) / np.linalg.norm(g, axis=1)
    assert np.all(cosang > 0.95)
    assert np.allclose(np.linalg.norm(g, axis=1), 1.0, atol=0.15)


def test_casadi_interpolant_agrees_with_numpy(field):
    _, sdf = field
    lo, hi = ORIGIN + [0.7, 0.4, 0.3], ORIGIN + [2.9, 2.2, 1.5]
    f = sdf.casadi_interpolant(lo, hi)
    x = ca.MX.sym("x", 3)
    vg = ca.Function("vg", [x], [f(x), ca.jacobian(f(x), x)])
    rng = np.random.default_rng(3)
    p = rng.uniform(lo, hi, size=(300, 3))
    v, g = sdf.query_with_gradient(p)
    out = [vg(pi) for pi in p]
    vc = np.array([float(o[0]) for o in out])
    gc = np.array([np.array(o[1]).ravel() for o in out])
    assert np.abs(vc - v).max() < 1e-9
    frac = ((p - ORIGIN) / RES - 0.5) % 1.0
    smooth = np.all((frac > 1e-6) & (frac < 1 - 1e-6), axis=1)
    assert np.abs(gc[smooth] - g[smooth]).max() < 1e-9
    # vectorised evaluation through a mapped function gives the same numbers
    fm = f.map(len(p))
    assert np.abs(np.array(fm(p.T)).ravel() - v).max() < 1e-9


def test_crop_matches_full_field_and_edge_cases(field):
    _, sdf = field
    lo, hi = ORIGIN + [1.0, 1.0, 0.5], ORIGIN + [2.0, 2.0, 1.0]
    sub = sdf.crop(lo, hi)
    assert np.prod(sub.shape) < np.prod(sdf.shape) / 10
    p = np.random.default_rng(5).uniform(lo, hi, size=(200, 3))
    assert np.allclose(sub.query(p), sdf.query(p), atol=1e-12)
    empty = SignedDistanceField.from_occupancy(np.zeros((4, 4, 4), bool), np.zeros(3), 0.1)
    full = SignedDistanceField.from_occupancy(np.ones((4, 4, 4), bool), np.zeros(3), 0.1)
    assert np.all(empty.values > 0.5) and np.all(full.values < -0.5)


@pytest.mark.parametrize("radius, shell", [(6.0, 1.5), (7.0, None), (14.0, None)])
def test_inside_distances_equal_the_full_transform_shells_and_solids(radius, shell):
    """A thin shell (the truncated inside transform), a 7-voxel ball (its second reach) and a
    14-voxel ball (the full 3-D transform) give scipy's exact signed distances bit for bit."""
    from scipy import ndimage

    from wbmp.perception.column_sdf import column_types

    idx = np.indices((40, 36, 34)).transpose(1, 2, 3, 0)
    r = np.linalg.norm(idx - [19.3, 17.6, 16.2], axis=-1)
    mask = r <= radius if shell is None else (r <= radius) & (r > radius - shell)
    mask |= np.linalg.norm(idx - [4.0, 30.0, 5.0], axis=-1) <= 2.5  # a second, small blob
    mask |= np.random.default_rng(1).random(mask.shape) < 0.002  # specks: not column-typed
    assert column_types(mask) is None  # so the 3-D path is the one tested
    res = 0.05
    ref = ndimage.distance_transform_edt(~mask) - ndimage.distance_transform_edt(mask)
    ref *= res
    ref -= np.where(mask, -0.5 * res, 0.5 * res)
    got = SignedDistanceField.from_occupancy(mask, np.zeros(3), res).values
    assert np.array_equal(got, ref)
    depth = ndimage.distance_transform_edt(mask).max()
    assert depth > {6.0: 1.0, 7.0: 3.0, 14.0: 11.0}[radius]  # each path is taken


def test_a_field_updated_in_place_is_queried_current():
    """A run updates the SDF's samples in place (perception.incremental): the queries read
    the samples as they are now, not a copy taken earlier."""
    rng = np.random.default_rng(11)
    values = rng.normal(size=(12, 10, 8))
    sdf = SignedDistanceField(values, np.zeros(3), 0.1)
    pts = rng.uniform(0.05, 0.65, (200, 3))
    before = sdf.query(pts)
    sdf.values[3:9, 2:7, 1:6] += 0.5
    v, g = sdf.query_with_gradient(pts)
    fresh = SignedDistanceField(sdf.values.copy(), np.zeros(3), 0.1)
    v2, g2 = fresh.query_with_gradient(pts)
    assert np.array_equal(v, v2) and np.array_equal(g, g2)
    assert np.abs(v - before).max() > 0.1  # the update reached the queried cells
