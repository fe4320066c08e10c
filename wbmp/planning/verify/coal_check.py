"""Independent verification of a motion with coal, on the URDF collision geometry.

Nothing here relies on the optimiser's spheres or the SDF values: the motion is
resampled so that no point of the robot travels more than ``max_step`` between
samples, and over the samples coal finds the smallest exact distance between the
collision geometry of the URDF (base box, capsules, Kinect) and

* the occupied map, as a triangle mesh of the occupied voxels' outer faces
  (a BVH, so one query costs microseconds); a geometry whose centre lies in an
  occupied voxel counts as penetrating;
* the ground-truth primitives, when the problem has them;
* the robot itself (the URDF's self-collision pairs).

Over a motion, exact coal queries are made only where certified bounds leave the
minimum open (:mod:`wbmp.planning.verify.sweep`: a broad phase on the voxel
distance transform or the primitives' bounding spheres, and the travel of each
geometry between samples); the minima are the exhaustive ones. The clearance
reported is capped at ``far`` (m).
"""

from __future__ import annotations

import functools
import logging
import time
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from scipy import ndimage

from wbmp.planning.verify import sweep
from wbmp.planning.verify.batch_fk import BatchKinematics, displacement_bound
from wbmp.planning.verify.map_mesh import TiledMapMesh, voxel_mesh

