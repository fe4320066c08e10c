"""The camera-rate sensing paths equal their plain references (render window, slab test,
noise, back-projection, robot-volume freeing, fusion)."""

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise, backproject, pixel_rays
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box, Cylinder, Sphere
from wbmp.perception.projective import _section_box, apply_frame, frame_voxels
from wbmp.perception.simulate import render_depth
from wbmp.transforms import make_transform, rot_z

INTR = KinectIntrinsics()
R_LOOK_X = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]]).astype(float)


def _room(rng):
    """Four walls around the camera (beside and behind it), a table, a cylinder, a sphere."""
    walls = [
        Box([8.0, 0.1, 2.0], make_transform(None, [4.0, 0.05, 1.0])),
        Box([8.0, 0.1, 2.0], make_transform(None, [4.0, 5.95, 1.0])),
        Box([0.1, 6.0, 2.0], make_transform(None, [0.05, 3.0, 1.0])),
        Box([0.1, 6.0, 2.0], make_transform(None, [7.95, 3.0, 1.0])),
    ]
    yaw = rng.uniform(-np.pi, np.pi)
    return [
        *walls,
        Box([1.2, 0.8, 0.75], make_transform(rot_z(yaw), [5.5, 3.0, 0.375])),
        Cylinder(0.3, 1.5, make_transform(None, [3.0, 1.5, 0.75])),
        Sphere(0.4, make_transform(None, [2.0, 4.5, 0.6])),
    ]


def _camera(rng):
    yaw = rng.uniform(-np.pi, np.pi)
    return make_transform(rot_z(yaw) @ R_LOOK_X, [rng.uniform(1, 7), rng.uniform(1, 5), 1.2])


def _full_image_render(prims, T):
    """Every primitive ray-cast over every pixel (no window), floor included: the reference."""
    R, o = T[:3, :3], T[:3, 3]
    rays = pixel_rays(INTR)
    dz = rays @ R[2]
    with np.errstate(divide="ignore"):
        depth = np.where(dz < -1e-9, -o[2] / dz, np.inf)
    for prim in prims:
        Rp, pp = prim.T[:3, :3], prim.T[:3, 3]
        depth = np.minimum(depth, prim.local_ray(Rp.T @ (o - pp), rays @ (R.T @ Rp)))
    ok = np.isfinite(depth) & (depth >= INTR.min_range) & (depth <= INTR.max_range)
    return np.where(ok, depth, 0.0)


def test_windowed_render_equals_the_full_image_ray_cast():
    rng = np.random.default_rng(7)
    for _ in range(6):
        prims, T = _room(rng), _camera(rng)
        fast = render_depth(prims, T, INTR)
        ref = _full_image_render(prims, T)
        assert np.array_equal(fast, ref)
        assert (fast > 0).mean() > 0.1  # the room is seen (within 4 m), not an empty image


def test_slab_box_ray_equals_the_nanmax_formula_with_axis_parallel_rays():
    rng = np.random.default_rng(3)
    box = Box([1.0, 0.6, 0.4])
    h = box.size / 2
    o = np.array([h[0], 0.1, -2.0])  # on the +x face plane: 0 * inf along x-parallel rays
    d = rng.normal(size=(4000, 3))
    d[::4, 0] = 0.0
    d[1::4, :2] = 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t1, t2 = (-h - o) * inv, (h - o) * inv
        tmin = np.nanmax(np.minimum(t1, t2), axis=-1)
        tmax = np.nanmin(np.maximum(t1, t2), axis=-1)
    hit = (tmax >= tmin) & (tmax > 0)
    ref = np.where(hit, np.maximum(tmin, 0.0), np.inf)
    got = box.local_ray(o, d)
    assert np.array_equal(got, ref) and np.isfinite(got).sum() > 100


def test_noise_draws_and_values_equal_the_masked_formula():
    rng = np.random.default_rng(0)
    depth = rng.uniform(0.5, 5.0, (480, 640))
    depth[rng.random(depth.shape) < 0.2] = 0.0
    depth[0, :5] = [np.nan, np.inf, -1.0, 0.0, 1e-9]
    noise = KinectNoise()
    got = noise.apply(depth, np.random.default_rng(11))
    # the formula on boolean masks, the same generator and seed
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(depth) & (depth > 0)
    disp = np.zeros_like(depth)
    disp[ok] = 1.0 / (noise.c1 * depth[ok])
    disp[ok] += np.random.default_rng(11).normal(0.0, noise.sigma_d, size=int(ok.sum()))
    disp = np.rint(disp)
    ref = np.zeros_like(depth)
    good = ok & (disp > 0)
    ref[good] = 1.0 / (noise.c1 * disp[good])
    assert np.array_equal(got, ref) and (got[0, :4] == 0).all() and got[0, 4] > 0


