"""Projective frame fusion (hits, misses, shadow) and the truncated EDT behind the SDF update."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics, KinectNoise, backproject
from wbmp.perception.incremental import MapFusion
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box
from wbmp.perception.projective import apply_frame, frame_voxels
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.simulate import render_depth
from wbmp.perception.truncated_edt import truncated_sq_edt
from wbmp.perception.world_map import sdf_mask
from wbmp.problem import Problem
from wbmp.transforms import make_transform

R_LOOK_X = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]]).astype(float)
INTR = KinectIntrinsics()
CAM = make_transform(R_LOOK_X, [0.5, 3.0, 1.0])
WALL = Box([0.1, 6, 2], make_transform(None, [4.0, 3.0, 1.0]))  # faces x = 3.95
BOX = Box([0.4, 0.6, 0.6], make_transform(None, [2.52, 3.01, 1.01]))  # seen face x = 2.32
BOX_LO, BOX_HI = np.array([2.32, 2.71, 0.71]), np.array([2.72, 3.31, 1.31])


def _grid():
    return OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], 0.05)  # all unknown (log-odds 0)


def _box_surface_distance(p, lo, hi):
    """Distance (N,) m from points (N, 3) to the surface of the axis-aligned box [lo, hi]."""
    out = np.maximum(lo - p, 0) + np.maximum(p - hi, 0)
    outside = np.linalg.norm(out, axis=1)
    inside = np.minimum(p - lo, hi - p).min(axis=1)
    return np.where((out > 0).any(axis=1), outside, inside)


def _reference_shadow(grid, depth, T, depth_m, floor_height, stride=2):
    """Ray-marched shadow (the earlier implementation): voxels up to ``depth_m`` behind each return
    (every ``stride``-th pixel, half-voxel steps) raised to ``l_occ + 0.01``."""
    sub = np.zeros_like(depth)
    sub[::stride, ::stride] = depth[::stride, ::stride]
    pts = backproject(sub, INTR, T)
    pts = pts[pts[:, 2] >= floor_height]
    o = T[:3, 3]
    u = (pts - o) / np.linalg.norm(pts - o, axis=1)[:, None]
    step = 0.5 * grid.resolution
    flat = []
    for k in np.arange(1, int(np.ceil(depth_m / step)) + 1) * step:
        q = pts + k * u
        flat.append(grid.flat_index(q[q[:, 2] >= floor_height])[0])
    flat = np.unique(np.concatenate(flat))
    lo = grid.logodds.reshape(-1)
    lo[flat] = np.maximum(lo[flat], np.float32(grid.l_occ + 0.01))


def test_a_box_is_occupied_at_its_seen_face_free_in_front_and_unchanged_behind():
    depth = render_depth([WALL, BOX], CAM, INTR, floor=True)
    grid = _grid()
    apply_frame(grid, frame_voxels(grid, depth, INTR, CAM, floor_height=0.05))
    state = grid.state()
    # every point of the seen face (5 mm inset) lies in an occupied voxel
    ys, zs = np.meshgrid(np.arange(2.715, 3.31, 0.01), np.arange(0.715, 1.31, 0.01))
    face = np.column_stack([np.full(ys.size, 2.32), ys.ravel(), zs.ravel()])
    flat, ok = grid.flat_index(face)
    assert ok.all() and (state.reshape(-1)[flat] == 1).all()
    # every occupied voxel holds a true surface: its centre is within half a voxel
    # diagonal of the box or the wall
    occ = grid.centres(np.argwhere(state == 1))
    half_diag = 0.5 * np.sqrt(3) * grid.resolution + 1e-9
    d_box = _box_surface_distance(occ, BOX_LO, BOX_HI)
    d_wall = _box_surface_distance(occ, np.array([3.95, 0, 0]), np.array([4.05, 6, 2]))
    assert len(occ) > 1000 and (np.minimum(d_box, d_wall) <= half_diag).all()
    # free between camera and box: rays to the face points, from 0.3 m to two voxels short
    s = np.linspace(0.3, (2.32 - 0.5) - 0.1, 40) / (2.32 - 0.5)
    ray_pts = CAM[:3, 3] + (face[::7, None, :] - CAM[:3, 3]) * s[None, :, None]
    flat, ok = grid.flat_index(ray_pts.reshape(-1, 3))
    assert ok.all() and (state.reshape(-1)[flat] == 0).all()
    # behind the face (one voxel and more inside the box, and the box's shadow on the
    # wall side) nothing changed
    idx = np.argwhere(np.ones(grid.shape, bool))
    c = grid.centres(idx)
    inner = np.all((c > BOX_LO + [0.05, 0.05, 0.05]) & (c < BOX_HI - [0.0, 0.05, 0.05]), axis=1)
    behind = (
        (c[:, 0] > 2.8)
        & (c[:, 0] < 3.85)
        & (np.abs(c[:, 1] - 3.01) < 0.2)
        & (np.abs(c[:, 2] - 1.01) < 0.2)
    )
    lo = grid.logodds.reshape(-1)
    assert inner.sum() > 300 and (lo[inner] == 0).all()
    assert behind.sum() > 300 and (lo[behind] == 0).all()


def test_shadow_marks_the_box_interior_up_to_the_shadow_depth_only():
    depth = render_depth([WALL, BOX], CAM, INTR, floor=True)
    grid = _grid()
    apply_frame(grid, frame_voxels(grid, depth, INTR, CAM, floor_height=0.05, shadow=0.2))
    c = grid.centres(np.argwhere(np.ones(grid.shape, bool)))
    core = np.all((c[:, 1:] > BOX_LO[1:] + 0.1) & (c[:, 1:] < BOX_HI[1:] - 0.1), axis=1)
    state = grid.state().reshape(-1)
    x = c[:, 0]
    # along the ray the shadow is 0.2 m deep; near the image centre that is ~0.2 m in x
    assert (state[core & (x > 2.35) & (x < 2.5)] == 1).all()
    assert (grid.logodds.reshape(-1)[core & (x > 2.6) & (x < 2.72)] == 0).all()


def test_misses_and_hits_equal_the_occupancy_grid_ray_casting_and_shadow_agrees():
    """Without shadow the log-odds equal OccupancyGrid.integrate_depth_raycast (float64 hits,
    misses on one whole frustum box) except for float32 rounding at pixel borders (<= 1e-4 of
    the voxels); with shadow the states agree with the ray-marched reference on >= 98.5 % of
    the voxels either touches (99.1 % when written) and the occupied voxels are within 3 %."""
    rng_T = [CAM, make_transform(R_LOOK_X @ _yaw(0.3), [0.7, 2.6, 1.1])]
    ref, new = _grid(), _grid()
    for k, T in enumerate(rng_T):
        depth = render_depth([WALL, BOX], T, INTR, noise=KinectNoise(), seed=k, floor=True)
        ref.integrate_depth_raycast(depth, INTR, T, floor_height=0.05)
        apply_frame(new, frame_voxels(new, depth, INTR, T, floor_height=0.05))
    differ = new.logodds != ref.logodds
    assert differ.mean() <= 1e-4 and (ref.logodds != 0).sum() > 50_000
    ref, new = _grid(), _grid()
    for k, T in enumerate(rng_T):
        depth = render_depth([WALL, BOX], T, INTR, noise=KinectNoise(), seed=k, floor=True)
        _reference_shadow(ref, depth, T, 0.4, 0.05)
        ref.integrate_depth_raycast(depth, INTR, T, floor_height=0.05)
        apply_frame(new, frame_voxels(new, depth, INTR, T, floor_height=0.05, shadow=0.4))
    touched = (ref.logodds != 0) | (new.logodds != 0)
    agree = (ref.state() == new.state())[touched].mean()
    occ_ref, occ_new = (ref.state() == 1).sum(), (new.state() == 1).sum()
    assert agree >= 0.985, agree
    assert 0.97 * occ_ref <= occ_new <= 1.01 * occ_ref


def _yaw(a):
    """Rotation about the optical frame's vertical axis (y down) by ``a`` rad."""
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def test_truncated_sq_edt_equals_brute_force_on_a_sub_box():
    rng = np.random.default_rng(7)
    feat = rng.random((26, 22, 18)) < 0.004
    feat[3, 4, 5] = True
    lo, hi, r = np.array([4, 3, 2]), np.array([20, 19, 15]), 5
    got = truncated_sq_edt(feat, lo, hi, r).astype(int)
    q = np.argwhere(np.ones(tuple(hi - lo), bool)) + lo
    d, _ = cKDTree(np.argwhere(feat)).query(q)
    d2 = np.rint(d**2).astype(int).reshape(got.shape)
    exact = d2 <= r * r
    np.testing.assert_array_equal(got[exact], d2[exact])
    assert (got[~exact] == r * r + 1).all() and (~exact).any() and exact.any()


