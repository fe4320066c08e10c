"""Independent verification of a motion with coal, on the URDF collision geometry.

Nothing here uses the optimiser's spheres or the SDF values: the motion is
resampled so that no point of the robot travels more than ``max_step`` between
samples, and at every sample coal measures the exact distance between every
collision geometry of the URDF (base box, capsules, Kinect) and

* the occupied map, as a triangle mesh of the occupied voxels' outer faces
  (a BVH, so one query costs microseconds); a geometry whose centre lies in an
  occupied voxel counts as penetrating;
* the ground-truth primitives, when the problem has them;
* the robot itself (the URDF's self-collision pairs).

A broad phase skips geometry far from the map (voxel distance transform); the
clearance reported is capped at ``far`` (m).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from scipy import ndimage

log = logging.getLogger("wbmp")


@dataclass(frozen=True)
class VerifyReport:
    """Result of :func:`verify_motion`.

    Attributes
    ----------
    ok : bool
        No penetration of the map, the true obstacles or the robot itself
        (clearances >= ``-tolerance``).
    min_clearance_map, min_clearance_truth, min_clearance_self : float
        Smallest distances in m (``far`` when nothing was near; truth is None when
        the problem has no primitives).
    n_samples : int
    worst_sample : int
        Index into the dense samples of the smallest clearance.
    samples : ndarray (M, 9)
        The dense configurations checked.
    time_s : float
    """

    ok: bool
    min_clearance_map: float
    min_clearance_truth: float | None
    min_clearance_self: float
    n_samples: int
    worst_sample: int
    samples: np.ndarray
    time_s: float
    message: str = ""

    @property
    def min_clearance(self) -> float:
        vals = [self.min_clearance_map]
        if self.min_clearance_truth is not None:
            vals.append(self.min_clearance_truth)
        return float(min(vals))


def _merged_rectangles(F):
    """Rectangles covering the True cells of F (A, B, C): (a, b0, b1, c0, c1), ends exclusive.

    Runs along C first, then runs with equal (a, c0, c1) on consecutive b are merged
    (a two-pass greedy meshing: walls and table tops become a few rectangles).
    """
    P = np.zeros(F.shape[:2] + (F.shape[2] + 2,), np.int8)
    P[:, :, 1:-1] = F
    d = np.diff(P, axis=2)
    a, b, c0 = np.nonzero(d == 1)
    c1 = np.nonzero(d == -1)[2]  # same line order as the starts
    order = np.lexsort((b, c1, c0, a))
    a, b, c0, c1 = a[order], b[order], c0[order], c1[order]
    new = np.ones(len(a), bool)
    new[1:] = (a[1:] != a[:-1]) | (c0[1:] != c0[:-1]) | (c1[1:] != c1[:-1]) | (b[1:] != b[:-1] + 1)
    start = np.flatnonzero(new)
    end = np.r_[start[1:], len(a)] - 1
    return a[start], b[start], b[end] + 1, c0[start], c1[start]


def voxel_mesh(mask, origin, resolution) -> coal.BVHModelOBBRSS | None:
    """Triangle mesh (BVH) of the faces between occupied and free voxels of ``mask``.

    Coplanar faces are merged into rectangles (two triangles each), which makes the
    BVH small (a room's walls and table tops are a few hundred rectangles).
    """
    mask = np.asarray(mask, bool)
    if not mask.any():
        return None
    pad = np.pad(mask, 1)
    verts = []
    for axis in range(3):
        for side in (-1, 1):
            nb = np.roll(pad, shift=-side, axis=axis)
            F = (pad & ~nb)[1:-1, 1:-1, 1:-1]  # occupied with a free neighbour at ``side``
            if not F.any():
                continue
            b_ax, c_ax = [ax for ax in range(3) if ax != axis]
            A, B0, B1, C0, C1 = _merged_rectangles(np.transpose(F, (axis, b_ax, c_ax)))
            plane = A + (1 if side > 0 else 0)
            quad = np.zeros((len(A), 4, 3))
            quad[:, :, axis] = plane[:, None]
            quad[:, :, b_ax] = np.stack([B0, B1, B1, B0], axis=1)
            quad[:, :, c_ax] = np.stack([C0, C0, C1, C1], axis=1)
            verts.append(quad * resolution + origin)
    V = np.concatenate(verts).reshape(-1, 3)
    k = 4 * np.arange(len(V) // 4)[:, None]
    T = np.concatenate([k + [0, 1, 2], k + [0, 2, 3]])
    m = coal.BVHModelOBBRSS()
    m.beginModel(len(T), len(V))
    m.addVertices(V.astype(float))
    m.addTriangles(T.astype(np.int64))
    m.endModel()
    return m


def primitive_geometry(prim):
    """coal shape and placement of a ground-truth primitive (Box, Cylinder or Sphere)."""
    name = type(prim).__name__
    if name == "Box":
        shape = coal.Box(*np.asarray(prim.size, float))
    elif name == "Cylinder":
        shape = coal.Cylinder(float(prim.radius), float(prim.height))
    elif name == "Sphere":
        shape = coal.Sphere(float(prim.radius))
    else:
        raise TypeError(f"unknown primitive {name}")
    T = np.asarray(prim.T, float)
    return shape, coal.Transform3s(T[:3, :3], T[:3, 3])


class MotionVerifier:
    """Reusable verifier for one world (map mesh and primitives built once)."""

    def __init__(
        self,
        robot,
        mask,
        origin,
        resolution,
        primitives=(),
        far: float = 0.5,
        edt=None,
        check_self: bool = True,
    ):
        """``edt`` (optional, (nx, ny, nz), m): distance from each voxel centre to the nearest
        occupied voxel centre, if already known (the broad phase only); computed when None.
        ``check_self`` False: no self-collision distances (reported as ``far``), for a
        verifier that only measures the true obstacles."""
        t0 = time.perf_counter()
        self.robot, self.far = robot, float(far)
        self.check_self = bool(check_self)
        self.origin, self.res = np.asarray(origin, float), float(resolution)
        self.mask = np.asarray(mask, bool)
        self.mesh = voxel_mesh(self.mask, self.origin, self.res)
        if edt is not None:
            self.edt = np.asarray(edt, float)
        elif self.mask.any():
            self.edt = ndimage.distance_transform_edt(~self.mask) * self.res
        else:
            self.edt = np.full(self.mask.shape, np.inf)
        self.prims = [primitive_geometry(p) for p in primitives]
        self.prim_spheres = [
            (np.asarray(p.T, float)[:3, 3], _bounding_radius(g))
            for p, (g, _) in zip(primitives, self.prims, strict=True)
        ]
        self.has_truth = len(self.prims) > 0
        self._prim_centres = np.array([c for c, _ in self.prim_spheres]).reshape(-1, 3)
        self._prim_radii = np.array([r for _, r in self.prim_spheres], float)
        self.gm = robot.collision_model
        self.gd = pin.GeometryData(self.gm)
        self.radius = np.array([_bounding_radius(g.geometry) for g in self.gm.geometryObjects])
        self.build_time = time.perf_counter() - t0

    def _voxels(self, P):
        """Voxel indices (G, 3) of points P (G, 3) and whether each lies on the map (G,)."""
        idx = np.floor((P - self.origin) / self.res).astype(int)
        inside = np.all((idx >= 0) & (idx < np.array(self.mask.shape)), axis=1)
        return idx, inside

    def geometry_distances(self, q, need_map=None, need_truth=None):
        """Per-geometry distances (G,) to the map and to the true obstacles, and the self
        clearance, at configuration q (9,), m.

        ``need_map`` / ``need_truth`` (bool (G,)) select the geometries to measure;
        the others get ``inf``. Values are capped at ``far``.
        """
        robot, G = self.robot, len(self.radius)
        need_map = np.ones(G, bool) if need_map is None else need_map
        need_truth = np.ones(G, bool) if need_truth is None else need_truth
        pin.framesForwardKinematics(robot.model, robot.data, q)
        pin.updateGeometryPlacements(robot.model, robot.data, self.gm, self.gd)
        oMg = self.gd.oMg
        P = np.array([oMg[k].translation for k in range(G)])  # (G, 3) geometry origins
        dm, dt = np.full(G, np.inf), np.full(G, np.inf)
        dm[need_map] = self.far
        req = coal.DistanceRequest()
        if self.mesh is not None and need_map.any():
            # the distance field bounds every distance: exact coal only where it says near
            idx, inside = self._voxels(P)
            near = np.full(G, np.inf)
            near[inside] = self.edt[tuple(idx[inside].T)]
            for k in map(
                int, np.flatnonzero(need_map & (near - self.radius - self.res < self.far))
            ):
                if self.mask[tuple(idx[k])]:
                    dm[k] = -self.res
                    continue
                tf = coal.Transform3s(oMg[k].rotation, oMg[k].translation)
                res = coal.DistanceResult()
                geom = self.gm.geometryObjects[k].geometry
                dm[k] = min(self.far, coal.distance(geom, tf, self.mesh, _EYE, req, res))
        if self.has_truth and need_truth.any():
            dt[need_truth] = self.far
            C, R = self._prim_centres, self._prim_radii
            lower = np.linalg.norm(P[:, None] - C[None], axis=2) - self.radius[:, None] - R
            near = need_truth & (lower.min(axis=1) < self.far)  # the others stay at ``far``
            for k in map(int, np.flatnonzero(near)):
                tf = coal.Transform3s(oMg[k].rotation, oMg[k].translation)
                geom = self.gm.geometryObjects[k].geometry
                for j in np.argsort(lower[k]):
                    if lower[k, j] >= dt[k]:
                        break
                    shape, ptf = self.prims[j]
                    res = coal.DistanceResult()
                    dt[k] = min(dt[k], coal.distance(geom, tf, shape, ptf, req, res))
        if not self.check_self:
            return dm, dt, self.far
        pin.computeDistances(self.gm, self.gd)
        d_self = min((r.min_distance for r in self.gd.distanceResults), default=self.far)
        return dm, dt, float(d_self)

    def clearances(self, q) -> tuple[float, float, float]:
        """(map, truth, self) clearance in m at configuration q (9,) (capped at ``far``)."""
        dm, dt, ds = self.geometry_distances(q)
        return float(dm.min()), float(dt.min()), ds

    def _sweep(self, S) -> np.ndarray:
        """(map, truth, self) clearance (M, 3) at samples S (M, 9), exact where it matters.

        A geometry's distance changes by at most the travel of its points, so after
        an exact query it is skipped while (last distance - travel since) stays above
        the running minimum: every value below the running minimum, and every
        penetration, is measured exactly (Lipschitz bound from :func:`point_travel`).
        """
        G = len(self.radius)
        travel = np.r_[0.0, point_travel(self.robot, S)] if len(S) > 1 else np.zeros(len(S))
        last = {"m": np.full(G, -np.inf), "t": np.full(G, -np.inf)}
        since = {"m": np.zeros(G), "t": np.zeros(G)}
        best = {"m": self.far, "t": self.far}
        vals = np.empty((len(S), 3))
        for i, q in enumerate(S):
            need = {}
            for key in ("m", "t"):
                since[key] += travel[i]
                need[key] = last[key] - since[key] < best[key]
            if not self.has_truth:
                need["t"][:] = False
            if self.check_self or need["m"].any() or need["t"].any():
                dm, dt, ds = self.geometry_distances(q, need["m"], need["t"])
            else:  # every bound holds and nothing else to measure: no kinematics either
                dm = dt = np.full(G, np.inf)
                ds = self.far
            for key, d in (("m", dm), ("t", dt)):
                last[key] = np.where(need[key], d, last[key])
                since[key] = np.where(need[key], 0.0, since[key])
            bound = {key: float((last[key] - since[key]).min()) for key in ("m", "t")}
            vals[i] = (bound["m"], bound["t"] if self.has_truth else self.far, ds)
            for key, col in (("m", 0), ("t", 1)):
                best[key] = min(best[key], max(vals[i, col], 0.0))
        return np.minimum(vals, self.far)

    def verify(
        self, Q, max_step: float = 0.02, tolerance: float = 1e-3, samples=None
    ) -> VerifyReport:
        """Check the motion through configurations Q (M, 9), densely resampled.

        ``samples`` (S, 9), optional: the dense samples of Q at ``max_step`` already made
        by another verification (its :attr:`VerifyReport.samples`), used as they are.
        """
        t0 = time.perf_counter()
        if samples is not None:
            S = np.asarray(samples, float)
        else:
            S = densify(self.robot, decimate(self.robot, Q, max_step), max_step)
        vals = self._sweep(S)
        worst = vals.min(axis=1) if self.has_truth else vals[:, [0, 2]].min(axis=1)
        k = int(np.argmin(worst))
        dm, dt, ds = vals[:, 0].min(), vals[:, 1].min(), vals[:, 2].min()
        ok = dm >= -tolerance and ds >= -tolerance and (not self.has_truth or dt >= -tolerance)
        msg = (
            ""
            if ok
            else (
                f"collision at sample {k}/{len(S)}: map {dm:.3f} m, "
                f"true obstacles {dt:.3f} m, self {ds:.3f} m"
            )
        )
        return VerifyReport(
            bool(ok),
            float(dm),
            float(dt) if self.has_truth else None,
            float(ds),
            len(S),
            k,
            S,
            time.perf_counter() - t0,
            msg,
        )


_EYE = coal.Transform3s()


def _bounding_radius(shape) -> float:
    if isinstance(shape, coal.Box):
        return float(np.linalg.norm(shape.halfSide))
    if isinstance(shape, coal.Capsule):
        return float(shape.halfLength + shape.radius)
    if isinstance(shape, coal.Cylinder):
        return float(np.hypot(shape.halfLength, shape.radius))
    if isinstance(shape, coal.Sphere):
        return float(shape.radius)
    return 1.0


def point_travel(robot, Q) -> np.ndarray:
    """Upper bound (M - 1,) on how far any point of the robot moves between samples of Q, m.

    The largest displacement of a collision-sphere centre (the tool tip is one),
    or of a base-box corner (base translation + farthest corner × |Δθ|).
    """
    from wbmp.planning.core.kin import planner_kinematics

    C = planner_kinematics(robot).sphere_centres_batch(Q)
    lo, hi = robot.base_box
    reach = np.hypot(max(abs(lo[0]), hi[0]), hi[1])  # farthest base corner from the origin
    move = np.linalg.norm(np.diff(C, axis=0), axis=2).max(axis=1)
    return np.maximum(
        move, np.hypot(*np.diff(Q[:, :2], axis=0).T) + reach * np.abs(np.diff(Q[:, 2]))
    )


def decimate(robot, Q, max_step: float) -> np.ndarray:
    """Subset of the samples Q (M, 9) (first and last kept) with <= ``max_step`` of travel
    (summed :func:`point_travel`, so an upper bound for every point) between kept samples."""
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) < 3:
        return Q.copy()
    cum = np.r_[0.0, np.cumsum(point_travel(robot, Q))]
    keep, last = [0], 0.0
    for k in range(1, len(Q)):
        if cum[k] - last > max_step and keep[-1] != k - 1:
            keep.append(k - 1)
            last = cum[k - 1]
    if keep[-1] != len(Q) - 1:
        keep.append(len(Q) - 1)
    return Q[keep]


def densify(robot, Q, max_step: float) -> np.ndarray:
    """Resample Q (M, 9) linearly so no point of the robot moves more than ``max_step`` (m)
    between samples (see :func:`point_travel`)."""
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) < 2:
        return Q.copy()
    move = point_travel(robot, Q)
    out = [Q[:1]]
    for k, m in enumerate(move):
        n = max(1, int(np.ceil(m / max_step)))
        t = np.arange(1, n + 1)[:, None] / n
        out.append(Q[k] + t * (Q[k + 1] - Q[k]))
    return np.concatenate(out)
