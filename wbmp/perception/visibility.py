"""What a depth camera at a pose would observe of given voxels of a map.

:func:`in_frustum` is the camera's image and depth interval; :func:`in_view` adds, below
the camera, a floor behind the voxel within range (the pixel returns), the rule of a run's
look-ahead (:mod:`wbmp.run.lookahead`). :func:`observed_from` predicts what frames from
several poses observe of a map: a voxel is observed when it lies in the frustum and the
ray through it meets its first surface -- a known-occupied voxel of the map, or the floor
z = 0 -- at or beyond the voxel and within the camera's range (the projective fusion of
:meth:`wbmp.perception.occupancy.OccupancyGrid.integrate_depth` then carves it free).
Unseen space is taken as transparent, as the planner takes it as free with
``world.unknown: free`` or ``observe``: a real frame that meets an obstacle there
observes that obstacle instead.
"""

from __future__ import annotations

import numpy as np

#: how far (m) behind a voxel unseen space is taken to hold a surface that returns
#: (:func:`first_surface` with ``unknown_returns``); farther unseen space is taken as empty
UNSEEN_BACKGROUND = 0.5


def _camera_frame(T, centres):
    """Camera-frame coordinates (K, 3) (x right, y down, z forward) of world points."""
    T = np.asarray(T, float)
    return (np.asarray(centres, float).reshape(-1, 3) - T[:3, 3]) @ T[:3, :3]


