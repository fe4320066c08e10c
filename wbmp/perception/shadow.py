"""The shadow volume of a depth frame: space up to a given depth behind each return.

A Kinect sees only the near faces of an object that appears; the voxels behind
them would otherwise keep their earlier (free) state and the robot could swing
into the unseen back of a box it has passed. The shadow volume of a frame is the
union, over the pixels with a valid return above the floor (the *sources*), of the
segment of the pixel's ray from its return to ``depth`` m farther. A voxel is in
the shadow when its centre or one of its eight corners lies in that volume (a
point lies in it when the pixel it projects onto is a source whose return is
nearer than the point and whose segment reaches the point's depth). The volume is
at least ``depth`` thick along every ray, thicker than a voxel's diagonal, so a
voxel that meets it has a corner in it, except where the volume ends sideways
between two corners' pixels.

Only voxels near the volume are tested point by point: per block of ``BLOCK`` ×
``BLOCK`` pixels the nearest return and the farthest segment end, dilated by the
largest pixel distance between a voxel's centre and its corners, bound the depths
a voxel projecting into the block can be shadowed at.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

#: pixel block edge of the candidate bounds (a power of two)
BLOCK_SHIFT = 3
BLOCK = 1 << BLOCK_SHIFT
#: depths (m) where the candidate bounds switch to a smaller pixel reach
LEVELS = (1.2, 1.8, 2.6, 3.4)


@dataclass(frozen=True)
class ShadowVolume:
    """Per-pixel segments behind the returns of one frame (optical-axis depths, m).

    Attributes
    ----------
    near, far : float32 ndarray (H * W,)
        A point projecting onto pixel ``p`` at depth ``z`` is in the volume when
        ``near[p] < z <= far[p]`` (``+inf`` / ``-inf`` at pixels that are no source).
    near_bound, far_bound : float32 ndarray (L * Hb * Wb,)
        Per depth level and ``BLOCK`` × ``BLOCK`` pixel block: lower / upper bounds of
        ``near`` / ``far`` over all pixels a corner of a voxel whose centre projects
        into the block at a depth of that level can project onto.
    blocks_per_row : int
    level_starts : float32 ndarray (L - 1,)
        Depths (m) where levels 1.. begin.
    blocks : int
        Blocks per level.
    half_diag : float
        Half the voxel diagonal, m.
    fx, fy, cx, cy : float
    width, height : int
    """

    near: np.ndarray
    far: np.ndarray
    near_bound: np.ndarray
    far_bound: np.ndarray
    blocks_per_row: int
    level_starts: np.ndarray
    blocks: int
    half_diag: float
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def from_frame(cls, d, source, ray_norm, intr, depth_m: float, res: float):
        """Shadow volume of a frame.

        Parameters
        ----------
        d : float32 ndarray (H, W)
            Depth (optical axis), m.
        source : bool ndarray (H, W)
            Pixels whose return casts a shadow (valid, above the floor).
        ray_norm : float32 ndarray (H, W)
            Ray length per unit depth, ``|[xu, yv, 1]|``.
        intr : KinectIntrinsics
        depth_m : float
            Shadow depth along each ray, m.
        res : float
            Voxel edge, m.
        """
        near = np.where(source, d, np.float32(np.inf)).astype(np.float32)
        far = np.where(source, d + np.float32(depth_m) / ray_norm, np.float32(-np.inf))
        far = far.astype(np.float32)
        half_diag = 0.5 * np.sqrt(3.0) * res
        near_b = _block_reduce(near, np.minimum, np.inf)
        far_b = _block_reduce(far, np.maximum, -np.inf)
        # a voxel whose centre lies at depth >= z0 has its corners at depth >= z0 - half_diag
        # and within f * half_diag * slope / (z0 - half_diag) px of its centre's pixel
        # (slope: the ray's largest |[xu, 1]|); no voxel nearer than the nearest return
        # minus half_diag meets the volume
        slope = np.sqrt(1.0 + max(intr.cx, intr.width - intr.cx) ** 2 / intr.fx**2)
        slope = max(slope, np.sqrt(1.0 + max(intr.cy, intr.height - intr.cy) ** 2 / intr.fy**2))
        z0 = max(intr.min_range - half_diag, 2.5 * half_diag)
        levels = np.array([z0, *[z for z in LEVELS if z > z0]])
        nb_, fb_ = [], []
        for z in levels:
            reach_px = max(intr.fx, intr.fy) * half_diag * slope / (z - half_diag)
            k = int(np.ceil(reach_px / BLOCK))
            nb_.append(ndimage.minimum_filter(near_b, size=2 * k + 1, mode="nearest"))
            fb_.append(ndimage.maximum_filter(far_b, size=2 * k + 1, mode="nearest"))
        near_b, far_b = np.stack(nb_), np.stack(fb_)
        return cls(
            near.reshape(-1),
            far.reshape(-1),
            np.ascontiguousarray(near_b, np.float32).reshape(-1),
            np.ascontiguousarray(far_b, np.float32).reshape(-1),
            int(near_b.shape[2]),
            levels[1:].astype(np.float32),
            int(near_b.shape[1] * near_b.shape[2]),
            float(half_diag),
            float(intr.fx),
            float(intr.fy),
            float(intr.cx),
            float(intr.cy),
            int(intr.width),
            int(intr.height),
        )

    @property
    def z_max(self) -> float:
        """Largest depth of the volume, m (``-inf`` when empty)."""
        return float(self.far.max()) if self.far.size else -np.inf

    def block_index(self, u, v) -> np.ndarray:
        """Block index (int32) of integer pixel coordinates ``u``, ``v`` (int32 arrays)."""
        b = v >> BLOCK_SHIFT
        b *= self.blocks_per_row
        b += u >> BLOCK_SHIFT
        return b

    def candidates(self, blk, z) -> np.ndarray:
        """Bool: voxels (centre pixel in block ``blk``, centre depth ``z``) that may meet it."""
        h = np.float32(self.half_diag)
        idx = np.searchsorted(self.level_starts, z, side="right").astype(np.int32)
        idx *= self.blocks
        idx += blk
        return (self.near_bound[idx] < z + h) & (self.far_bound[idx] >= z - h)

    def contains(self, x, y, z) -> np.ndarray:
        """Bool (N,): optical-frame points (m, float32 arrays) inside the volume."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv = np.float32(1.0) / z
            u = np.rint(x * inv * np.float32(self.fx) + np.float32(self.cx))
            v = np.rint(y * inv * np.float32(self.fy) + np.float32(self.cy))
            ok = (z > 0) & (u >= 0) & (u < self.width) & (v >= 0) & (v < self.height)
        pix = np.where(ok, v, 0).astype(np.int32) * self.width + np.where(ok, u, 0).astype(np.int32)
        return ok & (self.near[pix] < z) & (z <= self.far[pix])

    def voxels_in(self, x, y, z, R, res: float) -> np.ndarray:
        """Bool (N,): voxels (optical-frame centres, float32 (N,)) with centre or a corner inside.

        ``R`` (3, 3) is the camera's rotation in world (voxel axes are world axes).
        """
        inside = self.contains(x, y, z)
        corners = np.array(
            [[sx, sy, sz] for sx in (-0.5, 0.5) for sy in (-0.5, 0.5) for sz in (-0.5, 0.5)]
        )
        offsets = (corners * res) @ R  # world offsets to optical frame: R^T o, as rows
        for o in offsets.astype(np.float32):
            rest = ~inside
            if not rest.any():
                break
            idx = np.flatnonzero(rest)
            inside[idx] = self.contains(x[idx] + o[0], y[idx] + o[1], z[idx] + o[2])
        return inside


def _block_reduce(img, fn, fill):
    """``fn`` (``np.minimum`` / ``np.maximum``) over BLOCK × BLOCK pixel blocks of ``img``
    (padded with ``fill``), as BLOCK strided element-wise passes per axis."""
    h, w = img.shape
    hb, wb = -(-h // BLOCK), -(-w // BLOCK)
    pad = np.full((hb * BLOCK, wb * BLOCK), fill, np.float32)
    pad[:h, :w] = img
    cols = pad[:, 0::BLOCK].copy()
    for k in range(1, BLOCK):
        fn(cols, pad[:, k::BLOCK], out=cols)
    out = cols[0::BLOCK].copy()
    for k in range(1, BLOCK):
        fn(out, cols[k::BLOCK], out=out)
    return out