def test_fused_frames_give_the_full_rebuild_sdf_and_the_same_result_twice():
    problem = Problem.from_dict(
        {
            "start": {"base": [1.0, 2.0, 0.0]},
            "goal": {"base": [4.0, 2.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [5, 4, 2]], "sensing": {"mode": "exact"}},
        }
    )
    box = Box([0.4, 0.5, 0.7], make_transform(None, [2.6, 2.1, 0.35]))
    poses = [
        make_transform(R_LOOK_X @ _yaw(a), [0.6 + 0.3 * k, 2.0 - 0.2 * k, 1.2])
        for k, a in enumerate((0.0, 0.25, -0.2, 0.1))
    ]
    worlds = []
    for _ in range(2):
        world = build_world(problem)
        fusion = MapFusion(world)
        for k, T in enumerate(poses):
            depth = render_depth([box], T, INTR, noise=KinectNoise(), seed=k, floor=True)
            fusion.integrate(depth, T, shadow=0.4)
        worlds.append(world)
    a, b = worlds
    np.testing.assert_array_equal(a.grid.logodds, b.grid.logodds)
    np.testing.assert_array_equal(a.sdf.values, b.sdf.values)
    full = SignedDistanceField.from_occupancy(sdf_mask(a.grid, "free"), np.zeros(3), 0.05)
    np.testing.assert_array_equal(a.sdf.values, np.clip(full.values, -0.3, 0.3))
    assert a.sdf.query(np.array([[2.6, 2.1, 0.35]]))[0] < -0.05  # the box is in the map