def in_frustum(T, intr, centres, near=None) -> np.ndarray:
    """Bool (K,): points ``centres`` (K, 3) m inside the image of a camera at ``T`` (4, 4)
    (optical frame) at a depth within ``[near, intr.max_range]`` (``near`` None:
    ``intr.min_range``)."""
    pc = _camera_frame(T, centres)
    z = pc[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intr.fx * pc[:, 0] / z + intr.cx
        v = intr.fy * pc[:, 1] / z + intr.cy
    lo = intr.min_range if near is None else float(near)
    ok = (z > 0) & (z >= lo) & (z <= intr.max_range)
    return ok & (u >= -0.5) & (u < intr.width - 0.5) & (v >= -0.5) & (v < intr.height - 0.5)


def in_view(T, intr, centres) -> np.ndarray:
    """Bool (K,): voxel centres ``centres`` (K, 3) m a Kinect at ``T`` (4, 4) observes
    when nothing occludes them: inside its image, at a depth within its range, and --
    below the camera -- with the floor behind them within range (a pixel returns)."""
    c = np.asarray(centres, float).reshape(-1, 3)
    z = _camera_frame(T, c)[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        cam_h = float(np.asarray(T, float)[2, 3])
        drop = cam_h - c[:, 2]  # height the ray falls from the camera to the voxel
        floor_depth = np.where(drop > 0, z * cam_h / drop, np.inf)
    return in_frustum(T, intr, c) & (floor_depth <= intr.max_range)


def _ray_samples(grid, T, intr, centres):
    """Samples every half voxel along the rays from the camera at ``T`` through
    ``centres`` (K, 3), up to the camera's range: ``(ray, s, pts, length, per_m)`` -- the
    ray of each sample (M,), its distance from the camera (M,) m, its point (M, 3), each
    centre's distance (K,) m and each ray's camera depth per m of ray (K,)."""
    o = T[:3, 3]
    vec = centres - o
    length = np.linalg.norm(vec, axis=1)
    unit = vec / np.maximum(length, 1e-12)[:, None]
    depth_per_m = unit @ T[:3, 2]  # camera depth per m of ray
    step = 0.5 * grid.resolution
    with np.errstate(divide="ignore"):
        lmax = np.where(depth_per_m > 1e-6, intr.max_range / depth_per_m, 0.0)
    n = np.floor(lmax / step).astype(np.int64)
    ray = np.repeat(np.arange(len(centres)), n)
    k = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n) + 1
    s = k * step
    return ray, s, o + s[:, None] * unit[ray], length, depth_per_m


def first_surface(grid, T, intr, centres, unknown_returns: bool = False) -> np.ndarray:
    """Length (K,) m along the ray from the camera at ``T`` (4, 4) through each of
    ``centres`` (K, 3) to its first surface within the camera's range: a known-occupied
    voxel of ``grid`` (log-odds above its occupied threshold) or the floor z = 0,
    sampled every half voxel; inf when the ray meets none (no return).

    ``unknown_returns``: an unseen voxel of the grid more than a voxel and at most
    :data:`UNSEEN_BACKGROUND` beyond the centre, at a depth the camera measures (at least
    ``intr.min_range``), counts as a surface too (unseen space just behind may hold one:
    a table top, a wall)."""
    T = np.asarray(T, float)
    c = np.asarray(centres, float).reshape(-1, 3)
    out = np.full(len(c), np.inf)
    if not len(c):
        return out
    ray, s, pts, length, per_m = _ray_samples(grid, T, intr, c)
    hit = pts[:, 2] <= 0.0
    hit |= _in_surface(grid, pts)
    if unknown_returns:
        flat, ok = grid.flat_index(pts)
        lo = grid.logodds.reshape(-1)[flat]
        unseen = np.zeros(len(pts), bool)
        unseen[ok] = (lo >= grid.l_free) & (lo <= grid.l_occ)
        behind = s - length[ray]
        far = (behind > grid.resolution) & (behind <= UNSEEN_BACKGROUND)
        hit |= unseen & far & (s * per_m[ray] >= intr.min_range)
    np.minimum.at(out, ray[hit], s[hit])
    return out


def _in_surface(grid, pts) -> np.ndarray:
    """Bool (M,): points ``pts`` (M, 3) inside a known-occupied voxel of ``grid``; in a
    voxel whose upper neighbour is not occupied (an object's top layer), only in its
    lowest quarter: a return on a top face at a voxel boundary is binned into the voxel
    above it, and a ray grazing that voxel passes over the face (returns nothing)."""
    lo = grid.logodds
    idx = np.floor((pts - grid.origin) / grid.resolution).astype(np.int64)
    shape = np.array(grid.shape)
    ok = np.all((idx >= 0) & (idx < shape), axis=1)
    out = np.zeros(len(pts), bool)
    i, j, k = idx[ok].T
    occ = lo[i, j, k] > grid.l_occ
    up = np.minimum(k + 1, shape[2] - 1)
    top = occ & ((k + 1 >= shape[2]) | ~(lo[i, j, up] > grid.l_occ))
    # a return on a top face at a voxel boundary is binned into the voxel above it
    face_z = grid.origin[2] + (k + 0.25) * grid.resolution
    out[ok] = occ & (~top | (pts[ok, 2] <= face_z))
    return out


def _returns_behind(grid, T, intr, centres, unknown_returns) -> np.ndarray:
    """Bool (K,): the ray from the camera at ``T`` through each of ``centres`` (K, 3)
    meets its first surface (:func:`first_surface`) less than a voxel short of the
    centre or beyond it, within range and at a depth of at least ``intr.min_range``."""
    hit = first_surface(grid, T, intr, centres, unknown_returns)
    vec = centres - T[:3, 3]
    length = np.linalg.norm(vec, axis=1)
    with np.errstate(invalid="ignore"):
        depth = hit * (vec @ T[:3, 2]) / length
    return np.isfinite(hit) & (hit >= length - grid.resolution) & (depth >= intr.min_range)


def observed_from(grid, intr, poses, centres, unknown_returns: bool = False) -> np.ndarray:
    """Bool (K,): voxel centres ``centres`` (K, 3) m that frames from one of ``poses``
    (sequence of (4, 4) optical-frame poses) observe in the map ``grid``: in the image
    in front of the camera, and the ray's first surface (:func:`first_surface`) lies at
    or beyond the voxel (less than a voxel short of its centre) at a depth of at least
    ``intr.min_range``.

    So do the rays through the four points one voxel beside the centre (along the
    image's axes): the map's objects are up to a voxel larger than the true ones (a
    return is binned into the voxel it falls in), and a ray that grazes a silhouette
    there returns nothing in a real frame.

    ``unknown_returns`` (default): unseen space more than a voxel behind a voxel may
    hold a surface that returns (:func:`first_surface`) -- the view is predicted to
    observe what lies in front of unseen space, as a frame does when that space holds
    a wall within range, and not what lies in front of space observed empty. False:
    only known surfaces return (errs towards *not observed*).
    """
    c = np.asarray(centres, float).reshape(-1, 3)
    seen = np.zeros(len(c), bool)
    for T in poses:
        todo = np.flatnonzero(~seen)
        if not len(todo):
            break
        T = np.asarray(T, float)
        # a voxel nearer than the camera's minimum range is carved by a return beyond it
        cand = todo[in_frustum(T, intr, c[todo], near=0.0)]
        ok = (
            _returns_behind(grid, T, intr, c[cand], unknown_returns)
            if len(cand)
            else np.zeros(0, bool)
        )
        for axis, sign in ((0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)):
            cand = cand[ok]
            if not len(cand):
                break
            side = c[cand] + sign * grid.resolution * T[:3, axis]
            ok = _returns_behind(grid, T, intr, side, unknown_returns)
        else:
            seen[cand[ok]] = True
    return seen
