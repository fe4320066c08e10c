"""Incremental map updates: fuse one depth frame, update the SDF only where it can change.

Truncation makes the update local. With the field clipped to ``[-D, D]`` (m), a
voxel whose (clipped) value changes lies within ``D`` (+ half a voxel) of a voxel
whose obstacle state flipped: every other voxel keeps the same nearest obstacle /
free voxel within ``D``. So the update

1. fuses the frame into the log-odds grid (:meth:`OccupancyGrid.integrate_depth`),
2. finds the voxels whose SDF-mask state flipped and groups them in blocks,
3. for each connected group of blocks, recomputes the exact EDT on the group's box
   padded by ``2 (D + res)`` and writes the clipped values into the box padded by
   ``D + res`` only.

The result equals ``SignedDistanceField.from_occupancy(mask)`` of the whole grid
clipped to ``[-D, D]`` (tested). Voxblox [1] updates its ESDF incrementally in
the same spirit (a bounded wavefront from changed voxels).

[1] H. Oleynikova et al., "Voxblox: Incremental 3D Euclidean Signed Distance Fields
    for on-board MAV planning", IROS 2017.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from wbmp.perception.sdf import _edt

#: default truncation of the SDF kept during a run, m (largest sphere 0.084 + clearance + margin)
DEFAULT_TRUNCATION = 0.3
#: edge of the blocks changed voxels are grouped in, voxels
BLOCK = 8


@dataclass(frozen=True)
class ChangedRegion:
    """What one fused frame changed.

    Attributes
    ----------
    flipped : int
        Voxels whose obstacle state (SDF mask) changed.
    added, removed : int
        Of those, voxels that became / stopped being obstacles.
    boxes : tuple of ((3,), (3,)) int tuples
        Voxel index boxes ``[lo, hi)`` whose SDF values were recomputed.
    lo, hi : ndarray (3,) or None
        World bounding box (m) of the recomputed SDF region; None when nothing changed.
    """

    flipped: int
    added: int
    removed: int
    boxes: tuple
    lo: np.ndarray | None
    hi: np.ndarray | None

    @property
    def changed(self) -> bool:
        """True when some voxel changed state."""
        return self.flipped > 0


def _boxes(flip):
    """Index boxes [lo, hi) of connected groups of BLOCK³ blocks holding flipped voxels."""
    shape = np.array(flip.shape)
    nb = -(-shape // BLOCK)
    padded = np.zeros(nb * BLOCK, bool)
    padded[: shape[0], : shape[1], : shape[2]] = flip
    blocks = padded.reshape(nb[0], BLOCK, nb[1], BLOCK, nb[2], BLOCK).any(axis=(1, 3, 5))
    # blocks whose padded boxes overlap belong together
    # overlapping boxes are fine (each written box is exact on its own), so only
    # blocks that touch are grouped
    labels, _ = ndimage.label(blocks, structure=np.ones((3, 3, 3), bool))
    out = []
    for sl in ndimage.find_objects(labels):
        lo = np.array([s.start for s in sl]) * BLOCK
        hi = np.minimum(np.array([s.stop for s in sl]) * BLOCK, shape)
        # tighten to the flipped voxels inside the group
        sub = flip[lo[0] : hi[0], lo[1] : hi[1], lo[2] : hi[2]]
        idx = np.nonzero(sub)
        if not len(idx[0]):
            continue
        out.append((lo + [i.min() for i in idx], lo + [i.max() + 1 for i in idx]))
    return out


def _signed_box(mask, res: float, trunc: float) -> np.ndarray:
    """Clipped SDF values (m) of ``mask`` computed inside the box alone (sign as in sdf.py)."""
    big = np.full(mask.shape, trunc + res)
    outside = _edt(~mask) * res - 0.5 * res if mask.any() else big
    inside = _edt(mask) * res - 0.5 * res if not mask.all() else big
    return np.clip(np.where(mask, -inside, outside), -trunc, trunc)


def update_sdf(values, old_mask, new_mask, res: float, trunc: float):
    """Update clipped SDF ``values`` (nx, ny, nz) in place where ``old_mask`` -> ``new_mask``.

    Parameters
    ----------
    values : ndarray (nx, ny, nz), m
        SDF already clipped to ``[-trunc, trunc]``.
    old_mask, new_mask : bool ndarray (nx, ny, nz)
    res, trunc : float
        Voxel edge and truncation, m.

    Returns
    -------
    flip : bool ndarray (nx, ny, nz)
    boxes : list of (lo, hi) index boxes recomputed
    """
    flip = old_mask != new_mask
    if not flip.any():
        return flip, []
    pad = int(np.ceil(trunc / res)) + 2
    shape = np.array(flip.shape)
    boxes = []
    for lo, hi in _boxes(flip):
        w_lo, w_hi = np.maximum(lo - pad, 0), np.minimum(hi + pad, shape)
        e_lo, e_hi = np.maximum(lo - 2 * pad, 0), np.minimum(hi + 2 * pad, shape)
        sub = new_mask[e_lo[0] : e_hi[0], e_lo[1] : e_hi[1], e_lo[2] : e_hi[2]]
        vals = _signed_box(sub, res, trunc)
        a, b = w_lo - e_lo, w_hi - e_lo
        values[w_lo[0] : w_hi[0], w_lo[1] : w_hi[1], w_lo[2] : w_hi[2]] = vals[
            a[0] : b[0], a[1] : b[1], a[2] : b[2]
        ]
        boxes.append((tuple(int(v) for v in w_lo), tuple(int(v) for v in w_hi)))
    return flip, boxes


def shadow_behind_hits(grid, depth, intr, T, depth_m: float, floor_height: float, stride=2):
    """Mark voxels up to ``depth_m`` behind each return as just occupied (log-odds ``l_occ``
    + 0.01) where they are not occupied already.

    A Kinect sees only the near faces of an object that appears; the voxels behind them
    would otherwise keep their earlier (free) state and the robot could swing into the
    unseen back of a box it has passed. One miss of a later frame clears a shadow
    voxel again. Every ``stride``-th pixel in u and v is used (5 cm voxels are
    several pixels wide within the Kinect's range).
    """
    from wbmp.perception.camera import backproject

    sub = np.zeros_like(depth)
    sub[::stride, ::stride] = depth[::stride, ::stride]
    pts = backproject(sub, intr, T)
    pts = pts[pts[:, 2] >= floor_height]
    if not len(pts) or depth_m <= 0:
        return
    o = np.asarray(T, float)[:3, 3]
    u = pts - o
    u /= np.linalg.norm(u, axis=1)[:, None]
    step = 0.5 * grid.resolution
    ks = np.arange(1, int(np.ceil(depth_m / step)) + 1) * step
    flat = []
    for k in ks:
        q = pts + k * u
        q = q[q[:, 2] >= floor_height]
        f, _ = grid.flat_index(q)
        flat.append(f)
    flat = np.unique(np.concatenate(flat))
    lo = grid.logodds.reshape(-1)
    mark = np.float32(grid.l_occ + 0.01)
    lo[flat] = np.maximum(lo[flat], mark)


def integrate_frame(
    world, depth, T_world_cam, intr=None, floor_height=None, truncation=None, shadow=0.0
):
    """Fuse one depth frame into ``world`` and update its SDF locally (see the module docstring).

    Parameters
    ----------
    world : wbmp.perception.World
        Modified in place: ``grid.logodds`` and ``sdf.values`` (clipped to
        ``[-truncation, truncation]`` from the first call on).
    depth : ndarray (H, W), m
        0 where there is no return.
    T_world_cam : ndarray (4, 4)
        Optical-frame pose in world.
    intr : KinectIntrinsics, optional
        Kinect v1 by default (its size follows ``depth``).
    floor_height : float, optional
        Returns below it are not hits (default: the world's floor rule, 0.05 m).
    truncation : float, optional
        SDF truncation D in m (default :data:`DEFAULT_TRUNCATION`).
    shadow : float
        Also mark this depth (m) behind every return as just occupied
        (:func:`shadow_behind_hits`; 0: no).

    Returns
    -------
    ChangedRegion
    """
    from wbmp.perception.camera import KinectIntrinsics
    from wbmp.perception.world import FLOOR_HEIGHT, sdf_mask

    depth = np.asarray(depth, float)
    intr = KinectIntrinsics.from_any(intr).replace(height=depth.shape[0], width=depth.shape[1])
    floor_height = FLOOR_HEIGHT if floor_height is None else float(floor_height)
    grid, sdf = world.grid, world.sdf
    state = world.__dict__.setdefault("_incremental", {})
    trunc = float(state.get("truncation", truncation or DEFAULT_TRUNCATION))
    if "mask" not in state:
        state["mask"] = sdf_mask(grid, world.unknown_as, floor_height)
        state["truncation"] = trunc
        np.clip(sdf.values, -trunc, trunc, out=sdf.values)
    old = state["mask"]
    if shadow > 0:
        shadow_behind_hits(grid, depth, intr, np.asarray(T_world_cam, float), shadow, floor_height)
    grid.integrate_depth(depth, intr, np.asarray(T_world_cam, float), floor_height=floor_height)
    new = sdf_mask(grid, world.unknown_as, floor_height)
    flip, boxes = update_sdf(sdf.values, old, new, grid.resolution, trunc)
    state["mask"] = new
    n_flip = int(flip.sum())
    if n_flip:
        world.__dict__.pop("_wbmp_index", None)  # costmap / verifier mesh are stale
    added = int((flip & new).sum()) if n_flip else 0
    if boxes:
        lo = np.min([b[0] for b in boxes], axis=0)
        hi = np.max([b[1] for b in boxes], axis=0)
        wlo, whi = grid.origin + lo * grid.resolution, grid.origin + hi * grid.resolution
    else:
        wlo = whi = None
    return ChangedRegion(n_flip, added, n_flip - added, tuple(boxes), wlo, whi)
