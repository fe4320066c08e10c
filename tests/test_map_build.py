"""The map stage's fast paths equal brute force: voxelisation, the verifier's voxel mesh, the SDF.

Checked against independent computations: the inside test of every voxel
centre against every primitive, point-to-cube distances in numpy, and scipy's
3-D Euclidean distance transform.
"""

from __future__ import annotations

import coal
import numpy as np
from scipy import ndimage

from wbmp.perception.column_sdf import column_types
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box, Cylinder, Sphere, inside_any
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.world_map import voxelise
from wbmp.planning.verify.coal_check import voxel_mesh

RES = 0.05


def _pose(x, y, z, yaw=0.0, tilt=0.0):
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    ct, st = np.cos(tilt), np.sin(tilt)
    Rx = np.array([[1.0, 0, 0], [0, ct, -st], [0, st, ct]])
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = Rz @ Rx, [x, y, z]
    return T


def _room(rng):
    """Random furniture: upright boxes and cylinders at any yaw, a tilted box, a sphere."""
    prims = [Box(size=[3.0, 0.1, 1.5], T=_pose(1.5, 0.05, 0.75))]
    for _ in range(6):
        x, y = rng.uniform(0.3, 2.7, 2)
        yaw = rng.uniform(-np.pi, np.pi)
        size = rng.uniform(0.08, 0.9, 3)
        prims.append(Box(size=size, T=_pose(x, y, size[2] / 2 + rng.uniform(0, 0.3), yaw)))
    prims.append(Cylinder(0.17, 0.9, T=_pose(2.2, 1.7, 0.45, 0.3)))
    prims.append(Box(size=[0.5, 0.3, 0.2], T=_pose(1.0, 2.0, 1.0, 0.4, 0.5)))
    prims.append(Sphere(0.23, T=_pose(0.6, 0.6, 1.2)))
    return prims


def test_voxelise_equals_every_centre_tested():
    rng = np.random.default_rng(0)
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [3.0, 2.5, 1.5]], RES)
    prims = _room(rng)
    got = voxelise(grid, prims)
    X, Y, Z = np.meshgrid(*(grid.axis_centres(a) for a in range(3)), indexing="ij")
    ref = inside_any(prims, np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)).reshape(X.shape)
    assert got.sum() > 1000
    np.testing.assert_array_equal(got, ref)


def test_voxel_mesh_distances_equal_the_distance_to_the_cubes():
    """coal's distance from points to the mesh = the distance to the nearest occupied cube."""
    rng = np.random.default_rng(1)
    mask = np.zeros((24, 20, 16), bool)
    mask[3:9, 4:15, 0:10] = True
    mask[14:16, :, :] = True  # a wall across the grid
    mask[18:22, 6:9, 5:7] = True
    mask[rng.integers(0, 24, 30), rng.integers(0, 20, 30), rng.integers(0, 16, 30)] = True
    origin = np.array([0.3, -0.2, 0.0])
    mesh = voxel_mesh(mask, origin, RES)
    lo = origin + np.argwhere(mask) * RES  # cube corners
    free = np.argwhere(~mask)
    pts = (
        origin
        + (free[rng.choice(len(free), 200, replace=False)] + rng.uniform(0, 1, (200, 3))) * RES
    )
    probe = coal.Sphere(1e-9)
    for p in pts:
        gap = np.maximum(np.maximum(lo - p, p - (lo + RES)), 0.0)
        ref = np.linalg.norm(gap, axis=1).min()
        res = coal.DistanceResult()
        tf = coal.Transform3s(np.eye(3), p)
        d = coal.distance(probe, tf, mesh, coal.Transform3s(), coal.DistanceRequest(), res)
        assert abs(d - ref) < 1e-6, (p, d, ref)


def test_sdf_of_a_furnished_room_equals_scipy_edt():
    rng = np.random.default_rng(2)
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [3.0, 2.5, 1.5]], RES)
    upright = [p for p in _room(rng) if p.T[2, 2] == 1.0 and not isinstance(p, Sphere)]
    mask = voxelise(grid, upright)
    assert column_types(mask) is not None  # the 2-D column path
    sdf = SignedDistanceField.from_occupancy(mask, grid.origin, RES)
    out = ndimage.distance_transform_edt(~mask)
    inside = ndimage.distance_transform_edt(mask)
    ref = np.where(mask, -inside * RES + 0.5 * RES, out * RES - 0.5 * RES)
    np.testing.assert_array_equal(sdf.values, ref)
