"""3-D log-odds occupancy grid updated by ray casting.

Voxel ``(i, j, k)`` has its centre at ``origin + (idx + 0.5) * resolution`` and
covers ``origin + idx * res`` to ``origin + (idx + 1) * res``.

Update rule (one frame = one update per voxel, hits win over misses): every
voxel crossed by a ray before its return gets ``l_miss``, the voxel holding the
return gets ``l_hit``; log-odds are clamped to ``[logit(p_min), logit(p_max)]``.
Pixels / readings with no return are ignored (they do not clear; a Kinect "0"
is as often a black or specular surface as free space); depth readings beyond
the sensor's max range clear their ray up to max range without a hit. States follow
map_server: occupied when p > occupied_thresh, free when p < free_thresh,
unknown otherwise (including never observed).

Depth frames use *projective* ray casting: each voxel of the camera frustum is
projected into the depth image and is crossed by that pixel's ray before the
return when its centre is at least one voxel nearer than the measured depth.
That is exact ray traversal at pixel resolution and costs one pass over the
frustum voxels, independent of the number of pixels. Unorganised clouds and
sonar readings are ray-sampled at half-voxel spacing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.camera import backproject, valid_mask
from wbmp.perception.heap import retain_heap
from wbmp.perception.projective import apply_frame, frame_voxels


def logit(p: float) -> float:
    """Log-odds of probability ``p``."""
    return float(np.log(p / (1.0 - p)))


@dataclass(frozen=True)
class OccupancyParams:
    """Sensor model and thresholds (probabilities in (0, 1)).

    Defaults: one hit makes a voxel occupied, one miss makes it free, a voxel
    seen occupied once is freed by two later misses (three once saturated);
    thresholds are map_server's 0.65 / 0.196; clamping as in OctoMap (0.12 / 0.97).
    """

    p_hit: float = 0.85
    p_miss: float = 0.15
    p_min: float = 0.12
    p_max: float = 0.97
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196

    def __post_init__(self):
        for name in ("p_hit", "p_miss", "p_min", "p_max", "occupied_thresh", "free_thresh"):
            v = getattr(self, name)
            if not 0.0 < v < 1.0:
                raise InputError(f"{name} must be in (0, 1), got {v}")
        if not (self.p_miss < 0.5 < self.p_hit and self.free_thresh < self.occupied_thresh):
            raise InputError("need p_miss < 0.5 < p_hit and free_thresh < occupied_thresh")


class OccupancyGrid:
    """Log-odds voxel grid.

    Parameters
    ----------
    origin : (3,) array
        World position (m) of the grid's min corner.
    resolution : float
        Voxel edge (m).
    shape : (3,) ints
        Number of voxels (nx, ny, nz).
    params : OccupancyParams, optional
    logodds : (nx, ny, nz) float32 array, optional
        Initial log-odds, used as given (not copied; a loaded map's memory-mapped
        array); all zero (unknown) when None.
    """

    def __init__(
        self, origin, resolution, shape, params: OccupancyParams | None = None, logodds=None
    ):
        self.origin = np.asarray(origin, float).reshape(3)
        self.resolution = float(resolution)
        if self.resolution <= 0:
            raise InputError(f"resolution must be positive, got {resolution}")
        self.shape = tuple(int(s) for s in shape)
        if len(self.shape) != 3 or min(self.shape) < 1:
            raise InputError(f"shape must be 3 positive ints, got {shape}")
        self.params = params or OccupancyParams()
        p = self.params
        self.l_hit, self.l_miss = logit(p.p_hit), logit(p.p_miss)
        self.l_min, self.l_max = logit(p.p_min), logit(p.p_max)
        self.l_occ, self.l_free = logit(p.occupied_thresh), logit(p.free_thresh)
        if logodds is None:
            self.logodds = np.zeros(self.shape, dtype=np.float32)
        else:
            if logodds.shape != self.shape or logodds.dtype != np.float32:
                raise InputError(
                    f"logodds must be float32 of shape {self.shape}, "
                    f"got {logodds.dtype} {logodds.shape}"
                )
            self.logodds = logodds

    def use_sensor_model(self, p_hit: float, p_miss: float) -> None:
        """From now on fuse returns with these hit / miss probabilities (the log-odds so far
        are kept; ``params`` says the model in use)."""
        self.params = dataclasses.replace(self.params, p_hit=p_hit, p_miss=p_miss)
        self.l_hit, self.l_miss = logit(p_hit), logit(p_miss)

    @classmethod
    def from_bounds(cls, bounds, resolution, params=None) -> OccupancyGrid:
        """Grid covering ``bounds`` ((3,), (3,)) m, rounded up to whole voxels."""
        lo, hi = (np.asarray(b, float).reshape(3) for b in bounds)
        if np.any(hi <= lo):
            raise InputError(f"bounds must have hi > lo, got {lo.tolist()}, {hi.tolist()}")
        shape = np.maximum(np.ceil((hi - lo) / resolution - 1e-9).astype(int), 1)
        return cls(lo, resolution, shape, params)

    # ----------------------------------------------------------- geometry
    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) min and max corner, m."""
        return np.stack([self.origin, self.origin + np.array(self.shape) * self.resolution])

    def axis_centres(self, axis: int) -> np.ndarray:
        """Voxel-centre coordinates (n,) along ``axis``, m."""
        return self.origin[axis] + (np.arange(self.shape[axis]) + 0.5) * self.resolution

    def centres(self, index) -> np.ndarray:
        """World centres (N, 3) of voxel indices (N, 3)."""
        return self.origin + (np.asarray(index, float) + 0.5) * self.resolution

    def flat_centres(self, flat) -> np.ndarray:
        """World centres (K, 3) of flat voxel indices ``flat`` (K,)."""
        ijk = np.column_stack(np.unravel_index(np.asarray(flat, np.int64), self.shape))
        return self.centres(ijk)

    def flat_index(self, points):
        """Flat voxel index (N,) int64 of points (N, 3) and a bool (N,) inside-grid mask."""
        idx = np.floor((np.asarray(points, float) - self.origin) / self.resolution).astype(np.int64)
        ok = np.all((idx >= 0) & (idx < np.array(self.shape)), axis=1)
        flat = np.ravel_multi_index(tuple(idx[ok].T), self.shape)
        return flat, ok

    # ----------------------------------------------------------- states
    def state(self) -> np.ndarray:
        """int8 (nx, ny, nz): 1 occupied, 0 free, -1 unknown."""
        s = np.full(self.shape, -1, dtype=np.int8)
        s[self.logodds > self.l_occ] = 1
        s[self.logodds < self.l_free] = 0
        return s

    def occupied_mask(self, unknown_as: str = "free", xy=None) -> np.ndarray:
        """Bool (nx, ny, nz) of voxels that count as obstacles (``xy``: a pair of x and y
        slices, the mask of those columns only)."""
        if unknown_as not in ("free", "occupied"):
            raise InputError(f"unknown_as must be 'free' or 'occupied', got {unknown_as!r}")
        lo = self.logodds if xy is None else self.logodds[xy[0], xy[1]]
        if unknown_as == "free":
            return lo > self.l_occ
        return lo >= self.l_free

    def counts(self) -> dict:
        """Number of occupied / free / unknown voxels."""
        occ = int(np.count_nonzero(self.logodds > self.l_occ))
        free = int(np.count_nonzero(self.logodds < self.l_free))
        return {"occupied": occ, "free": free, "unknown": int(self.logodds.size) - occ - free}

    def probability(self) -> np.ndarray:
        """Occupancy probability (nx, ny, nz)."""
        return 1.0 / (1.0 + np.exp(-self.logodds.astype(float)))

    # ----------------------------------------------------------- updates
    def apply_update(self, hit_flat, miss_flat) -> None:
        """One-frame update: misses first, then hits (hits win); clamp."""
        lo = self.logodds.reshape(-1)
        miss = np.zeros(lo.size, dtype=bool)
        miss[miss_flat] = True
        hit = np.zeros(lo.size, dtype=bool)
        hit[hit_flat] = True
        miss &= ~hit
        lo[miss] += self.l_miss
        lo[hit] += self.l_hit
        np.clip(lo, self.l_min, self.l_max, out=lo)

    def set_occupied(self, mask, occupied: bool = True) -> None:
        """Force voxels in bool ``mask`` (nx, ny, nz) to the clamped occupied (or free) value."""
        self.logodds[np.asarray(mask, bool)] = self.l_max if occupied else self.l_min

    def free_spheres(self, centres, radii) -> None:
        """Set the voxels whose centre lies in any ball (``centres`` (S, 3) m, ``radii`` (S,) m)
        to the clamped free value ``l_min``.

        Each ball tests only the voxels of its own bounding box, the squared distance as
        ``dx² + dy² + dz²`` from per-axis tables (the same sum, in the same order, as
        ``np.sum((p - c) ** 2, axis=1)`` over the centres ``p``).
        """
        c = np.asarray(centres, float).reshape(-1, 3)
        r = np.broadcast_to(np.asarray(radii, float), (len(c),))
        res, n = self.resolution, np.array(self.shape)
        lo = np.clip(np.floor((c - r[:, None] - self.origin) / res).astype(int), 0, n)
        hi = np.clip(np.ceil((c + r[:, None] - self.origin) / res).astype(int) + 1, 0, n)
        axes = [self.axis_centres(a) for a in range(3)]
        for ci, ri, a, b in zip(c, r, lo, hi, strict=True):
            if np.any(b <= a):
                continue
            dx, dy, dz = ((axes[k][a[k] : b[k]] - ci[k]) ** 2 for k in range(3))
            inside = (dx[:, None, None] + dy[None, :, None]) + dz[None, None, :] <= ri**2
            self.logodds[a[0] : b[0], a[1] : b[1], a[2] : b[2]][inside] = self.l_min

    def free_box(self, T_world_box, lo, hi) -> None:
        """Set the voxels whose centre lies in a box to the clamped free value ``l_min``.

        The box is ``[lo, hi]`` ((3,), (3,) m) in its own frame, posed by ``T_world_box``
        (4, 4); only the voxels of its world bounding box are tested.
        """
        T = np.asarray(T_world_box, float)
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        corners = np.array(
            [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
        )
        w = corners @ T[:3, :3].T + T[:3, 3]
        res, n = self.resolution, np.array(self.shape)
        a = np.clip(np.floor((w.min(0) - self.origin) / res).astype(int), 0, n)
        b = np.clip(np.ceil((w.max(0) - self.origin) / res).astype(int) + 1, 0, n)
        if np.any(b <= a):
            return
        X, Y, Z = np.meshgrid(*(self.axis_centres(k)[a[k] : b[k]] for k in range(3)), indexing="ij")
        local = (np.stack([X, Y, Z], axis=-1) - T[:3, 3]) @ T[:3, :3]
        inside = np.all((local >= lo) & (local <= hi), axis=-1)
        self.logodds[a[0] : b[0], a[1] : b[1], a[2] : b[2]][inside] = self.l_min

    def integrate_rays(self, origins, ends, hit=None, floor_height=None) -> None:
        """Ray-sampled update from sensor origins to end points.

        Parameters
        ----------
        origins : (3,) or (N, 3) array, m
        ends : (N, 3) array, m
        hit : (N,) bool, optional
            False for max-range readings (clear the ray, no hit); default all True.
        floor_height : float, optional
            End points below this world z are not inserted as hits (the floor).
        """
        ends = np.asarray(ends, float).reshape(-1, 3)
        org = np.broadcast_to(np.asarray(origins, float), ends.shape)
        hit = np.ones(len(ends), bool) if hit is None else np.asarray(hit, bool)
        res = self.resolution
        # one ray per (origin voxel, end voxel)
        key = np.floor(np.hstack([ends, org]) / res).astype(np.int64)
        _, first = np.unique(key, axis=0, return_index=True)
        e, o = ends[first], org[first]
        vec = e - o
        length = np.linalg.norm(vec, axis=1)
        step = 0.5 * res
        n = np.maximum(np.floor((length - res) / step).astype(np.int64), 0)
        ray = np.repeat(np.arange(len(e)), n)
        start = np.cumsum(n) - n
        k = np.arange(n.sum()) - np.repeat(start, n)
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = (k + 0.5) * step / length[ray]
        samples = o[ray] + frac[:, None] * vec[ray]
        miss_flat, _ = self.flat_index(samples)
        pts = ends[hit]
        if floor_height is not None:
            pts = pts[pts[:, 2] >= floor_height]
        hit_flat, _ = self.flat_index(pts)
        self.apply_update(hit_flat, miss_flat)

    def integrate_cloud(self, points, sensor_origin, max_range=None, floor_height=None) -> None:
        """Insert a world point cloud (N, 3) seen from ``sensor_origin`` (3,)."""
        pts = np.asarray(points, float).reshape(-1, 3)
        pts = pts[np.isfinite(pts).all(axis=1)]
        if max_range is not None:
            pts = pts[np.linalg.norm(pts - sensor_origin, axis=1) <= max_range]
        self.integrate_rays(sensor_origin, pts, floor_height=floor_height)

    def integrate_depth(
        self, depth, intr, T_world_cam, floor_height=None, clear_beyond_range=True
    ) -> None:
        """Insert a depth image (H, W) m seen from optical-frame pose ``T_world_cam`` (4, 4).

        See the module docstring for the projective ray-casting rule. Depth in
        ``[intr.min_range, intr.max_range]`` gives hits; 0 / NaN / below
        ``min_range`` is no return (ignored). A reading beyond ``max_range`` is
        a real but too noisy return: with ``clear_beyond_range`` its ray is
        cleared up to ``max_range`` and no hit is inserted.

        With ``clear_beyond_range`` (the default) the frame goes through
        :func:`wbmp.perception.projective.frame_voxels` (float32 pixel tables, the
        frustum slab by slab, the clamp on touched voxels only: ~3x faster); its
        log-odds equal :meth:`integrate_depth_raycast`'s except where float32
        rounding moves a voxel centre or a return across a pixel or voxel border
        (<= 1e-4 of the voxels, tested). Without, the float64 reference below runs.
        """
        if not clear_beyond_range:
            self.integrate_depth_raycast(depth, intr, T_world_cam, floor_height, False)
            return
        retain_heap()  # see wbmp.perception.heap: a frame's temporaries stay mapped
        T = np.asarray(T_world_cam, float)
        apply_frame(self, frame_voxels(self, depth, intr, T, floor_height))

    def integrate_depth_raycast(
        self, depth, intr, T_world_cam, floor_height=None, clear_beyond_range=True
    ) -> None:
        """:meth:`integrate_depth` in float64: per-point hits (back-projected returns) and
        misses over one whole frustum box; the reference the projective fusion is tested on."""
        depth = np.asarray(depth, float)
        valid = valid_mask(depth, intr)
        d = np.where(valid, depth, 0.0)
        if clear_beyond_range:
            with np.errstate(invalid="ignore"):
                far = np.isfinite(depth) & (depth > intr.max_range)
            d[far] = intr.max_range + self.resolution
        d = d.astype(np.float32)
        T = np.asarray(T_world_cam, float)
        pts = backproject(depth, intr, T)
        if floor_height is not None:
            pts = pts[pts[:, 2] >= floor_height]
        hit_flat, _ = self.flat_index(pts)
        if not (d > 0).any():
            return
        miss_flat = self._frustum_free(d, intr, T, float(d.max()))
        self.apply_update(hit_flat, miss_flat)

    def _frustum_free(self, d, intr, T, zmax):
        """Flat indices of voxels in front of the measured depth ``d`` (H, W)."""
        res = self.resolution
        R, t = T[:3, :3], T[:3, 3]
        corners_c = (
            np.array(
                [
                    [u, v, 1.0]
                    for u in (-intr.cx / intr.fx, (intr.width - intr.cx) / intr.fx)
                    for v in (-intr.cy / intr.fy, (intr.height - intr.cy) / intr.fy)
                ]
            )
            * zmax
        )
        pw = np.vstack([corners_c @ R.T + t, t])
        lo = np.clip(np.floor((pw.min(0) - self.origin) / res).astype(int), 0, self.shape)
        hi = np.clip(np.ceil((pw.max(0) - self.origin) / res).astype(int) + 1, 0, self.shape)
        if np.any(hi <= lo):
            return np.zeros(0, np.int64)
        # camera-frame coordinates of the voxel centres as a sum of three 1-D terms
        a0 = R.T @ (self.origin + (lo + 0.5) * res - t)
        ax = [R.T[:, a] * res for a in range(3)]
        ii = [np.arange(hi[a] - lo[a], dtype=np.float32) for a in range(3)]
        comp = []
        for c in range(3):
            comp.append(
                (a0[c] + ii[0] * ax[0][c]).astype(np.float32)[:, None, None]
                + (ii[1] * ax[1][c]).astype(np.float32)[None, :, None]
                + (ii[2] * ax[2][c]).astype(np.float32)[None, None, :]
            )
        x, y, z = comp
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.float32(1.0) / z
            u = np.rint(x * inv * np.float32(intr.fx) + np.float32(intr.cx))
            v = np.rint(y * inv * np.float32(intr.fy) + np.float32(intr.cy))
        inimg = (z > 0) & (u >= 0) & (u < intr.width) & (v >= 0) & (v < intr.height)
        sel = np.flatnonzero(inimg)
        dm = d[v.reshape(-1)[sel].astype(np.int64), u.reshape(-1)[sel].astype(np.int64)]
        free = (dm > 0) & (z.reshape(-1)[sel] < dm - np.float32(res))
        loc = np.unravel_index(sel[free], tuple(hi - lo))
        return np.ravel_multi_index(tuple(loc[a] + lo[a] for a in range(3)), self.shape)

    # ----------------------------------------------------------- io
    def save(self, path, **extra) -> None:
        """Save to ``.npz`` (origin, resolution, logodds, thresholds, extra arrays)."""
        p = self.params
        np.savez_compressed(
            path,
            origin=self.origin,
            resolution=self.resolution,
            logodds=self.logodds,
            state=self.state(),
            params=np.array(
                [p.p_hit, p.p_miss, p.p_min, p.p_max, p.occupied_thresh, p.free_thresh]
            ),
            **extra,
        )

    @classmethod
    def load(cls, path) -> OccupancyGrid:
        """Load a grid written by :meth:`save`."""
        with np.load(path) as f:
            pr = OccupancyParams(*[float(x) for x in f["params"]])
            g = cls(f["origin"], float(f["resolution"]), f["logodds"].shape, pr)
            g.logodds[...] = f["logodds"]
        return g
