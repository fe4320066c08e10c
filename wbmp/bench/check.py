"""The bench's verdict on a planner's result, from code that shares nothing with the planner.

:func:`check_solution` judges a claimed ``solved`` trajectory on its own:

* **collision**: the URDF collision geometry (posed by pinocchio at every
  trajectory sample, with linear sub-samples added so that no point of the
  robot moves more than :attr:`Tolerances.max_travel` between checked poses)
  against the **true primitives**, or against the occupied voxels (as cubes)
  when the problem has none, by the closed-form distances of
  :mod:`wbmp.bench.check_geometry` — not coal, not the SDF, not the planner's
  voxel mesh or spheres (:mod:`wbmp.planning.verify` is not used at all);
  self-collision by pinocchio's ``computeDistances`` on the URDF pairs;
* **start**: t from 0, increasing; the first sample at the problem's start
  configuration; at rest at both ends;
* **limits**: arm joint positions; forward, yaw, wheel-rim and arm speeds and
  forward, yaw and arm accelerations, each both from the trajectory's own
  velocities and from finite differences of its positions (so a trajectory
  whose velocities do not match its positions cannot hide a jump);
* **non-holonomy**: the base's sideways displacement −sin θ Δx + cos θ Δy,
  summed (slip) and per unit time (lateral speed);
* **goal**: the tool's position (pinocchio forward kinematics) and orientation,
  the final base pose when the goal gives one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbmp.bench.check_geometry import (
    box_surface_points,
    feature_points,
    primitive_shape,
    probe_points,
    urdf_shape,
)

#: figure keys of :class:`CheckResult` (None when not measurable)
FIGURES = (
    "motion_time_s",
    "base_path_length_m",
    "arm_path_length_rad",
    "min_clearance_m",
    "min_clearance_truth_m",
    "tool_error_m",
    "orientation_error_rad",
    "lateral_slip_m",
    "max_lateral_speed_mps",
    "limit_ratio",
    "accel_ratio",
)


@dataclass(frozen=True)
class Tolerances:
    """What the independent check accepts.

    Attributes
    ----------
    collision : float
        Penetration (m) tolerated (clearance >= -collision).
    limit_slack : float
        Factor on every speed and acceleration limit.
    slip, lateral_speed : float
        Largest summed sideways displacement (m) and sideways speed (m/s).
    start : float
        Largest difference (m or rad) between the first sample and the start.
    rest : float
        Largest speed (m/s or rad/s) at the first and the last sample.
    tool : float
        Smallest tool position tolerance (m) applied (the goal's if larger).
    max_travel : float
        Largest travel (m) of any robot point between two checked poses.
    far : float
        Distances are capped here (m).
    """

    collision: float = 1e-3
    limit_slack: float = 1.05
    slip: float = 0.01
    lateral_speed: float = 0.05
    start: float = 1e-3
    rest: float = 1e-2
    tool: float = 1e-3
    max_travel: float = 0.01
    far: float = 0.5

    def __post_init__(self):
        for name in self.__dataclass_fields__:
            if not getattr(self, name) > 0:
                raise ValueError(f"Tolerances.{name} must be positive")


@dataclass(frozen=True)
class CheckResult:
    """Outcome of :func:`check_solution`.

    Attributes
    ----------
    ok : bool
        Every check passed (False for any result not claiming ``solved``).
    failures : tuple of str
        What failed, in words.
    figures : dict
        Measured figures (m, rad, s; None when not measurable), keys :data:`FIGURES`.
    """

    ok: bool
    failures: tuple
    figures: dict = field(default_factory=dict)


def check_solution(problem, world, robot, solution, tol: Tolerances = Tolerances()):
    """Judge ``solution`` (any planner's) for ``problem`` in ``world``; a :class:`CheckResult`."""
    fig = dict.fromkeys(FIGURES)
    if solution.status != "solved":
        return CheckResult(False, (f"status {solution.status}",), fig)
    tr = solution.trajectory
    t, q, qd = (np.asarray(a, float) for a in (tr.t, tr.q, tr.qd))
    if q.ndim != 2 or len(q) < 1 or q.shape[1] != 9 or len(t) != len(q) or qd.shape != q.shape:
        return CheckResult(False, ("no trajectory",), fig)
    bad = []
    bad += _start(problem, robot, t, q, qd, tol)
    dq = np.diff(q, axis=0)
    fig["motion_time_s"] = float(t[-1] - t[0])
    fig["base_path_length_m"] = float(np.hypot(dq[:, 0], dq[:, 1]).sum())
    fig["arm_path_length_rad"] = float(np.linalg.norm(dq[:, 3:], axis=1).sum())
    if len(t) > 1 and np.all(np.diff(t) > 0):
        bad += _limits(problem, robot, t, q, qd, tol, fig)
        bad += _slip(t, q, tol, fig)
    bad += _goal(problem, robot, q[-1], fig, tol)
    d, where = CollisionCheck.of(world, robot, tol).min_clearance(q)
    fig["min_clearance_m"] = d
    if getattr(world, "primitives", None):
        fig["min_clearance_truth_m"] = d
    if d < -tol.collision:
        bad.append(f"collision: {-d * 1000:.1f} mm into {where}")
    d_self = _self_clearance(robot, q)
    if d_self < -tol.collision:
        bad.append(f"collision: the robot collides with itself ({-d_self * 1000:.1f} mm)")
    return CheckResult(not bad, tuple(bad), fig)


# ----------------------------------------------------------------------------
def _wrap(a):
    return np.angle(np.exp(1j * np.asarray(a, float)))


def _start(problem, robot, t, q, qd, tol) -> list:
    bad = []
    base = np.asarray(problem.start.base, float)
    arm = problem.start.arm
    arm = np.asarray(robot.q_home_arm if isinstance(arm, str) else arm, float)
    q0 = np.r_[base, arm]
    err = np.abs(q[0] - q0)
    err[2] = abs(_wrap(q[0, 2] - q0[2]))
    if err.max() > tol.start:
        bad.append(f"trajectory does not start at the start ({err.max():.4f})")
    if abs(t[0]) > 1e-9 or np.any(np.diff(t) <= 0):
        bad.append("times do not start at 0 and increase")
    if max(np.abs(qd[0]).max(), np.abs(qd[-1]).max()) > tol.rest:
        bad.append("the motion does not start and end at rest")
    return bad


def _rates(t, q, qd):
    """Forward speed, yaw rate, arm speeds (from the velocities and from the positions)
    and their time derivatives: list of (v (n,), w (n,), arm (n, 6), dt (n,) or None)."""
    th = q[:, 2]
    claimed = (np.cos(th) * qd[:, 0] + np.sin(th) * qd[:, 1], qd[:, 2], qd[:, 3:])
    dt = np.diff(t)
    dq = np.diff(q, axis=0)
    thm = th[:-1] + 0.5 * dq[:, 2]
    fd = (
        (np.cos(thm) * dq[:, 0] + np.sin(thm) * dq[:, 1]) / dt,
        dq[:, 2] / dt,
        dq[:, 3:] / dt[:, None],
    )
    return claimed, fd, dt, 0.5 * (t[1:] + t[:-1])


def _limits(problem, robot, t, q, qd, tol, fig) -> list:
    bad = []
    lo, hi = np.asarray(robot.lower, float)[3:], np.asarray(robot.upper, float)[3:]
    if np.any(q[:, 3:] < lo - 1e-6) or np.any(q[:, 3:] > hi + 1e-6):
        bad.append("joint position limits violated")
    lim = problem.options.limits.apply(robot.limits)
    claimed, fd, dt, tm = _rates(t, q, qd)
    arm_v, arm_a = np.asarray(lim.arm_speed, float), np.asarray(lim.arm_accel, float)
    speed = 0.0
    for v, w, a in (claimed, fd):
        speed = max(
            speed,
            np.abs(v).max() / lim.base_speed,
            np.abs(w).max() / lim.base_yaw_rate,
            (np.abs(v) + robot.half_track * np.abs(w)).max() / lim.wheel_rim_speed,
            (np.abs(a) / arm_v).max(),
        )
    accel = 0.0
    for (v, w, a), tt in ((claimed, t), (fd, tm)):
        if len(tt) < 2:
            continue
        h = np.diff(tt)
        accel = max(
            accel,
            (np.abs(np.diff(v)) / h).max() / lim.base_accel,
            (np.abs(np.diff(w)) / h).max() / lim.base_yaw_accel,
            (np.abs(np.diff(a, axis=0)) / h[:, None] / arm_a).max(),
        )
    fig["limit_ratio"], fig["accel_ratio"] = float(speed), float(accel)
    if speed > tol.limit_slack:
        bad.append(f"speed limits exceeded ({speed:.2f} x)")
    if accel > tol.limit_slack:
        bad.append(f"acceleration limits exceeded ({accel:.2f} x)")
    return bad


def _slip(t, q, tol, fig) -> list:
    dq = np.diff(q, axis=0)
    thm = q[:-1, 2] + 0.5 * dq[:, 2]
    side = np.abs(-np.sin(thm) * dq[:, 0] + np.cos(thm) * dq[:, 1])
    slip, lat = float(side.sum()), float((side / np.diff(t)).max())
    fig["lateral_slip_m"], fig["max_lateral_speed_mps"] = slip, lat
    if slip > tol.slip or lat > tol.lateral_speed:
        return [f"base slips sideways ({slip:.3f} m, {lat:.3f} m/s)"]
    return []


def _goal(problem, robot, q_end, fig, tol) -> list:
    from wbmp.transforms import quat_wxyz_to_matrix

    bad = []
    ee = problem.goal.end_effector
    if ee is not None:
        T = robot.tool_pose(q_end)
        err = float(np.linalg.norm(T[:3, 3] - np.asarray(ee.position, float)))
        fig["tool_error_m"] = err
        if err > max(float(ee.position_tolerance), tol.tool):
            bad.append(f"tool position error {err * 1000:.1f} mm")
        if ee.orientation is not None:
            R = quat_wxyz_to_matrix(ee.orientation)
            c = (np.trace(R.T @ T[:3, :3]) - 1.0) / 2.0
            ori = float(np.arccos(np.clip(c, -1.0, 1.0)))
            fig["orientation_error_rad"] = ori
            if ori > float(ee.orientation_tolerance):
                bad.append(f"tool orientation error {ori:.3f} rad")
    gb = problem.goal.base
    if gb is not None:
        if np.hypot(q_end[0] - gb[0], q_end[1] - gb[1]) > 0.02:
            bad.append("final base position off the goal base")
        if gb[2] is not None and abs(_wrap(q_end[2] - gb[2])) > 0.05:
            bad.append("final base heading off the goal base")
    return bad


def _self_clearance(robot, Q) -> float:
    """Smallest distance (m) between the URDF's self-collision pairs over Q (pinocchio)."""
    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    data = robot.model.createData()
    best = np.inf
    for q in Q:
        pin.computeDistances(robot.model, data, gm, gd, q)
        best = min(best, min((r.min_distance for r in gd.distanceResults), default=np.inf))
    return float(best)


# ----------------------------------------------------------------------------
class CollisionCheck:
    """Closed-form distances of the posed URDF collision geometry to one world's obstacles.

    Obstacles are the true primitives (:class:`PrimitiveObstacles`), or the occupied
    voxels of the map as cubes when there are none
    (:class:`wbmp.bench.check_map.VoxelObstacles`). Built once per world (:meth:`of`).

    Per geometry: poses whose lower bound (the obstacles' distance at the geometry's
    centre minus its bounding radius) reaches ``far`` are skipped; a capsule or sphere
    is measured at all other poses; a box first with coarse surface points, then with
    the fine ones in increasing order of the coarse value while that value minus the
    coarse spacing could still beat the smallest fine one; at every pose near an
    obstacle the obstacles' edges, corners and rims near the box are tested inside it.
    """

    #: spacing of the coarse surface points of a box, m
    COARSE = 0.1

    def __init__(self, world, robot, tol: Tolerances):
        from wbmp.bench.check_map import VoxelObstacles

        self.robot, self.tol = robot, tol
        gm = robot.collision_model
        self.names = [g.name for g in gm.geometryObjects]
        self.shapes = [urdf_shape(g.geometry) for g in gm.geometryObjects]
        self.rho = np.array([s.bounding_radius for s in self.shapes])
        self.probes = [probe_points(s) for s in self.shapes]
        self.coarse = [
            (box_surface_points(s.size, self.COARSE), 0.0) if s.kind == "box" else None
            for s in self.shapes
        ]
        prims = list(getattr(world, "primitives", None) or [])
        # one set per primitive (each pruned on its own), or the map's voxels as one set
        if prims:
            self.sets = [
                (f"true obstacle {k}", PrimitiveObstacles([p])) for k, p in enumerate(prims)
            ]
        else:
            self.sets = [("the map", VoxelObstacles(world))]

    @classmethod
    def of(cls, world, robot, tol: Tolerances):
        """The check of ``world`` (cached on it)."""
        key = (robot.model_yaml, tol, id(getattr(world, "primitives", None)))
        cache = world.__dict__.setdefault("_bench_check", {})
        if key not in cache:
            cache[key] = cls(world, robot, tol)
        return cache[key]

    def placements(self, Q):
        """Rotations (M, G, 3, 3) and translations (M, G, 3) of the geometry at Q (M, 9)."""
        robot = self.robot
        gm = robot.collision_model
        gd = pin.GeometryData(gm)
        data = robot.model.createData()
        R = np.empty((len(Q), len(self.shapes), 3, 3))
        p = np.empty((len(Q), len(self.shapes), 3))
        for i, q in enumerate(Q):
            pin.framesForwardKinematics(robot.model, data, q)
            pin.updateGeometryPlacements(robot.model, data, gm, gd)
            for k in range(len(self.shapes)):
                R[i, k], p[i, k] = gd.oMg[k].rotation, gd.oMg[k].translation
        return R, p

    def dense(self, Q):
        """Q (M, 9) with linear sub-samples where a point could move > ``max_travel``, and
        the placements of the result."""
        R, p = self.placements(Q)
        if len(Q) < 2:
            return Q, R, p
        dR = np.einsum("mgji,mgjk->mgik", R[:-1], R[1:])  # relative rotation R0^T R1
        ang = np.arccos(np.clip((np.trace(dR, axis1=2, axis2=3) - 1) / 2, -1, 1))
        move = (np.linalg.norm(np.diff(p, axis=0), axis=2) + ang * self.rho).max(axis=1)
        n = np.ceil(move / self.tol.max_travel).astype(int)
        if n.max() <= 1:
            return Q, R, p
        out = [Q[:1]]
        for k, m in enumerate(n):
            f = np.arange(1, max(m, 1) + 1)[:, None] / max(m, 1)
            out.append(Q[k] + f * (Q[k + 1] - Q[k]))
        Q = np.concatenate(out)
        return (Q, *self.placements(Q))

    def min_clearance(self, Q) -> tuple[float, str]:
        """(smallest distance m, capped at ``far``; what it is between) over the motion Q."""
        Q, R, p = self.dense(np.asarray(Q, float))
        best, where = self.tol.far, ""
        for name, obstacles in self.sets:
            for g in range(len(self.shapes)):
                d, i = self._geometry(obstacles, g, R[:, g], p[:, g])
                if d < best:
                    best, where = d, f"{name} ({self.names[g]}, pose {i} of {len(Q)})"
        return float(best), where

    def _probe(self, obstacles, pts, off, R, p, per_point=False):
        """Obstacle distance (n,) of probe points (P, 3) posed at each (R (n,3,3), p (n,3))
        (minus ``off``); with ``per_point`` every point's (n, P)."""
        out = np.empty((len(R), len(pts))) if per_point else np.empty(len(R))
        for c in _chunks(len(R), len(pts)):
            W = np.einsum("mij,pj->mpi", R[c], pts) + p[c][:, None]
            v = obstacles.sdf(W.reshape(-1, 3)).reshape(len(W), -1) - off
            out[c] = v if per_point else v.min(axis=1)
        return out

    def _box_surface(self, obstacles, g, R, p):
        """Distance (n,) of box ``g``'s fine surface points at poses (R, p), exact where it
        can matter: a fine point is measured only when its coarse parent's value minus
        their distance (a lower bound, the distance being 1-Lipschitz) is below the
        smallest coarse value; elsewhere the coarse value stands."""
        cpts, _ = self.coarse[g]
        fpts, _ = self.probes[g]
        parent, gap = self._parents(g)
        V = self._probe(obstacles, cpts, 0.0, R, p, per_point=True)  # (n, Pc)
        d = V.min(axis=1)
        best = d.min()
        for c in _chunks(len(R), len(fpts)):
            lb = V[c][:, parent] - gap  # (m, Pf)
            m, f = np.nonzero(lb < best)
            if not len(m):
                continue
            j = np.arange(len(R))[c][m]
            W = np.einsum("nij,nj->ni", R[j], fpts[f]) + p[j]
            np.minimum.at(d, j, obstacles.sdf(W))
        return d

    def _parents(self, g):
        """Nearest coarse point of each fine point of box ``g`` and their distance."""
        key = ("parents", g)
        if key not in self.__dict__:
            from scipy.spatial import cKDTree

            gap, parent = cKDTree(self.coarse[g][0]).query(self.probes[g][0])
            self.__dict__[key] = (parent, gap)
        return self.__dict__[key]

    def _geometry(self, obstacles, g, R, p):
        """Smallest distance of geometry ``g`` at poses (R (M, 3, 3), p (M, 3)), pose index."""
        far, shape = self.tol.far, self.shapes[g]
        lower = obstacles.sdf(p) - self.rho[g]
        idx = np.flatnonzero(lower < far)
        if not len(idx):
            return far, -1
        if self.coarse[g] is None:
            d = self._probe(obstacles, *self.probes[g], R[idx], p[idx])
        else:
            d = self._box_surface(obstacles, g, R[idx], p[idx])
            for n, j in enumerate(idx):  # obstacle features inside the box
                F, off = obstacles.features_near(p[j], self.rho[g])
                if len(F):
                    d[n] = min(d[n], (shape.sdf((F - p[j]) @ R[j]) - off).min())
        k = int(np.argmin(d))
        return float(min(d[k], far)), int(idx[k])


class PrimitiveObstacles:
    """The true primitives as closed-form signed distances, with their sharp features."""

    def __init__(self, prims):
        from scipy.spatial import cKDTree

        self.items = []
        feats, offs = [], []
        for prim in prims:
            shape = primitive_shape(prim)
            T = np.asarray(prim.T, float)
            self.items.append((shape, T[:3, :3].copy(), T[:3, 3].copy()))
            F, off = feature_points(shape)
            feats.append(F @ T[:3, :3].T + T[:3, 3])
            offs.append(np.full(len(F), off))
        self.features = np.concatenate(feats)
        self.offsets = np.concatenate(offs)
        self.tree = cKDTree(self.features)

    def sdf(self, W) -> np.ndarray:
        """Signed distance (N,) of world points W (N, 3) to the nearest primitive, m."""
        out = np.full(len(W), np.inf)
        for shape, Ro, to in self.items:
            out = np.minimum(out, shape.sdf((W - to) @ Ro))
        return out

    def features_near(self, c, radius):
        """(points (F, 3), offsets (F,)) of the features within ``radius`` of ``c``."""
        i = self.tree.query_ball_point(c, radius)
        return self.features[i], self.offsets[i]


def _chunks(n, per, budget=400_000):
    step = max(1, budget // max(per, 1))
    return [slice(i, min(i + step, n)) for i in range(0, n, step)]
