"""The base's 2-D costmap: obstacles of the base's height band and their distance field.

The base box spans z in [0, 0.44] m; every occupied voxel whose centre lies in
``z_band`` blocks it. The band is projected to a 2-D mask and turned into a
Euclidean distance field (m, distance from a cell centre to the nearest
blocked cell's boundary), queried bilinearly. The footprint is checked with the
circles of the model's ``base.footprint_circles`` (a distance >= radius +
clearance at every circle centre keeps the outline clear).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import ndimage

from wbmp.perception.world_map import sdf_mask

#: the base's height band, m: a voxel of the SDF mask with its centre in it blocks the base
Z_BAND = (0.03, 0.50)


def band_blocked(grid, unknown_as: str, xy=(slice(None), slice(None))) -> np.ndarray:
    """Blocked cells (bool, the ``xy`` slices of the grid's columns) of the base band.

    The rule of :meth:`BaseCostmap.from_mask3d` on ``sdf_mask(grid, unknown_as)``, for the
    columns ``xy`` only: a column is blocked when one voxel of :data:`Z_BAND` is in the
    SDF's obstacle mask. A run keeps its costmap up to date with this over the region a
    frame changed (:class:`wbmp.run.motion_check.MotionCheck`).
    """
    zc = grid.axis_centres(2)
    band = (zc >= Z_BAND[0]) & (zc <= Z_BAND[1])
    return sdf_mask(grid, unknown_as, xy=xy)[:, :, band].any(axis=2)


@dataclass(frozen=True)
class BaseCostmap:
    """2-D distance field of the base band.

    Attributes
    ----------
    dist : ndarray (nx, ny)
        Distance in m from each cell centre to the nearest blocked cell (signed:
        negative inside blocked cells).
    origin : ndarray (2,)
        World (x, y) of the lower corner of cell (0, 0), m.
    resolution : float
        Cell size, m.
    blocked : ndarray of bool (nx, ny)
        The projected obstacle mask.
    """

    dist: np.ndarray
    origin: np.ndarray
    resolution: float
    blocked: np.ndarray

    @classmethod
    def from_mask3d(cls, mask, origin, resolution, z_band=Z_BAND) -> BaseCostmap:
        """Project a 3-D occupied mask (nx, ny, nz) over ``z_band`` (m) and build the field.

        Cells outside the map count as blocked (the map bounds are walls).
        """
        mask = np.asarray(mask, bool)
        origin = np.asarray(origin, float)
        zc = origin[2] + (np.arange(mask.shape[2]) + 0.5) * resolution
        band = (zc >= z_band[0]) & (zc <= z_band[1])
        blocked = mask[:, :, band].any(axis=2)
        return cls.from_blocked(blocked, origin[:2], resolution)

    @classmethod
    def from_blocked(cls, blocked, origin, resolution) -> BaseCostmap:
        """Distance field of a 2-D blocked mask, with the map border as an obstacle."""
        b = np.pad(np.asarray(blocked, bool), 1, constant_values=True)
        outside = ndimage.distance_transform_edt(~b) * resolution
        inside = ndimage.distance_transform_edt(b) * resolution
        d = np.where(b, -(inside - 0.5 * resolution), outside - 0.5 * resolution)
        return cls(
            d[1:-1, 1:-1],
            np.asarray(origin, float)[:2],
            float(resolution),
            np.asarray(blocked, bool),
        )

    @property
    def shape(self) -> tuple:
        return self.dist.shape

    def query(self, xy) -> np.ndarray:
        """Bilinear distance (M,) at world points ``xy`` (M, 2), m: the value of
        :meth:`query_with_gradient` (the same arithmetic in the same order, so the same
        values) without the gradient. The footprint checks of the seed searches spend
        most of their time here, so the axes are taken apart and the four corners read
        from the flat field."""
        xy = np.atleast_2d(np.asarray(xy, float))
        return self.query_xy(xy[:, 0], xy[:, 1])

    def query_xy(self, x, y) -> np.ndarray:
        """:meth:`query` at the points (``x``, ``y``) (M,), m."""
        nx, ny = self.dist.shape
        gx_raw = (x - self.origin[0]) / self.resolution - 0.5
        gy_raw = (y - self.origin[1]) / self.resolution - 0.5
        gx = np.minimum(np.maximum(gx_raw, 0.0), nx - 1 - 1e-9)
        gy = np.minimum(np.maximum(gy_raw, 0.0), ny - 1 - 1e-9)
        i, j = gx.astype(np.intp), gy.astype(np.intp)  # floor: g >= 0
        fx, fy = gx - i, gy - j
        ax, ay = 1 - fx, 1 - fy
        row0, row1 = i * ny, np.minimum(i + 1, nx - 1) * ny
        j1 = np.minimum(j + 1, ny - 1)
        d = self._flat
        v = d[row0 + j] * ax * ay + d[row1 + j] * fx * ay + d[row0 + j1] * ax * fy
        v = v + d[row1 + j1] * fx * fy
        ox, oy = (gx - gx_raw) * self.resolution, (gy - gy_raw) * self.resolution
        if ox.any() or oy.any():
            dist_out = np.sqrt(ox * ox + oy * oy)
            v = np.where(dist_out > 1e-12, v - dist_out, v)
        return v

    @cached_property
    def _flat(self) -> np.ndarray:
        """:attr:`dist` as one contiguous row-major vector (nx · ny,), m (built once)."""
        return np.ascontiguousarray(self.dist).ravel()

    def query_with_gradient(self, xy):
        """Bilinear distance (M,) and its gradient (M, 2) at ``xy`` (M, 2), m.

        Outside the band of cell centres the field continues as (value at the
        nearest centre) − (distance to it), so that it keeps decreasing away from
        the map with a gradient pointing back in (the map border is a wall).
        """
        xy = np.atleast_2d(np.asarray(xy, float))
        nx, ny = self.dist.shape
        g_raw = (xy - self.origin) / self.resolution - 0.5
        g = np.clip(g_raw, 0, [nx - 1 - 1e-9, ny - 1 - 1e-9])
        i0 = np.floor(g).astype(int)
        f = g - i0
        i1 = np.minimum(i0 + 1, [nx - 1, ny - 1])
        d = self.dist
        d00, d10 = d[i0[:, 0], i0[:, 1]], d[i1[:, 0], i0[:, 1]]
        d01, d11 = d[i0[:, 0], i1[:, 1]], d[i1[:, 0], i1[:, 1]]
        fx, fy = f[:, 0], f[:, 1]
        v = d00 * (1 - fx) * (1 - fy) + d10 * fx * (1 - fy) + d01 * (1 - fx) * fy + d11 * fx * fy
        gx = ((d10 - d00) * (1 - fy) + (d11 - d01) * fy) / self.resolution
        gy = ((d01 - d00) * (1 - fx) + (d11 - d10) * fx) / self.resolution
        grad = np.stack([gx, gy], axis=1)
        off = (g - g_raw) * self.resolution  # from the point back to the clamped point, m
        dist_out = np.linalg.norm(off, axis=1)
        out = dist_out > 1e-12
        if np.any(out):
            v = np.where(out, v - dist_out, v)
            grad[out] = off[out] / dist_out[out, None]
        return v, grad

    def cell_of(self, xy) -> np.ndarray:
        """Integer cell indices (M, 2) of world points (M, 2) (clipped into the map)."""
        idx = np.floor((np.atleast_2d(xy) - self.origin) / self.resolution).astype(int)
        return np.clip(idx, 0, np.array(self.dist.shape) - 1)

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """World x (nx,) and y (ny,) of the cell centres."""
        nx, ny = self.dist.shape
        return (
            self.origin[0] + (np.arange(nx) + 0.5) * self.resolution,
            self.origin[1] + (np.arange(ny) + 0.5) * self.resolution,
        )


def footprint_points(circles, pose) -> np.ndarray:
    """World (x, y) of footprint circle centres (C, 3: x, y, r) at base pose(s).

    ``pose`` (3,) gives (C, 2); poses (P, 3) give (P, C, 2).
    """
    return np.stack(_footprint_xy(circles, pose), axis=-1)


def _footprint_xy(circles, pose) -> tuple[np.ndarray, np.ndarray]:
    """World x and y (..., C) of the footprint circle centres at base pose(s) (..., 3), m."""
    pose = np.asarray(pose, float)
    x, y, th = pose[..., 0, None], pose[..., 1, None], pose[..., 2, None]
    c, s = np.cos(th), np.sin(th)
    lx, ly = circles[:, 0], circles[:, 1]
    return x + c * lx - s * ly, y + s * lx + c * ly


def footprint_clearance(costmap: BaseCostmap, circles, poses) -> np.ndarray:
    """Smallest (distance - circle radius) (P,) over the footprint, for poses (P, 3)."""
    px, py = _footprint_xy(circles, np.atleast_2d(poses))  # (P, C) each
    d = costmap.query_xy(px.ravel(), py.ravel()).reshape(px.shape) - circles[:, 2]
    return d.min(axis=1)


def free_components(costmap: BaseCostmap, radius: float) -> np.ndarray:
    """Connected-component labels (nx, ny) of cells farther than ``radius`` from obstacles.

    A base whose inscribed circle (``radius`` m) does not fit cannot pass, so two
    poses in different components (label 0 = not free) are not connected.
    """
    free = costmap.dist > radius
    labels, _ = ndimage.label(free)
    return labels
