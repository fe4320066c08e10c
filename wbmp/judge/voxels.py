"""The occupied cells of a map as an obstacle of the judge.

Each occupied voxel is an axis-aligned cube of edge ``resolution``. Robot points
(the probe points of :mod:`wbmp.judge.shapes`) are measured to the cubes around
their nearest voxel centres (a k-d tree): exactly within 1.5 voxels, and
otherwise (beyond the 0.25 m ``cutoff``) by a lower bound from a Euclidean distance
transform of the cells.
:meth:`VoxelObstacles.exact` decides contact exactly against every cube near a
robot geometry (:mod:`wbmp.judge.exact`).
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt
from scipy.spatial import cKDTree

from wbmp.judge.exact import box_box_separation, segment_clearance

#: nearest voxel centres whose cubes are measured exactly per point
K_NEAREST = 8


class VoxelObstacles:
    """Occupied voxels as cubes, with a k-d tree of their centres.

    Parameters
    ----------
    mask : ndarray (X, Y, Z) bool
        Occupied voxels.
    origin : (3,) m
        World position of voxel (0, 0, 0)'s corner.
    resolution : float
        Voxel edge, m.
    name : str
        How violations name the cells.
    """

    error = 0.0

    def __init__(self, mask, origin, resolution: float, name: str = "the map"):
        self.name = str(name)
        self.res = float(resolution)
        self.centres = (np.argwhere(mask) + 0.5) * self.res + np.asarray(origin, float)
        self.tree = cKDTree(self.centres) if len(self.centres) else None
        self.origin = np.asarray(origin, float)
        self.shape = np.asarray(mask.shape)
        # distance (m) from each voxel centre to the nearest occupied centre (scipy's exact
        # Euclidean distance transform): cheap lower bounds, so only points near a cell
        # go to the k-d tree
        self.edt = (
            distance_transform_edt(~np.asarray(mask, bool), sampling=self.res)
            if len(self.centres)
            else None
        )

    def __len__(self) -> int:
        return len(self.centres)

    def lower_bound(self, W) -> np.ndarray:
        """A lower bound (N,) on the signed distance of world points W (N, 3), m."""
        W = np.asarray(W, float)
        if self.tree is None:
            return np.full(len(W), np.inf)
        i = np.clip(np.floor((W - self.origin) / self.res).astype(int), 0, self.shape - 1)
        centre = (i + 0.5) * self.res + self.origin
        e = self.edt[i[:, 0], i[:, 1], i[:, 2]]
        return e - np.linalg.norm(W - centre, axis=1) - 0.5 * self.res * np.sqrt(3.0)

    def sdf(self, W, cutoff: float = 0.25) -> np.ndarray:
        """Signed distance (N,) of world points W (N, 3) to the occupied cubes, m: exact
        up to ``cutoff`` (the nearest ``K_NEAREST`` cubes), a lower
        bound >= ``cutoff`` beyond."""
        W = np.asarray(W, float)
        if self.tree is None:
            return np.full(len(W), np.inf)
        out = self.lower_bound(W)
        near = np.flatnonzero(out < cutoff)
        if len(near):
            out[near] = self._near_sdf(W[near], cutoff)
        return out

    def _near_sdf(self, W, cutoff):
        h = 0.5 * self.res
        dc, _ = self.tree.query(W, k=1, distance_upper_bound=cutoff + 2 * self.res)
        out = np.minimum(dc - h * np.sqrt(3.0), cutoff)
        close = np.flatnonzero(dc < cutoff + h * np.sqrt(3.0))
        if len(close):
            _, ii = self.tree.query(W[close], k=min(K_NEAREST, len(self.centres)))
            ii = ii.reshape(len(close), -1)
            L = W[close][:, None] - self.centres[ii]
            q = np.abs(L) - h
            d = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(-1), 0.0)
            out[close] = d.min(axis=1)
        return out

    def cell_near(self, w) -> np.ndarray:
        """Centre (3,) of the occupied cell nearest world point w (3,), m."""
        return self.centres[self.tree.query(np.asarray(w, float))[1]]

    def _pairs(self, R, p, radius):
        """(pose index (K,), cube centre (K, 3)) of the cubes within ``radius`` (n,) of p."""
        near = self.tree.query_ball_point(p, radius + self.res)
        j = np.repeat(np.arange(len(p)), [len(v) for v in near])
        c = self.centres[np.concatenate([np.asarray(v, int) for v in near])] if len(j) else None
        return j, (c if c is not None else np.zeros((0, 3)))

    def may_be_inside(self, shape, R, p) -> np.ndarray:
        """(n,) bool: a cube centre lies inside the robot box at (R, p)."""
        out = np.zeros(len(R), bool)
        if self.tree is None or not len(R):
            return out
        j, c = self._pairs(R, p, np.full(len(R), shape.bounding_radius - self.res))
        if len(j):
            inside = shape.sdf(np.einsum("kji,kj->ki", R[j], c - p[j])) < 0.0
            out[np.unique(j[inside])] = True
        return out

    def exact(self, shape, R, p, per: int = 16) -> np.ndarray:
        """(n,) m: exactly the clearance where <= 0, else a lower bound (robot geometry
        ``shape`` at rotations R (n, 3, 3), positions p (n, 3)), over every cube near it."""
        out = np.full(len(R), np.inf)
        if self.tree is None:
            return out
        for i in range(0, len(R), per):
            out[i : i + per] = self._exact(shape, R[i : i + per], p[i : i + per])
        return out

    def _exact(self, shape, R, p) -> np.ndarray:
        n = len(R)
        out = np.full(n, np.inf)
        h = 0.5 * self.res
        j, c = self._pairs(R, p, np.full(n, shape.bounding_radius + h * np.sqrt(3.0)))
        if not len(j):
            return out
        if shape.kind == "box":
            I = np.broadcast_to(np.eye(3), (len(j), 3, 3))
            sep = box_box_separation(shape.size, R[j], p[j], np.full(3, h), I, c)
        else:
            r = shape.size[0]
            L = shape.size[1] if shape.kind == "capsule" else 0.0

            def cube_sdf(W):
                q = np.abs(W - c) - h
                return np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(-1), 0.0)

            sep = segment_clearance(cube_sdf, p[j], R[j][:, :, 2], L, r)
        np.minimum.at(out, j, sep)
        return out
