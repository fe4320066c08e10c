"""Simulated Kinect: analytic, vectorised ray casting of primitives into a depth image."""

from __future__ import annotations

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise, pixel_rays
from wbmp.perception.primitives import world_aabb

_RAY_CACHE: dict = {}


def _rays(intr: KinectIntrinsics) -> np.ndarray:
    key = (intr.width, intr.height, intr.fx, intr.fy, intr.cx, intr.cy)
    if key not in _RAY_CACHE:
        _RAY_CACHE.clear()
        _RAY_CACHE[key] = pixel_rays(intr)
    return _RAY_CACHE[key]


def _roi(prim, T_cw: np.ndarray, intr: KinectIntrinsics):
    """Pixel window (v0, v1, u0, u1) that can see ``prim`` (None if behind the camera)."""
    lo, hi = world_aabb(prim)
    corners = np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )
    pc = corners @ T_cw[:3, :3].T + T_cw[:3, 3]
    if np.all(pc[:, 2] <= 1e-6):
        return None
    if np.any(pc[:, 2] <= 1e-6):
        return 0, intr.height, 0, intr.width
    u = intr.fx * pc[:, 0] / pc[:, 2] + intr.cx
    v = intr.fy * pc[:, 1] / pc[:, 2] + intr.cy
    u0, u1 = int(max(np.floor(u.min()), 0)), int(min(np.ceil(u.max()) + 1, intr.width))
    v0, v1 = int(max(np.floor(v.min()), 0)), int(min(np.ceil(v.max()) + 1, intr.height))
    if u0 >= u1 or v0 >= v1:
        return None
    return v0, v1, u0, u1


def render_depth(
    prims,
    T_world_cam,
    intr: KinectIntrinsics | None = None,
    floor: bool = True,
    noise: KinectNoise | None = None,
    seed: int | None = 0,
) -> np.ndarray:
    """Depth image (m) a Kinect at ``T_world_cam`` sees of primitives and the floor z = 0.

    Parameters
    ----------
    prims : sequence of Box / Cylinder / Sphere
    T_world_cam : (4, 4) array
        Optical-frame pose (x right, y down, z forward) in world.
    intr : KinectIntrinsics, optional
        Defaults to the Kinect v1 of Table 3.1.
    floor : bool
        Also intersect the plane z = 0 (seen from above).
    noise : KinectNoise, optional
        Disparity noise model; noise-free when None.
    seed : int, optional
        Seed of the noise generator.

    Returns
    -------
    depth : (H, W) float array, m; 0 where nothing is hit within [min_range, max_range]
    """
    intr = intr or KinectIntrinsics()
    T = np.asarray(T_world_cam, float)
    R, o = T[:3, :3], T[:3, 3]
    T_cw = np.linalg.inv(T)
    rays_c = _rays(intr)
    depth = np.full((intr.height, intr.width), np.inf)
    if floor:
        dz = rays_c @ R[2]  # world z of each ray direction
        with np.errstate(divide="ignore"):
            tf = np.where(dz < -1e-9, -o[2] / dz, np.inf)
        depth = np.where(tf > 0, tf, np.inf) if o[2] > 0 else depth
    for prim in prims:
        roi = _roi(prim, T_cw, intr)
        if roi is None:
            continue
        v0, v1, u0, u1 = roi
        Rp, pp = prim.T[:3, :3], prim.T[:3, 3]
        o_l = Rp.T @ (o - pp)
        d_l = rays_c[v0:v1, u0:u1] @ (R.T @ Rp)  # (h, w, 3) local directions
        t = prim.local_ray(o_l, d_l)
        np.minimum(depth[v0:v1, u0:u1], t, out=depth[v0:v1, u0:u1])
    if noise is not None:
        depth = noise.apply(np.where(np.isfinite(depth), depth, 0.0), np.random.default_rng(seed))
    ok = np.isfinite(depth) & (depth >= intr.min_range) & (depth <= intr.max_range)
    return np.where(ok, depth, 0.0)
