"""Kinect camera model, noise model, simulated depth (issue 3, items 1 and 3)."""

import numpy as np
import pytest

from wbmp.perception.camera import (
    KinectIntrinsics,
    KinectNoise,
    backproject,
    project,
    register_depth_to_colour,
)
from wbmp.perception.primitives import Box, Cylinder, Sphere, ray_cast
from wbmp.perception.simulate import render_depth
from wbmp.transforms import make_transform, rot_x, rot_z

INTR = KinectIntrinsics()
# optical frame looking along world +x from (0, 0, 1): x_c = -y_w, y_c = -z_w, z_c = x_w
R_LOOK_X = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]]).astype(float)
T_CAM = make_transform(R_LOOK_X, [0.0, 0.0, 1.0])


def box_distance(box, pts):
    """Signed distance (N,) of world points to a box surface."""
    p = (pts - box.T[:3, 3]) @ box.T[:3, :3]
    q = np.abs(p) - box.size / 2
    return np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)


def test_plane_at_2m_backprojects_to_2m():
    wall = Box([0.2, 20, 20], make_transform(None, [2.1, 0, 1]))
    depth = render_depth([wall], make_transform(R_LOOK_X, [0, 0, 1]), INTR, floor=False)
    assert (depth > 0).all()
    pts = backproject(depth, INTR)  # optical frame
    assert np.abs(pts[:, 2] - 2.0).max() < 1e-3
    world = backproject(depth, INTR, T_CAM)
    assert np.abs(world[:, 0] - 2.0).max() < 1e-3


def test_box_faces_within_noise_bounds():
    box = Box([0.6, 0.8, 0.5], make_transform(rot_z(0.4) @ rot_x(0.2), [2.5, 0.2, 0.9]))
    clean = render_depth([box], T_CAM, INTR, floor=False)
    noisy = render_depth([box], T_CAM, INTR, floor=False, noise=KinectNoise(), seed=3)
    seen = clean > 0
    assert seen.sum() > 5000
    assert np.abs(box_distance(box, backproject(clean, INTR, T_CAM))).max() < 1e-6
    both = seen & (noisy > 0)
    assert both.sum() > 0.99 * seen.sum()
    err = np.abs(noisy[both] - clean[both])
    assert np.all(err <= KinectNoise().max_error(clean[both]))
    assert err.mean() > 1e-3  # the noise is really there
    # back-projected noisy points lie within the depth bound of a box face
    pts = backproject(np.where(both, noisy, 0), INTR, T_CAM)
    ray_scale = np.linalg.norm(
        backproject(np.where(both, 1.0, 0.0), INTR.replace(min_range=0.5)), axis=1
    )
    bound = KinectNoise().max_error(clean[both]) * ray_scale
    assert np.all(np.abs(box_distance(box, pts)) <= bound + 1e-9)


def test_noise_sigma_grows_with_z_squared():
    noise = KinectNoise(quantise=False)
    rng = np.random.default_rng(0)
    for z in (1.0, 2.0, 4.0):
        d = noise.apply(np.full((200, 200), z), rng)
        assert np.std(d) == pytest.approx(noise.sigma_z(z), rel=0.05)
    assert noise.sigma_z(4.0) / noise.sigma_z(1.0) == pytest.approx(16.0)
    q = KinectNoise(sigma_d=0.0)  # pure disparity quantisation: few distinct depths
    levels = np.unique(q.apply(np.linspace(3.0, 3.1, 1000)[None, :], rng))
    assert 3 <= len(levels) <= 6
    assert np.diff(levels) == pytest.approx(q.c1 * 3.05**2, rel=0.05)  # step c1 Z^2


def test_range_limits_and_primitives_agree_with_ray_cast():
    prims = [
        Sphere(0.3, make_transform(None, [2.0, 0.5, 1.0])),
        Cylinder(0.2, 1.0, make_transform(None, [3.0, -0.5, 0.5])),
        Box([0.3, 0.3, 0.3], make_transform(None, [6.0, 0.0, 1.0])),  # beyond 4 m
    ]
    depth = render_depth(prims, T_CAM, INTR, floor=True)
    rays = backproject(np.ones((480, 640)), INTR.replace(min_range=0.0))
    t = ray_cast(prims, T_CAM[:3, 3], rays @ T_CAM[:3, :3].T).reshape(480, 640)
    zf = np.where(rays[:, 1] > 0, 1.0 / np.maximum(rays[:, 1], 1e-12), np.inf).reshape(480, 640)
    t = np.minimum(t, zf)  # floor z = 0 seen from 1 m up
    expect = np.where((t >= 0.8) & (t <= 4.0), t, 0.0)
    assert np.allclose(depth, expect, atol=1e-9)
    # centre of the sphere seen at its analytic depth
    uv, z = project((np.array([[2.0, 0.5, 1.0]]) - T_CAM[:3, 3]) @ T_CAM[:3, :3], INTR)
    u, v = np.rint(uv[0]).astype(int)
    assert depth[v, u] == pytest.approx(1.7, abs=0.01)
    assert not (depth > 4.0).any() and not ((depth > 0) & (depth < 0.8)).any()


def test_registration_identity_and_shift():
    wall = Box([0.2, 20, 20], make_transform(None, [2.1, 0, 1]))
    depth = render_depth([wall], make_transform(R_LOOK_X, [0, 0, 1]), INTR, floor=False)
    colour = np.zeros((480, 640, 3), np.uint8)
    colour[..., 0] = np.arange(640)[None, :] % 256
    d_rgb, cols = register_depth_to_colour(depth, INTR, np.eye(3), np.zeros(3), INTR, colour)
    assert np.allclose(d_rgb, depth)
    assert np.array_equal(cols[:, 0], np.tile(np.arange(640) % 256, 480).astype(np.uint8))
    # RGB camera 2.5 cm to the right (eq. 3.7 t = -baseline): image shifts by fx*b/Z px
    d2, _ = register_depth_to_colour(depth, INTR, np.eye(3), [-0.025, 0, 0], INTR)
    shift = 525 * 0.025 / 2.0
    assert (d2[:, : int(640 - shift) - 1] > 0).all() and (d2[:, int(640 - shift) + 1 :] == 0).all()
    assert np.allclose(d2[d2 > 0], 2.0)
