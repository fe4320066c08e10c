"""How much of a motion's swept volume lies in space no sensor has observed.

A voxel is *unseen* when the map holds no evidence either way: its log-odds lie
between the free and the occupied thresholds (``OccupancyGrid.state() == -1``).
That is mostly log-odds 0, never observed (the grid starts at 0 and only a ray
through a voxel or a return in it changes it), plus the few voxels whose hits and
misses cancel. With ``unknown: free`` the planner drives through such space as if
it were empty; this module measures how much of it the motion sweeps.

The swept volume is voxelised on the map's grid: at every ``stride``-th sample,
the voxels whose centres lie within half a voxel of the robot's body -- its
collision spheres (arm, mast, Kinect) and the base box -- are collected; the
floor layer (centres below ``FLOOR_HEIGHT``) is left out (the base stands on it),
and so is the body's space at the start (the robot stands there: it is free).
At 0.01 s samples and stride 2 the body moves at most 2 cm (1 m/s) between
checked samples, less than half a 5 cm voxel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: floor layer left out of the swept volume, m (as wbmp.perception.world_map.FLOOR_HEIGHT)
FLOOR_HEIGHT = 0.05


@dataclass(frozen=True)
class UnseenReport:
    """Unseen part of a motion's swept volume.

    Attributes
    ----------
    swept_m3 : float
        Volume of the voxels the body sweeps, m³.
    unseen_m3 : float
        Of it, the volume of unseen voxels, m³.
    first_t_s : float or None
        First sample time (s) at which the body reaches an unseen voxel.
    first_xyz : ndarray (3,) or None
        Centroid (m) of the unseen voxels the body reaches at ``first_t_s``.
    lo, hi : ndarray (3,) or None
        World bounding box (m) of all unseen swept voxels.
    """

    swept_m3: float
    unseen_m3: float
    first_t_s: float | None = None
    first_xyz: np.ndarray | None = None
    lo: np.ndarray | None = None
    hi: np.ndarray | None = None

    @property
    def warning(self) -> str | None:
        """One line for ``Solution.warnings`` (None when nothing unseen is swept)."""
        if self.unseen_m3 <= 0.0:
            return None
        x, y, z = self.first_xyz
        return (
            f"unseen space: the motion sweeps {self.unseen_m3:.3f} m³ no sensor has observed "
            f"(of {self.swept_m3:.2f} m³ swept), first at t = {self.first_t_s:.2f} s near "
            f"({x:.2f}, {y:.2f}, {z:.2f}) m"
        )

    def metrics(self) -> dict:
        """``metrics.extra`` entries: ``swept_m3``, ``unseen_swept_m3``, ``unseen_first_t_s``
        and ``unseen_first_{x,y,z}_m`` (None when nothing unseen is swept)."""
        f = self.first_xyz if self.first_xyz is not None else (None, None, None)
        return {
            "swept_m3": self.swept_m3,
            "unseen_swept_m3": self.unseen_m3,
            "unseen_first_t_s": self.first_t_s,
            "unseen_first_x_m": None if f[0] is None else float(f[0]),
            "unseen_first_y_m": None if f[1] is None else float(f[1]),
            "unseen_first_z_m": None if f[2] is None else float(f[2]),
        }


def _sphere_voxels(grid, centres, radii, dilate) -> np.ndarray:
    """Voxel indices (N, 3) whose centres lie within radius + ``dilate`` of the sphere centres
    (S, 3), radii (S,) m; a voxel reached by several spheres appears once per sphere.

    Each sphere is tested against the cube of ``ceil(reach / res)`` voxels round the voxel
    of its centre (a voxel centre within ``reach`` lies in it), the spheres of one cube size
    together.
    """
    res = grid.resolution
    centres = np.asarray(centres, float).reshape(-1, 3)
    reach = np.asarray(radii, float) + dilate
    half = np.ceil(reach / res).astype(np.int64)
    base = np.floor((centres - grid.origin) / res).astype(np.int64)  # (S, 3)
    out = []
    for n in np.unique(half):
        sel = np.flatnonzero(half == n)
        r = np.arange(-n, n + 1)
        off = np.stack(np.meshgrid(r, r, r, indexing="ij"), -1).reshape(-1, 3)
        idx = base[sel, None, :] + off[None, :, :]  # (s, O, 3)
        ctr = grid.origin + (idx + 0.5) * res
        ok = np.sum((ctr - centres[sel, None, :]) ** 2, axis=-1) <= (reach[sel] ** 2)[:, None]
        out.append(idx[ok])
    return np.concatenate(out) if out else np.zeros((0, 3), np.int64)


def _box_voxels(grid, pose, box_lo, box_hi, dilate) -> np.ndarray:
    """Voxel indices (N, 3) whose centres lie in the base box, grown by ``dilate`` (m),
    at ``pose``."""
    res = grid.resolution
    x, y, th = (float(v) for v in pose)
    c, s = np.cos(th), np.sin(th)
    lo, hi = np.asarray(box_lo, float) - dilate, np.asarray(box_hi, float) + dilate
    corners = np.array([[a, b] for a in (lo[0], hi[0]) for b in (lo[1], hi[1])])
    wx = x + c * corners[:, 0] - s * corners[:, 1]
    wy = y + s * corners[:, 0] + c * corners[:, 1]
    wlo = np.array([wx.min(), wy.min(), lo[2]])
    whi = np.array([wx.max(), wy.max(), hi[2]])
    i0 = np.floor((wlo - grid.origin) / res).astype(np.int64)
    i1 = np.ceil((whi - grid.origin) / res).astype(np.int64)
    ax = [np.arange(i0[a], i1[a] + 1) for a in range(3)]
    idx = np.stack(np.meshgrid(*ax, indexing="ij"), -1).reshape(-1, 3)
    ctr = grid.origin + (idx + 0.5) * res
    dx, dy = ctr[:, 0] - x, ctr[:, 1] - y
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    inside = (lx >= lo[0]) & (lx <= hi[0]) & (ly >= lo[1]) & (ly <= hi[1])
    inside &= (ctr[:, 2] >= lo[2]) & (ctr[:, 2] <= hi[2])
    return idx[inside]


def _inside_flat(grid, idx) -> np.ndarray:
    """Flat indices (unique) of voxel indices ``idx`` (N, 3) inside the grid, above the
    floor layer."""
    return np.unique(_flat(grid, idx))


def _flat(grid, idx) -> np.ndarray:
    """Flat indices (repeats kept) of voxel indices ``idx`` (N, 3) inside the grid, above
    the floor layer."""
    ok = np.all((idx >= 0) & (idx < np.array(grid.shape)), axis=1)
    idx = idx[ok]
    idx = idx[grid.origin[2] + (idx[:, 2] + 0.5) * grid.resolution >= FLOOR_HEIGHT]
    return np.ravel_multi_index(tuple(idx.T), grid.shape)


def arm_spheres(robot) -> np.ndarray:
    """Bool (S,): the collision spheres that move with the arm's joints (not the column,
    mast or Kinect, fixed on the base)."""
    q = robot.home(np.zeros(3))
    moved = q.copy()
    moved[3:] += 0.3
    d = np.linalg.norm(robot.sphere_centres(moved) - robot.sphere_centres(q), axis=1)
    return d > 1e-6


def arm_voxels(grid, robot, q, mask, dilate=None) -> np.ndarray:
    """Flat indices (unique) of the voxels the spheres ``mask`` (S,) bool (e.g.
    :func:`arm_spheres`) reach at ``q`` (9,), floor layer and outside the grid left out
    (``dilate`` as :func:`body_voxels`)."""
    d = 0.5 * grid.resolution if dilate is None else float(dilate)
    centres = np.asarray(robot.sphere_centres(np.asarray(q, float)), float)[mask]
    if not len(centres):
        return np.zeros(0, np.int64)
    return _inside_flat(grid, _sphere_voxels(grid, centres, robot.sphere_radii[mask], d))


def body_voxels(grid, robot, q, dilate=None) -> np.ndarray:
    """Flat indices (unique) of the grid voxels the robot's body at ``q`` (9,) reaches,
    floor layer and voxels outside the grid left out.

    ``dilate`` (m, default half a voxel: every voxel the body touches): a voxel counts
    when its centre lies within the body grown by it (0: centres inside the body)."""
    return np.unique(_body_flat(grid, robot, q, dilate))


def _body_flat(grid, robot, q, dilate=None) -> np.ndarray:
    """:func:`body_voxels` with repeats (a voxel reached by several parts)."""
    return _bodies_flat(grid, robot, np.asarray(q, float)[None], dilate)


#: rows of a motion voxelised together by :func:`unseen_swept` (memory: ~2 MB a row)
SWEEP_CHUNK = 16


def _bodies_flat(grid, robot, Q, dilate=None) -> np.ndarray:
    """Flat indices (repeats kept) of the voxels the body reaches at any of ``Q`` (R, 9):
    the spheres of all rows in one :func:`_sphere_voxels`."""
    d = 0.5 * grid.resolution if dilate is None else float(dilate)
    C = np.concatenate([np.asarray(robot.sphere_centres(q), float) for q in Q])
    radii = np.tile(robot.sphere_radii, len(Q))
    parts = [_sphere_voxels(grid, C, radii, d)]
    parts += [_box_voxels(grid, q[:3], *robot.base_box, d) for q in Q]
    return _flat(grid, np.vstack(parts))


def unseen_swept(grid, robot, t, Q, stride: int = 2) -> UnseenReport:
    """Measure the unseen part of the volume swept by ``Q`` (M, 9) at times ``t`` (M,) s.

    Parameters
    ----------
    grid : wbmp.perception.occupancy.OccupancyGrid
    robot : wbmp.robot.Robot
    t : (M,) s
    Q : (M, 9)
    stride : int
        Every this many samples are voxelised (the last one always).
    """
    t, Q = np.asarray(t, float), np.atleast_2d(np.asarray(Q, float))
    lo = grid.logodds.reshape(-1)
    swept = np.zeros(lo.size, bool)
    first_t, first_xyz = None, None
    rows = list(range(0, len(Q), max(int(stride), 1)))
    if rows and rows[-1] != len(Q) - 1:
        rows.append(len(Q) - 1)
    # the body's space at the start is free: the robot stands there
    start = np.zeros(lo.size, bool)
    start[_body_flat(grid, robot, Q[0])] = True
    done = 0
    while done < len(rows) and first_t is None:  # row by row until the first unseen voxel
        i = rows[done]
        done += 1
        v = _body_flat(grid, robot, Q[i])
        v = v[~start[v]]
        swept[v] = True
        u = np.unique(v[(lo[v] >= grid.l_free) & (lo[v] <= grid.l_occ)])
        if len(u):
            first_t = float(t[i])
            first_xyz = grid.flat_centres(u).mean(0)
    for j in range(done, len(rows), SWEEP_CHUNK):  # then the rest, many rows at once
        v = _bodies_flat(grid, robot, Q[rows[j : j + SWEEP_CHUNK]])
        swept[v[~start[v]]] = True
    unseen = swept & (lo >= grid.l_free) & (lo <= grid.l_occ)
    vox = grid.resolution**3
    box_lo = box_hi = None
    if unseen.any():
        c = grid.flat_centres(np.flatnonzero(unseen))
        box_lo, box_hi = c.min(0), c.max(0)
    return UnseenReport(
        float(swept.sum() * vox), float(unseen.sum() * vox), first_t, first_xyz, box_lo, box_hi
    )
