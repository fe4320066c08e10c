"""Incremental map updates: fuse one depth frame, update the SDF only where it can change.

Truncation makes the update local. With the field clipped to ``[-D, D]`` (m), a
voxel whose (clipped) value changes lies within ``D`` (+ half a voxel) of a voxel
whose obstacle state flipped: every other voxel keeps the same nearest obstacle /
free voxel within ``D``. So the update

1. fuses the frame into the log-odds grid by projection
   (:mod:`wbmp.perception.projective`: hits, misses and the optional shadow in one
   pass over the frustum voxels), which also says which voxels it touched;
2. finds, among the touched voxels only, those whose SDF-mask state flipped (the
   mask is kept from frame to frame) and groups them in ``BLOCK``³ blocks;
3. for each connected group of blocks, computes the clipped SDF on the group's box
   padded by ``r = ceil(D / res + 1/2)`` voxels with the truncated separable EDT of
   :mod:`wbmp.perception.truncated_edt` (features looked up ``r`` voxels further out).

The result equals ``SignedDistanceField.from_occupancy(mask)`` of the whole grid
clipped to ``[-D, D]`` bit for bit (tested). Voxblox [1] updates its ESDF
incrementally in the same spirit (a bounded wavefront from changed voxels).

[1] H. Oleynikova et al., "Voxblox: Incremental 3D Euclidean Signed Distance Fields
    for on-board MAV planning", IROS 2017.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from wbmp.perception.camera import KinectIntrinsics
from wbmp.perception.projective import apply_frame, frame_pixels, frame_voxels
from wbmp.perception.sensor_model import apply_frame_ranged, new_surface
from wbmp.perception.truncated_edt import clipped_signed_box, reach
from wbmp.perception.world_map import FLOOR_HEIGHT, sdf_mask
from wbmp.transforms import pose_wxyz_to_matrix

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


def _boxes(flat, shape):
    """Index boxes [lo, hi) of connected groups of BLOCK³ blocks holding the voxels ``flat``."""
    shape = np.array(shape)
    idx = np.stack(np.unravel_index(flat, tuple(shape)), axis=1)
    nb = -(-shape // BLOCK)
    blk = idx // BLOCK
    blocks = np.zeros(tuple(nb), bool)
    blocks[tuple(blk.T)] = True
    # blocks that touch (26-neighbours) form one group; overlapping boxes are fine
    # (each written box is exact on its own)
    labels, _ = ndimage.label(blocks, structure=np.ones((3, 3, 3), bool))
    lab = labels[tuple(blk.T)]
    order = np.argsort(lab, kind="stable")
    lab, idx = lab[order], idx[order]
    cuts = np.flatnonzero(np.diff(lab)) + 1
    out = []
    for part in np.split(idx, cuts):
        out.append((part.min(0), part.max(0) + 1))  # tight box of the group's voxels
    return out


def update_sdf_at(values, mask, flipped, res: float, trunc: float) -> list:
    """Update clipped SDF ``values`` in place after the voxels ``flipped`` changed in ``mask``.

    Parameters
    ----------
    values : ndarray (nx, ny, nz), m
        SDF already clipped to ``[-trunc, trunc]``, for the mask before the flips.
    mask : bool ndarray (nx, ny, nz)
        Obstacle mask after the flips.
    flipped : ndarray int (K,)
        Flat indices of the voxels whose state changed.
    res, trunc : float
        Voxel edge and truncation, m.

    Returns
    -------
    list of (lo, hi) index boxes (int tuples) whose values were recomputed
    """
    if not len(flipped):
        return []
    pad = reach(res, trunc)
    shape = np.array(mask.shape)
    boxes = []
    for lo, hi in _boxes(flipped, mask.shape):
        w_lo, w_hi = np.maximum(lo - pad, 0), np.minimum(hi + pad, shape)
        e_lo, e_hi = np.maximum(w_lo - pad, 0), np.minimum(w_hi + pad, shape)
        sub = mask[e_lo[0] : e_hi[0], e_lo[1] : e_hi[1], e_lo[2] : e_hi[2]]
        values[w_lo[0] : w_hi[0], w_lo[1] : w_hi[1], w_lo[2] : w_hi[2]] = clipped_signed_box(
            sub, w_lo - e_lo, w_hi - e_lo, res, trunc
        )
        boxes.append((tuple(int(v) for v in w_lo), tuple(int(v) for v in w_hi)))
    return boxes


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
    return flip, update_sdf_at(values, new_mask, np.flatnonzero(flip), res, trunc)


def _mask_state(grid, flat, unknown_as, floor_height) -> np.ndarray:
    """SDF-mask state (bool) of the flat voxel indices ``flat`` (the rule of ``sdf_mask``)."""
    lo = grid.logodds.reshape(-1)[flat]
    above = lo > grid.l_occ if unknown_as == "free" else lo >= grid.l_free
    k = flat % grid.shape[2]
    low = grid.origin[2] + (k + 0.5) * grid.resolution < floor_height
    return np.where(low, lo > grid.l_occ, above)


class MapFusion:
    """A run's incremental fusion of depth frames into one world (its only writer).

    The world's grid and SDF arrays change in place, frame by frame; this object keeps
    the state that makes the update local (the SDF's obstacle mask, the truncation) and
    is owned by whoever fuses the frames (a run, :func:`wbmp.run.loop.run`). Anything
    else derived from the map (the planner's costmap and verifier mesh) is stale once a
    frame changed it: :meth:`integrate` says so (``ChangedRegion.changed``) and the
    owner of that index rebuilds it.

    Parameters
    ----------
    world : wbmp.perception.World
    truncation : float, optional
        SDF truncation D in m (default :data:`DEFAULT_TRUNCATION`): from the first frame
        on the SDF is clipped to ``[-D, D]``.
    floor_height : float, optional
        Returns below it are not hits (default: the world's floor rule, 0.05 m).
    sensor : wbmp.perception.sensor_model.RangeSensorModel, optional
        Weigh each return by its depth and cast shadows behind new surfaces only
        (:mod:`wbmp.perception.sensor_model`; a run's frames); None: the grid's own
        fixed hit / miss log-odds, a shadow behind every return.
    """

    def __init__(self, world, truncation=None, floor_height=None, sensor=None):
        self.world = world
        self.sensor = sensor
        self.truncation = float(truncation or DEFAULT_TRUNCATION)
        self.floor_height = FLOOR_HEIGHT if floor_height is None else float(floor_height)
        self.mask = None  # the SDF mask, from the first frame on

    def integrate(self, depth, pose, intrinsics=None, shadow=0.0) -> ChangedRegion:
        """Fuse a depth frame (H, W) m seen from ``pose`` and update the SDF where it changed.

        ``pose`` is the optical-frame pose in world, (4, 4) or ``[x, y, z, qw, qx, qy, qz]``;
        ``intrinsics`` a KinectIntrinsics (Kinect v1 by default; its size follows
        ``depth``); ``shadow`` (m): also count that depth behind each return as (weakly)
        occupied until seen free (the unseen back of a new object,
        :mod:`wbmp.perception.projective`; 0: no). See the module docstring.
        """
        T = np.asarray(pose, float)
        if T.shape == (7,):
            T = pose_wxyz_to_matrix(T)
        world = self.world
        depth = np.asarray(depth, float)
        intr = KinectIntrinsics.from_any(intrinsics).replace(
            height=depth.shape[0], width=depth.shape[1]
        )
        grid, sdf, floor = world.grid, world.sdf, self.floor_height
        self._start()
        if self.sensor is None:
            fv = frame_voxels(grid, depth, intr, T, floor, shadow)
            apply_frame(grid, fv)
        else:
            src = None
            px = frame_pixels(grid, depth, intr, T, floor)  # binned once for both
            if shadow > 0 and self.sensor.known_shadow:
                src = new_surface(grid, sdf.values, depth, intr, T, floor, self.sensor, px)
            fv = frame_voxels(grid, depth, intr, T, floor, shadow, source=src, pixels=px)
            apply_frame_ranged(grid, fv, T, self.sensor)
        return self._update(fv.touched)

    def presume(self, flat, logodds: float) -> ChangedRegion:
        """Set the log-odds of voxels ``flat`` (K,) flat indices to ``logodds`` -- a
        presumption, not an observation (e.g. unseen space taken as occupied until a
        sensor sees it: :mod:`wbmp.run.lookahead`) -- and update the SDF there."""
        flat = np.asarray(flat, np.int64).reshape(-1)
        self._start()
        self.world.grid.logodds.reshape(-1)[flat] = logodds
        return self._update(flat)

    def _start(self) -> None:
        """Keep the SDF mask and clip the SDF, before the first update."""
        if self.mask is None:
            world, trunc = self.world, self.truncation
            self.mask = sdf_mask(world.grid, world.unknown_as, self.floor_height)
            np.clip(world.sdf.values, -trunc, trunc, out=world.sdf.values)

    def _update(self, touched) -> ChangedRegion:
        """Flip the SDF mask of the ``touched`` (K,) voxels that changed state and
        recompute the clipped SDF round them."""
        world, mask = self.world, self.mask
        grid, sdf, trunc = world.grid, world.sdf, self.truncation
        now = _mask_state(grid, touched, world.unknown_as, self.floor_height)
        flat_mask = mask.reshape(-1)
        flipped = touched[now != flat_mask[touched]]
        flat_mask[flipped] = now[now != flat_mask[touched]]
        boxes = update_sdf_at(sdf.values, mask, flipped, grid.resolution, trunc)
        n_flip = len(flipped)
        added = int(flat_mask[flipped].sum())
        if boxes:
            lo = np.min([b[0] for b in boxes], axis=0)
            hi = np.max([b[1] for b in boxes], axis=0)
            wlo, whi = grid.origin + lo * grid.resolution, grid.origin + hi * grid.resolution
        else:
            wlo = whi = None
        return ChangedRegion(n_flip, added, n_flip - added, tuple(boxes), wlo, whi)
