"""Simulated Kinect: analytic, vectorised ray casting of primitives into a depth image."""

from __future__ import annotations

import math

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise, pixel_rays
from wbmp.perception.heap import retain_heap

_RAY_CACHE: dict = {}


def _rays(intr: KinectIntrinsics) -> np.ndarray:
    key = (intr.width, intr.height, intr.fx, intr.fy, intr.cx, intr.cy)
    if key not in _RAY_CACHE:
        _RAY_CACHE.clear()
        _RAY_CACHE[key] = pixel_rays(intr)
    return _RAY_CACHE[key]


#: pixels ray-tested at a time: a band of rows of a primitive's window, so that the
#: dozen temporary arrays of a ray test stay in the core's cache (faster than whole
#: windows; each pixel's arithmetic is the same, so are the depths)
CHUNK_PIXELS = 16384

#: corner pairs (bit masks differing in one bit) of the 12 edges of a box
_EDGES = [(a, a | b) for b in (1, 2, 4) for a in range(8) if not a & b]
_EDGE_A, _EDGE_B = np.array(_EDGES).T
#: camera-frame depth (m) at which hull edges are cut: the hull is kept in front of it
_NEAR = 1e-6


#: corner signs (8, 3) of a box: bit k of the row index is the sign on local axis k
_SIGNS = np.array([[1.0 if i & (1 << k) else -1.0 for k in range(3)] for i in range(8)])


def _hull_corners(prim) -> np.ndarray:
    """World corners (8, 3) of an oriented box holding ``prim`` (bit k of the index: sign on
    local axis k); a box's own corners."""
    h = np.asarray(prim.half_extents, float)
    return (_SIGNS * h) @ prim.T[:3, :3].T + prim.T[:3, 3]


def _roi(prim, T_cw: np.ndarray, intr: KinectIntrinsics):
    """Pixel window (v0, v1, u0, u1) that can see ``prim`` (None if it cannot be seen).

    The window bounds the projection of the part of the primitive's hull in front of the
    camera: the hull's corners with depth > ``_NEAR`` and its edges' crossings of that
    plane (the cut hull is the convex hull of those points). A wall beside or behind the
    camera is confined to where it can appear instead of the whole image.
    """
    pc = _hull_corners(prim) @ T_cw[:3, :3].T + T_cw[:3, 3]
    front = pc[:, 2] > _NEAR
    if not front.any():
        return None
    p = pc[front]
    cross = front[_EDGE_A] != front[_EDGE_B]
    if cross.any():  # the edges' crossings of the near plane, all at once
        a, b = pc[_EDGE_A[cross]], pc[_EDGE_B[cross]]
        s = (_NEAR - a[:, 2]) / (b[:, 2] - a[:, 2])
        p = np.vstack([p, a + s[:, None] * (b - a)])
    z = np.maximum(p[:, 2], _NEAR)
    u = intr.fx * p[:, 0] / z + intr.cx
    v = intr.fy * p[:, 1] / z + intr.cy
    W, H = intr.width, intr.height
    u0 = min(max(math.floor(u.min()), 0), W)
    u1 = min(max(math.ceil(u.max()) + 1, 0), W)
    v0 = min(max(math.floor(v.min()), 0), H)
    v1 = min(max(math.ceil(v.max()) + 1, 0), H)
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
    retain_heap()  # the frame's temporaries reuse pages instead of faulting them in again
    intr = intr or KinectIntrinsics()
    T = np.asarray(T_world_cam, float)
    R, o = T[:3, :3], T[:3, 3]
    T_cw = np.linalg.inv(T)
    rays_c = _rays(intr)
    depth = np.full((intr.height, intr.width), np.inf)
    if floor and o[2] > 0:  # seen from above: the rays going down hit it at t = -o_z / d_z > 0
        rows = max(1, CHUNK_PIXELS // intr.width)
        for a in range(0, intr.height, rows):
            dz = rays_c[a : a + rows] @ R[2]  # world z of each ray direction
            np.divide(-o[2], dz, out=depth[a : a + rows], where=dz < -1e-9)
    for prim in prims:
        roi = _roi(prim, T_cw, intr)
        if roi is None:
            continue
        v0, v1, u0, u1 = roi
        Rp, pp = prim.T[:3, :3], prim.T[:3, 3]
        o_l, M = Rp.T @ (o - pp), R.T @ Rp
        rows = max(1, CHUNK_PIXELS // (u1 - u0))
        for a in range(v0, v1, rows):
            b = min(a + rows, v1)
            d_l = rays_c[a:b, u0:u1] @ M  # (rows, w, 3) local directions
            np.minimum(depth[a:b, u0:u1], prim.local_ray(o_l, d_l), out=depth[a:b, u0:u1])
    if noise is not None:
        depth = noise.apply(depth, np.random.default_rng(seed))  # +inf (no hit): no return
    ok = np.isfinite(depth) & (depth >= intr.min_range) & (depth <= intr.max_range)
    return np.where(ok, depth, 0.0)