def test_backprojection_equals_the_pixel_formula():
    rng = np.random.default_rng(1)
    depth = rng.uniform(0.3, 5.0, (480, 640))
    T = make_transform(rot_z(0.4) @ R_LOOK_X, [1.0, 2.0, 1.3])
    got = backproject(depth, INTR, T)
    v, u = np.nonzero((depth >= INTR.min_range) & (depth <= INTR.max_range))
    z = depth[v, u]
    x, y = (u - INTR.cx) / INTR.fx * z, (v - INTR.cy) / INTR.fy * z
    R, t = T[:3, :3], T[:3, 3]
    ref = np.column_stack([R[i, 0] * x + R[i, 1] * y + R[i, 2] * z + t[i] for i in range(3)])
    assert np.array_equal(got, ref)
    assert np.array_equal(backproject(depth, INTR), np.column_stack([x, y, z]))


def test_free_spheres_equals_the_point_in_ball_test():
    rng = np.random.default_rng(5)
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [3, 2, 1.5]], 0.05)
    grid.logodds[...] = rng.normal(size=grid.shape).astype(np.float32)
    ref = grid.logodds.copy()
    centres = np.vstack([rng.uniform([-0.3, -0.3, -0.3], [3.3, 2.3, 1.8], (12, 3)), [[1, 1, 0.7]]])
    radii = rng.uniform(0.05, 0.6, len(centres))
    grid.free_spheres(centres, radii)
    idx = np.argwhere(np.ones(grid.shape, bool))
    p = grid.centres(idx)
    inside = np.zeros(len(p), bool)
    for c, r in zip(centres, radii, strict=True):
        inside |= np.sum((p - c) ** 2, axis=1) <= r**2
    ref.reshape(-1)[inside] = grid.l_min
    assert np.array_equal(grid.logodds, ref) and inside.sum() > 1000


def test_integrate_depth_is_the_projective_fusion_and_near_the_ray_casting():
    rng = np.random.default_rng(2)
    prims = _room(rng)
    a = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    b = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    ref = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    for k in range(3):
        T = _camera(rng)
        depth = render_depth(prims, T, INTR, noise=KinectNoise(), seed=k)
        a.integrate_depth(depth, INTR, T, floor_height=0.05)
        apply_frame(b, frame_voxels(b, depth, INTR, T, floor_height=0.05))
        ref.integrate_depth_raycast(depth, INTR, T, floor_height=0.05)
    assert np.array_equal(a.logodds, b.logodds)
    assert (a.logodds != ref.logodds).mean() <= 1e-4 and (ref.logodds != 0).sum() > 100_000


def test_vectorised_slab_section_equals_the_edge_loop():
    rng = np.random.default_rng(4)
    for _ in range(50):
        corners = rng.normal(size=(5, 3)) * 3
        corners[rng.integers(5), 2] = corners[0, 2]  # an edge parallel to the slab planes
        axis = int(rng.integers(3))
        a0 = float(rng.uniform(-3, 2))
        a1 = a0 + 0.4
        pts = [corners[(corners[:, axis] >= a0) & (corners[:, axis] <= a1)]]
        for i in range(5):
            for j in range(i + 1, 5):
                p, q = corners[i], corners[j]
                dq = q[axis] - p[axis]
                if abs(dq) < 1e-12:
                    continue
                for plane in (a0, a1):
                    s = (plane - p[axis]) / dq
                    if 0.0 <= s <= 1.0:
                        pts.append((p + s * (q - p))[None])
        pts = np.vstack(pts)
        got = _section_box(corners, axis, a0, a1)
        if not len(pts):
            assert got is None
        else:
            assert np.array_equal(got, np.stack([pts.min(0), pts.max(0)]))


def test_a_frames_temporaries_reuse_the_retained_heap():
    """With the heap top kept (:mod:`wbmp.perception.heap`), rendering and fusing a frame again
    faults few pages in (without it: thousands a frame, the memory of its temporaries)."""
    import resource

    import pytest

    from wbmp.perception.heap import retain_heap

    if not retain_heap():
        pytest.skip("no glibc mallopt on this platform")
    rng = np.random.default_rng(9)
    prims, T = _room(rng), _camera(rng)
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    faults = []
    for k in range(4):
        before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        depth = render_depth(prims, T, INTR, noise=KinectNoise(), seed=k)
        grid.integrate_depth(depth, INTR, T, floor_height=0.05)
        backproject(depth, INTR, T)
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
    assert min(faults[1:]) < 1000, faults
