"""The perceived world: the maps a problem implies, as one value (:class:`World`).

A :class:`World` is what perception hands the planner: the log-odds occupancy grid,
its signed distance field, the base costmap when a map file carried one, and the
ground-truth primitives (for reports only; the planner never reads them). It is
frozen: nothing is attached to it from outside. What is *derived* from it lives in
objects with one owner each: the planner's per-world index
(:class:`wbmp.planning.index.WorldIndex`: costmap, verifier mesh, contexts) and a
run's incremental fusion state (:class:`wbmp.perception.incremental.MapFusion`,
the only thing that changes the grid and SDF values in place during a run).
:func:`wbmp.perception.build.build_world` builds a world from a problem.

Floor rule: the base drives on z = 0, so in the SDF mask the voxels with centre
below ``floor_height`` (default 0.05 m) count as obstacles only when they are
known occupied, never because they are unknown (:func:`sdf_mask`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import world_aabb
from wbmp.perception.sdf import SignedDistanceField

#: voxels with centre below this height (m) count as obstacles only when known occupied
FLOOR_HEIGHT = 0.05


@dataclass(frozen=True, eq=False)
class World:
    """The perceived world handed to the planner (a value: its fields are never reassigned).

    The arrays of ``grid`` and ``sdf`` change in place only through a run's
    :class:`wbmp.perception.incremental.MapFusion`; everything derived from them (the
    planner's costmap, verifier mesh and contexts) is kept by its owner, not here.

    Attributes
    ----------
    bounds : (2, 3) array, m
    resolution : float, m
    grid : OccupancyGrid
    sdf : SignedDistanceField
    primitives : list of Box / Cylinder / Sphere (ground truth)
    clouds : sequence of (N, 3) world point arrays (simulated and real; a
        :class:`~wbmp.perception.clouds.FrameClouds` from ``build_world``: each frame
        back-projected when first read; viewers only, planning never reads them)
    timings : dict, s per stage
    unknown_as : str
    costmap : wbmp.perception.costmap.BaseCostmap or None
        The base costmap, when it came with the world (a map file); else the
        planner's index builds it.
    wall_height : float or None
        Height of the extruded ROS map walls, m (None without a ROS map).
    """

    bounds: np.ndarray
    resolution: float
    grid: OccupancyGrid
    sdf: SignedDistanceField
    primitives: list = field(default_factory=list)
    clouds: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    unknown_as: str = "free"
    costmap: object = None
    wall_height: float | None = None


def voxelise(grid: OccupancyGrid, prims) -> np.ndarray:
    """Bool (nx, ny, nz): voxels whose centre lies inside a primitive.

    An upright box or cylinder (local z along world ±z, any yaw) is a 2-D
    footprint extruded over a z range: its footprint is tested on one layer of
    centres and its z range on one column, instead of every voxel of its box.
    """
    mask = np.zeros(grid.shape, bool)
    res, n = grid.resolution, np.array(grid.shape)
    for prim in prims:
        lo, hi = world_aabb(prim)
        i0 = np.clip(np.floor((lo - grid.origin) / res).astype(int), 0, n)
        i1 = np.clip(np.ceil((hi - grid.origin) / res).astype(int) + 1, 0, n)
        if np.any(i1 <= i0):
            continue
        axes = [grid.axis_centres(a)[i0[a] : i1[a]] for a in range(3)]
        R, p = prim.T[:3, :3], prim.T[:3, 3]
        sub = mask[i0[0] : i1[0], i0[1] : i1[1], i0[2] : i1[2]]
        if _upright(prim):
            X, Y = np.meshgrid(axes[0], axes[1], indexing="ij")
            layer = np.stack([X, Y, np.full(X.shape, p[2])], axis=-1)  # at the centre height
            foot = prim.local_inside((layer - p) @ R)  # (x, y) inside the footprint
            hz = prim.half_extents[2]
            span = np.abs((axes[2] - p[2]) * R[2, 2]) <= hz
            sub |= foot[:, :, None] & span[None, None, :]
            continue
        X, Y, Z = np.meshgrid(*axes, indexing="ij")
        pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
        sub |= prim.local_inside((pts - p) @ R).reshape(X.shape)
    return mask


def _upright(prim) -> bool:
    """A box or cylinder whose local z axis is the world's ±z (rotated about z only)."""
    R = prim.T[:3, :3]
    kind = type(prim).__name__
    return kind in ("Box", "Cylinder") and R[2, 0] == R[2, 1] == R[0, 2] == R[1, 2] == 0.0


#: how a problem may count unseen voxels (``world.unknown``): ``observe`` plans through them
#: as ``free`` does, and keeps the arm's final approach in observed space
#: (:mod:`wbmp.planning.seed.observe`)
UNKNOWN_MODES = ("free", "occupied", "observe")


def unknown_as(mode: str) -> str:
    """How the map counts unseen voxels (``"free"`` or ``"occupied"``) for the problem's
    ``world.unknown`` ``mode`` (one of :data:`UNKNOWN_MODES`)."""
    return "free" if mode == "observe" else mode


def sdf_mask(
    grid: OccupancyGrid, unknown_as="free", floor_height=FLOOR_HEIGHT, xy=None
) -> np.ndarray:
    """Obstacle mask for the SDF: ``unknown_as`` above the floor layer, known-occupied below.

    ``xy``: a pair of slices of the grid's x and y axes (the mask of those columns only);
    None: the whole grid, (nx, ny, nz).
    """
    mask = grid.occupied_mask(unknown_as, xy)
    low = grid.axis_centres(2) < floor_height
    if low.any():
        lo = grid.logodds if xy is None else grid.logodds[xy[0], xy[1]]
        mask[:, :, low] = lo[:, :, low] > grid.l_occ
    return mask
