"""The occupied voxels of a map as obstacles of the independent check (:mod:`wbmp.bench.check`).

Used when a problem has no ground-truth primitives (real Kinect frames, ROS maps
alone): each occupied voxel (``sdf_mask`` of the world's grid) is an axis-aligned
cube of edge ``resolution``. Robot points (the probe points of
:mod:`wbmp.bench.check_geometry`) are measured to the cubes around their nearest
voxel centres (a k-d tree): exactly within 1.5 voxels, and otherwise by the
lower bound (centre distance − half the cube's diagonal). A robot box also gets
the cubes' corners and edge midpoints tested inside it.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: nearest voxel centres whose cubes are measured exactly per point
K_NEAREST = 8


class VoxelObstacles:
    """Occupied voxels of ``world`` as cubes, with a k-d tree of their centres."""

    def __init__(self, world):
        from wbmp.perception.world_map import sdf_mask

        g = world.grid
        mask = sdf_mask(g, world.unknown_as)
        self.res = float(g.resolution)
        self.centres = (np.argwhere(mask) + 0.5) * self.res + np.asarray(g.origin, float)
        self.tree = cKDTree(self.centres) if len(self.centres) else None
        h = 0.5 * self.res
        corners = np.array([[x, y, z] for x in (-h, h) for y in (-h, h) for z in (-h, h)])
        mids = np.array(
            [
                v
                for axis in range(3)
                for a in (-h, h)
                for b in (-h, h)
                for v in [np.insert(np.array([a, b]), axis, 0.0)]
            ]
        )
        self.features = np.concatenate([corners, mids])  # (20, 3) about a voxel centre

    def sdf(self, W, cutoff: float = 1.0) -> np.ndarray:
        """Signed distance (N,) of world points W (N, 3) to the occupied cubes, m: exact
        within 1.5 voxels of a voxel centre, a lower bound (capped at ``cutoff``) beyond."""
        W = np.asarray(W, float)
        if self.tree is None:
            return np.full(len(W), cutoff)
        h = 0.5 * self.res
        dc, _ = self.tree.query(W, k=1, distance_upper_bound=cutoff + 2 * self.res)
        out = np.minimum(dc - h * np.sqrt(3.0), cutoff)
        close = np.flatnonzero(dc < 1.5 * self.res)
        if len(close):
            _, ii = self.tree.query(W[close], k=min(K_NEAREST, len(self.centres)))
            ii = ii.reshape(len(close), -1)
            L = W[close][:, None] - self.centres[ii]
            q = np.abs(L) - h
            d = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(-1), 0.0)
            out[close] = d.min(axis=1)
        return out

    def features_near(self, c, radius):
        """(points (F, 3), offsets (F,)): corners and edge midpoints of the cubes whose
        centres lie within ``radius`` + one voxel of ``c``."""
        if self.tree is None:
            return np.zeros((0, 3)), np.zeros(0)
        near = self.tree.query_ball_point(c, radius + self.res)
        F = (self.centres[near][:, None] + self.features[None]).reshape(-1, 3)
        return F, np.zeros(len(F))
