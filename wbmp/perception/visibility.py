"""What a depth camera at a pose would observe of given voxels of a map.

:func:`in_view` is the frustum and range model (the image, the depth interval and, below
the camera, a floor behind the voxel within range so that the pixel returns);
:func:`hidden` adds occlusion by the map's known-occupied voxels, and
:func:`observed_from` the union over several camera poses. Unseen space is taken as
transparent (as the planner takes it as free with ``world.unknown: free`` or
``observe``): a view is predicted from what the map knows, and a real frame that meets
an obstacle in unseen space observes that obstacle instead.
"""

from __future__ import annotations

import numpy as np


def in_view(T, intr, centres) -> np.ndarray:
    """Bool (K,): voxel centres ``centres`` (K, 3) m a Kinect at ``T`` (4, 4) observes
    when nothing occludes them: inside its image, at a depth within its range, and --
    below the camera -- with the floor behind them within range (a pixel returns)."""
    c = np.asarray(centres, float)
    T = np.asarray(T, float)
    pc = (c - T[:3, 3]) @ T[:3, :3]  # camera frame (x right, y down, z forward)
    z = pc[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = intr.fx * pc[:, 0] / z + intr.cx
        v = intr.fy * pc[:, 1] / z + intr.cy
        cam_h = float(T[2, 3])
        drop = cam_h - c[:, 2]  # height the ray falls from the camera to the voxel
        floor_depth = np.where(drop > 0, z * cam_h / drop, np.inf)
    ok = (z >= intr.min_range) & (z <= intr.max_range)
    ok &= (u >= -0.5) & (u < intr.width - 0.5) & (v >= -0.5) & (v < intr.height - 0.5)
    return ok & (floor_depth <= intr.max_range)


def hidden(grid, origin, centres) -> np.ndarray:
    """Bool (K,): voxel centres ``centres`` (K, 3) m behind a known-occupied voxel of
    ``grid`` (log-odds above its occupied threshold) seen from ``origin`` (3,) m.

    The segment from ``origin`` to each centre is sampled every half voxel, up to one
    voxel short of the centre (a return in the voxel's neighbour does not hide it)."""
    c = np.asarray(centres, float).reshape(-1, 3)
    o = np.asarray(origin, float).reshape(3)
    out = np.zeros(len(c), bool)
    if not len(c):
        return out
    res = grid.resolution
    vec = c - o
    length = np.linalg.norm(vec, axis=1)
    n = np.maximum(np.floor((length - res) / (0.5 * res)).astype(np.int64), 0)
    if n.sum() == 0:
        return out
    ray = np.repeat(np.arange(len(c)), n)
    k = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    frac = (k + 1) * (0.5 * res) / length[ray]
    pts = o + frac[:, None] * vec[ray]
    flat, ok = grid.flat_index(pts)
    occ = grid.logodds.reshape(-1)[flat] > grid.l_occ
    np.logical_or.at(out, ray[ok][occ], True)
    return out


def observed_from(grid, intr, poses, centres) -> np.ndarray:
    """Bool (K,): voxel centres ``centres`` (K, 3) m that a camera at one of ``poses``
    (sequence of (4, 4) optical-frame poses) observes: :func:`in_view` and not
    :func:`hidden` by the map's known-occupied voxels."""
    c = np.asarray(centres, float).reshape(-1, 3)
    seen = np.zeros(len(c), bool)
    for T in poses:
        todo = np.flatnonzero(~seen)
        if not len(todo):
            break
        T = np.asarray(T, float)
        view = todo[in_view(T, intr, c[todo])]
        if len(view):
            seen[view[~hidden(grid, T[:3, 3], c[view])]] = True
    return seen