__all__ = ["MotionVerifier", "VerifyReport", "voxel_mesh"]  # voxel_mesh: the whole map's mesh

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
        sdf=None,
    ):
        """``edt`` (optional, (nx, ny, nz), m): distance from each voxel centre to the nearest
        occupied voxel centre, if already known (the broad phase only); computed when None.
        ``sdf`` (optional, (nx, ny, nz), m): instead, the signed distance field of the same
        mask (:class:`~wbmp.perception.sdf.SignedDistanceField` values, possibly truncated):
        the broad phase reads ``max(sdf, 0) + res / 2`` where it looks (a lower bound of
        ``edt``), so no array is made. ``check_self`` False: no self-collision distances
        (reported as ``far``), for a verifier that only measures the true obstacles."""
        t0 = time.perf_counter()
        self.robot, self.far = robot, float(far)
        self.check_self = bool(check_self)
        self.origin, self.res = np.asarray(origin, float), float(resolution)
        self.mask = np.asarray(mask, bool)
        # the map's surface, meshed column by column where a query first comes near it
        self.map_mesh = TiledMapMesh(self.mask, self.origin, self.res)
        self._sdf = None if sdf is None else np.asarray(sdf, float)
        self._edt = None if edt is None else np.asarray(edt, float)
        if self._sdf is None and self._edt is None:
            self._edt = self.edt
        self.prims = [primitive_geometry(p) for p in primitives]
        self.prim_spheres = [
            (np.asarray(p.T, float)[:3, 3], bounding_radius(g))
            for p, (g, _) in zip(primitives, self.prims, strict=True)
        ]
        self.has_truth = len(self.prims) > 0
        self._prim_centres = np.array([c for c, _ in self.prim_spheres]).reshape(-1, 3)
        self._prim_radii = np.array([r for _, r in self.prim_spheres], float)
        self.gm = robot.collision_model
        self.gd = pin.GeometryData(self.gm)
        self.radius = np.array([bounding_radius(g.geometry) for g in self.gm.geometryObjects])
        self.kin = BatchKinematics(robot)
        self._pairs = np.array(
            [(p.first, p.second) for p in self.gm.collisionPairs], np.int64
        ).reshape(-1, 2)
        self.build_time = time.perf_counter() - t0

    def prepare(self) -> None:
        """Build the map's mesh now rather than at the first query
        (:meth:`~wbmp.planning.verify.map_mesh.TiledMapMesh.prepare`), so that preparing a
        map, not the first plan on it, pays for it."""
        self.map_mesh.prepare()

    @property
    def mesh(self) -> coal.BVHModelOBBRSS | None:
        """The whole map's mesh (:func:`voxel_mesh`'s, built on first use; the verifier's
        own queries go to :attr:`map_mesh`'s columns); None when nothing is occupied."""
        return self.map_mesh.whole()

    @property
    def edt(self) -> np.ndarray:
        """Distance (nx, ny, nz) m from each voxel centre to the nearest occupied centre
        (a lower bound of it when the verifier was given a truncated ``sdf``)."""
        if self._edt is None:
            if self._sdf is not None:
                self._edt = np.maximum(self._sdf, 0.0) + 0.5 * self.res
            elif self.mask.any():
                self._edt = ndimage.distance_transform_edt(~self.mask) * self.res
            else:
                self._edt = np.full(self.mask.shape, np.inf)
        return self._edt

    def _lower_map(self, P) -> np.ndarray:
        """Broad-phase lower bounds (..., G) m of the geometries at origins P (..., G, 3)."""
        if self._edt is None:
            return sweep.map_lower_bound(P, self.radius, self._sdf, self.origin, self.res, True)
        return sweep.map_lower_bound(P, self.radius, self._edt, self.origin, self.res)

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
        if not self.map_mesh.empty and need_map.any():
            # the distance field bounds every distance: exact coal only where it says near
            idx, inside = self._voxels(P)
            lower = self._lower_map(P)
            for k in map(int, np.flatnonzero(need_map & (lower < self.far))):
                if inside[k] and self.mask[tuple(idx[k])]:
                    dm[k] = -self.res
                    continue
                tf = coal.Transform3s(oMg[k].rotation, oMg[k].translation)
                geom = self.gm.geometryObjects[k].geometry
                dm[k] = self.map_mesh.distance(geom, tf, self.radius[k], self.far, req)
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

        All placements at once, broad-phase lower bounds for every (sample,
        geometry), and coal only where a bound and the distances already measured
        (Lipschitz in the travel of the geometry's points) leave the minimum open
        (:mod:`wbmp.planning.verify.sweep`). The minimum of each column is exact;
        a sample none of whose distances could hold it reports ``far`` there.
        """
        M = len(S)
        vals = np.full((M, 3), self.far)
        if M == 0:
            return vals
        R, P = self.kin.geometry_placements(S)
        cum = sweep.cumulative(displacement_bound(R, P, self.radius))
        req = coal.DistanceRequest()
        geoms = [g.geometry for g in self.gm.geometryObjects]

        def tf(j, k):
            return coal.Transform3s(R[j, k], P[j, k])

        if not self.map_mesh.empty:
            occ = sweep.origin_occupied(P, self.mask, self.origin, self.res)
            lower = self._lower_map(P)
            lower[occ] = -self.res

            def exact_map(j, k):
                if occ[j, k]:
                    return -self.res
                return self.map_mesh.distance(geoms[k], tf(j, k), self.radius[k], self.far, req)

            v, _ = sweep.exact_minimum(lower, cum, exact_map, self.far)
            vals[:, 0] = sweep.per_sample(v, self.far)
        if self.has_truth:
            lo = sweep.truth_lower_bound(P, self.radius, self._prim_centres, self._prim_radii)

            def exact_truth(j, k):
                d = self.far
                for n in np.argsort(lo[j, k]):
                    if lo[j, k, n] >= d:
                        break
                    shape, ptf = self.prims[n]
                    res = coal.DistanceResult()
                    d = min(d, coal.distance(geoms[k], tf(j, k), shape, ptf, req, res))
                return d

            v, _ = sweep.exact_minimum(lo.min(axis=2), cum, exact_truth, self.far)
            vals[:, 1] = sweep.per_sample(v, self.far)
        if self.check_self and len(self._pairs):
            A, B = self._pairs.T
            Rb = np.swapaxes(R[:, B], -1, -2)
            Rr = Rb @ R[:, A]  # body a in the frame of body b: the pair distance moves with it
            pr = np.einsum("mpij,mpj->mpi", Rb, P[:, A] - P[:, B])
            cum_self = sweep.cumulative(displacement_bound(Rr, pr, self.radius[A]))
            lower = np.linalg.norm(pr, axis=-1) - self.radius[A] - self.radius[B]

            def exact_self(j, n):
                a, b = int(A[n]), int(B[n])
                res = coal.DistanceResult()
                return coal.distance(geoms[a], tf(j, a), geoms[b], tf(j, b), req, res)

            v, _ = sweep.exact_minimum(lower, cum_self, exact_self, self.far)
            vals[:, 2] = sweep.per_sample(v, self.far)
        return vals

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
            S = resample(self.robot, Q, max_step)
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


def bounding_radius(shape) -> float:
    if isinstance(shape, coal.Box):
        return float(np.linalg.norm(shape.halfSide))
    if isinstance(shape, coal.Capsule):
        return float(shape.halfLength + shape.radius)
    if isinstance(shape, coal.Cylinder):
        return float(np.hypot(shape.halfLength, shape.radius))
    if isinstance(shape, coal.Sphere):
        return float(shape.radius)
    return 1.0


@functools.lru_cache(maxsize=8)
def _travel_kinematics(robot):
    """(BatchKinematics, indices of the spheres whose motion :func:`point_travel` must compute,
    base-corner reach m).

    A sphere fixed to the base within ``reach`` of its vertical axis moves by at most
    ``|Δ(x, y)| + reach |Δθ|`` (the base term of :func:`point_travel`), so it is left
    out when the base is the planar chain x, y, θ (prismatic x, y, revolute z, identity
    placements, q[:3]).
    """
    kin = BatchKinematics(robot)
    lo, hi = robot.base_box
    reach = float(np.hypot(max(abs(lo[0]), hi[0]), hi[1]))  # farthest base corner
    planar = [(kind, tuple(axis), iq) for _, iq, kind, axis, *_ in kin.joints[:3]] == [
        ("P", (1.0, 0.0, 0.0), 0),
        ("P", (0.0, 1.0, 0.0), 1),
        ("R", (0.0, 0.0, 1.0), 2),
    ] and all(np.array_equal(R, np.eye(3)) and not np.any(p) for *_, R, p in kin.joints[:3])
    keep = [
        i
        for i, (j, c) in enumerate(kin.spheres)
        if not (planar and j == 3 and np.hypot(c[0], c[1]) <= reach)
    ]
    return kin, np.array(keep, np.int64), reach


def point_travel(robot, Q) -> np.ndarray:
    """Upper bound (M - 1,) on how far any point of the robot moves between samples of Q, m.

    The largest displacement of a collision-sphere centre (the tool tip is one),
    or of a base-box corner (base translation + farthest corner × |Δθ|).
    """
    Q = np.atleast_2d(np.asarray(Q, float))
    kin, keep, reach = _travel_kinematics(robot)
    C = kin.sphere_centres(Q, keep)
    move = np.linalg.norm(np.diff(C, axis=0), axis=2).max(axis=1, initial=0.0)
    return np.maximum(
        move, np.hypot(*np.diff(Q[:, :2], axis=0).T) + reach * np.abs(np.diff(Q[:, 2]))
    )


def decimate(robot, Q, max_step: float) -> np.ndarray:
    """Subset of the samples Q (M, 9) (first and last kept) with <= ``max_step`` of travel
    (summed :func:`point_travel`, so an upper bound for every point) between kept samples.

    Greedy: after a kept sample i the next kept one is the last before the summed
    travel from i exceeds ``max_step`` (at least i + 1).
    """
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) < 3:
        return Q.copy()
    return Q[_decimation(np.r_[0.0, np.cumsum(point_travel(robot, Q))], max_step)]


def _decimation(cum, max_step: float) -> np.ndarray:
    """Indices kept by :func:`decimate` from the cumulative travel ``cum`` (M,) m."""
    keep, i, M = [0], 0, len(cum)
    while True:
        # first sample beyond the step (cum is non-decreasing)
        k = int(np.searchsorted(cum, cum[i] + max_step, side="right"))
        if k >= M:
            break
        i = max(k - 1, i + 1)
        keep.append(i)
    if keep[-1] != M - 1:
        keep.append(M - 1)
    return np.array(keep, np.int64)


def resample(robot, Q, max_step: float) -> np.ndarray:
    """``densify(robot, decimate(robot, Q, max_step), max_step)`` with one
    :func:`point_travel`: the verifier's dense samples of a timed motion Q (M, 9).

    The same samples: a kept stretch of several steps has summed travel, hence travel,
    at most ``max_step`` (one sample in :func:`densify`), and a single step's travel is
    the same in both.
    """
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) < 3:
        return densify(robot, Q, max_step)
    cum = np.r_[0.0, np.cumsum(point_travel(robot, Q))]
    keep = _decimation(cum, max_step)
    travel = np.diff(cum[keep])
    return _subdivide(Q[keep], travel, max_step)


def densify(robot, Q, max_step: float) -> np.ndarray:
    """Resample Q (M, 9) linearly so no point of the robot moves more than ``max_step`` (m)
    between samples (see :func:`point_travel`)."""
    Q = np.atleast_2d(np.asarray(Q, float))
    if len(Q) < 2:
        return Q.copy()
    return _subdivide(Q, point_travel(robot, Q), max_step)


def _subdivide(Q, travel, max_step: float) -> np.ndarray:
    """Q (M, 9) with segment i cut into ``ceil(travel[i] / max_step)`` equal steps."""
    n = np.maximum(1, np.ceil(travel / max_step).astype(np.int64))
    seg = np.repeat(np.arange(len(n)), n)  # segment of each new sample
    t = (np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n) + 1) / np.repeat(n, n)
    dense = Q[seg] + t[:, None] * (Q[seg + 1] - Q[seg])
    return np.concatenate([Q[:1], dense])
