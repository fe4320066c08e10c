"""Goal configurations: base poses around the target and whole-body IK solved with OSQP.

Each IK step is the QP (a damped least-squares step with inequality constraints,
as in task-priority IK with constraints, e.g. Kanoun et al. 2011)

    min  |J_p dq - e_p|² + w_o |J_o dq - e_o|² + λ |dq|² + μ |q + dq - q_ref|²_W
    s.t. joint limits and a trust region as bounds on dq,
         d_j + ∇d_jᵀ J_j dq >= r_j + clearance   (nearest arm spheres, 3-D SDF)
         d_i + ∇d_iᵀ J_i dq >= r_i + clearance   (nearest footprint circles, 2-D field)

solved with OSQP (Stellato et al. 2020), set up once per candidate and updated
in place at each step.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import osqp
import pinocchio as pin
from scipy import sparse

from wbmp.planning.core.context import PlanningContext
from wbmp.planning.core.costmap import footprint_points

log = logging.getLogger("wbmp")

#: a comfortable reaching posture to start IK from (rad)
READY_ARM = np.radians([0.0, 30.0, 100.0, 0.0, -40.0, 0.0])
N_SDF_ROWS = 16
N_BASE_ROWS = 8
N_SELF_ROWS = 8
#: clearance kept between the robot's own parts, m
SELF_MARGIN = 0.01
#: l1 penalty on violated linearised clearance rows (exact-penalty SQP, as in TrajOpt)
PENALTY = 5.0


@dataclass(frozen=True)
class GoalOptions:
    """Options of the goal-configuration search.

    Attributes
    ----------
    shoulder_distances : tuple of float
        Horizontal distances (m) from the target to the shoulder axis to try.
    n_angles : int
        Directions around the target.
    heading_offsets : tuple of float
        Base headings relative to facing the target (rad).
    max_candidates : int
        Stop after this many successful IK solutions.
    max_ik_attempts : int
        Give up after this many IK attempts.
    ik_iterations : int
        QP steps per IK attempt.
    """

    shoulder_distances: tuple = (0.55, 0.7, 0.85, 1.0)
    n_angles: int = 16
    heading_offsets: tuple = (0.0, 0.5, -0.5)
    max_candidates: int = 3
    max_ik_attempts: int = 12
    ik_iterations: int = 40

    def __post_init__(self):
        if self.n_angles < 1 or self.max_candidates < 1 or self.ik_iterations < 1:
            raise ValueError("GoalOptions counts must be >= 1")


@dataclass(frozen=True)
class GoalCandidate:
    """A collision-free goal configuration.

    Attributes
    ----------
    q : ndarray (9,)
    position_error : float, m
    orientation_error : float or None, rad
    clearance : float
        Smallest sphere/circle clearance to the map (m, from the fields).
    route_length : float
        Obstacle-aware 2-D distance from the start base position, m.
    """

    q: np.ndarray
    position_error: float
    orientation_error: float | None
    clearance: float
    route_length: float

    @property
    def score(self) -> float:
        arm_motion = float(np.abs(self.q[3:] - READY_ARM).sum())
        return self.route_length + 0.1 * arm_motion - 0.5 * min(self.clearance, 0.2)


def base_pose_candidates(target, opts: GoalOptions) -> tuple[np.ndarray, np.ndarray]:
    """Base poses (P, 3) putting the shoulder at the given distances from the target.

    Returns the poses and a prior cost (P,) preferring a shoulder distance of
    0.7 m and a base that faces the target.
    """
    out, prior = [], []
    shoulder_x = 0.30
    for rho in opts.shoulder_distances:
        for k in range(opts.n_angles):
            phi = 2 * np.pi * k / opts.n_angles
            sx, sy = target[0] - rho * np.cos(phi), target[1] - rho * np.sin(phi)
            for dh in opts.heading_offsets:
                th = phi + dh
                out.append([sx - shoulder_x * np.cos(th), sy - shoulder_x * np.sin(th), th])
                prior.append(0.5 * abs(rho - 0.7) + 0.3 * abs(dh))
    return np.array(out), np.array(prior)


def _ok(res) -> bool:
    """True when an OSQP result holds a usable solution."""
    ok = ("solved", "solved inaccurate", "maximum iterations reached")
    return res.info.status in ok and res.x is not None and bool(np.all(np.isfinite(res.x)))


def _dense_csc(M, upper: bool = False) -> sparse.csc_matrix:
    """CSC matrix storing every entry (or the upper triangle): a fixed pattern for OSQP."""
    M = np.asarray(M, float)
    pattern = np.triu(np.ones_like(M)) if upper else np.ones_like(M)
    r, c = np.nonzero(pattern)
    return sparse.csc_matrix((M[r, c], (r, c)), shape=M.shape)


def _csc_data(M, upper: bool = False) -> np.ndarray:
    """The ``data`` of :func:`_dense_csc` (column-major order), without building the matrix."""
    M = np.asarray(M, float)
    if upper:  # column j holds rows 0..j: row-major lower triangle of M.T
        return M.T[np.tril_indices(M.shape[0], 0, M.shape[1])]
    return M.ravel(order="F")


class _IkSolver:
    """OSQP whole-body IK for one target (structure fixed, data updated per step)."""

    def __init__(self, ctx: PlanningContext, target_p, target_R, base_free: bool):
        self.ctx, self.p, self.R = ctx, np.asarray(target_p, float), target_R
        self.base_free = base_free
        self.robot = ctx.robot
        self.fid = self.robot.frame_id(self.robot.tool_frame)
        self.arm_idx = np.flatnonzero(self.robot.arm_sphere_mask)
        self.prob = None

    def errors(self, q):
        T = self.ctx.kin.tool_pose(q)
        e_p = self.p - T[:3, 3]
        e_o = None if self.R is None else pin.log3(self.R @ T[:3, :3].T)
        return e_p, e_o

    def _rows(self, q):
        """Linearised clearance rows (A (k, 9), lower (k,)) for the nearest spheres/circles."""
        ctx, c, c2 = self.ctx, self.ctx.sphere_clearance, self.ctx.circle_clearance
        C = ctx.kin.sphere_centres_batch(q[None])[0][self.arm_idx]
        d, g = ctx.sdf.query_with_gradient(C)
        slack = d - self.robot.sphere_radii[self.arm_idx] - c
        near = np.argsort(slack)[:N_SDF_ROWS]
        J = ctx.kin.sphere_jacobians(q)[self.arm_idx[near]]
        A1 = np.einsum("kj,kjn->kn", g[near], J)
        circles = self.robot.footprint_circles
        pts = footprint_points(circles, q[:3])
        d2, g2 = ctx.costmap.query_with_gradient(pts)
        slack2 = d2 - circles[:, 2] - c2
        near2 = np.argsort(slack2)[:N_BASE_ROWS]
        th = q[2]
        lx, ly = circles[near2, 0], circles[near2, 1]
        dth = np.stack([-np.sin(th) * lx - np.cos(th) * ly, np.cos(th) * lx - np.sin(th) * ly], 1)
        A2 = np.zeros((len(near2), 9))
        A2[:, 0], A2[:, 1] = g2[near2, 0], g2[near2, 1]
        A2[:, 2] = (g2[near2] * dth).sum(1)
        ds = ctx.kin.self_distances(q)
        near3 = np.argsort(ds)[:N_SELF_ROWS]
        A3 = ctx.kin.self_distance_jacobian(q)[near3]
        A = np.vstack([A1, A2, A3])
        low = np.concatenate([-slack[near], -slack2[near2], SELF_MARGIN - ds[near3]])
        return A, low, min(slack.min(), slack2.min(), ds.min() - SELF_MARGIN)

    def _qp(self, q, q_ref, base_ref):
        robot = self.robot
        e_p, e_o = self.errors(q)
        J6 = robot.tool_jacobian(q)
        H = J6[:3].T @ J6[:3] + 1e-4 * np.eye(9)
        f = -J6[:3].T @ e_p
        if e_o is not None:
            H += 0.3 * J6[3:].T @ J6[3:]
            f += -0.3 * J6[3:].T @ e_o
        W = np.r_[0.0, 0.0, 0.0, np.full(6, 1e-3)]
        H += np.diag(W)
        f += W * (q - q_ref)
        step = np.r_[0.08, 0.08, 0.15, np.full(6, 0.25)]
        lo = np.maximum(robot.lower - q, -step)
        hi = np.minimum(robot.upper - q, step)
        if self.base_free:
            lo[:2] = np.maximum(lo[:2], base_ref[:2] - 0.35 - q[:2])
            hi[:2] = np.minimum(hi[:2], base_ref[:2] + 0.35 - q[:2])
        else:
            lo[:3] = hi[:3] = 0.0
        A_rows, l_rows, slack = self._rows(q)
        k = len(l_rows)
        # variables [dq (9), s (k)]: rows dq bounds; A dq + s >= l (l1-penalised slack s >= 0)
        A = np.block(
            [[np.eye(9), np.zeros((9, k))], [A_rows, np.eye(k)], [np.zeros((k, 9)), np.eye(k)]]
        )
        l = np.concatenate([np.minimum(lo, hi), l_rows, np.zeros(k)])
        u = np.concatenate([hi, np.full(2 * k, 1e9)])
        P = np.block([[H, np.zeros((9, k))], [np.zeros((k, 9)), 1e-4 * np.eye(k)]])
        return P, np.r_[f, np.full(k, PENALTY)], A, l, u, e_p, e_o, slack

    def solve(self, q0, iterations: int):
        """Iterate QP steps from ``q0`` (9,); return (q, e_p, e_o, clearance slack)."""
        q = q0.copy()
        base_ref = q0[:3].copy()
        prev_err = np.inf
        for _ in range(iterations):
            H, f, A, l, u, e_p, e_o, slack = self._qp(q, q0, base_ref)
            err = np.linalg.norm(e_p) + (0.0 if e_o is None else 0.1 * np.linalg.norm(e_o))
            if err < 2e-4 and slack >= -1e-3:
                break
            if err < 1e-3 and slack >= -1e-3 and prev_err - err < 2e-5:
                break  # stalled on an active constraint, close enough for a goal seed
            prev_err = err
            if self.prob is None:
                P, As = _dense_csc(H, upper=True), _dense_csc(A)
                self.prob = osqp.OSQP()
                self.prob.setup(
                    P,
                    f,
                    As,
                    l,
                    u,
                    verbose=False,
                    polishing=False,
                    warm_starting=True,
                    eps_abs=1e-4,
                    eps_rel=1e-4,
                    max_iter=2000,
                )
            else:
                self.prob.update(q=f, l=l, u=u, Px=_csc_data(H, upper=True), Ax=_csc_data(A))
            res = self.prob.solve(raise_error=False)
            if not _ok(res):
                break
            q = np.clip(q + res.x[:9], self.robot.lower, self.robot.upper)
        e_p, e_o = self.errors(q)
        *_, slack = self._qp(q, q0, base_ref)
        return q, e_p, e_o, slack


def iter_goal_configurations(
    ctx: PlanningContext,
    start_q,
    target_p,
    target_R=None,
    goal_base=None,
    opts: GoalOptions | None = None,
    pos_tol: float = 0.001,
    ori_tol: float = 0.05,
):
    """Collision-free goal configurations reachable from the start, best-ranked base first.

    A generator: IK runs only when the next candidate is asked for. Base poses
    close (0.25 m, 0.5 rad) to an earlier candidate's are skipped, so that retries
    try something different.

    Parameters
    ----------
    ctx : PlanningContext
    start_q : ndarray (9,)
    target_p : ndarray (3,) or None
        Tool target position in world, m (None: base-only goal).
    target_R : ndarray (3, 3) or None
        Tool target orientation.
    goal_base : sequence (x, y, theta or None) or None
        Required final base pose.

    Yields
    ------
    GoalCandidate
    """
    opts = opts or GoalOptions()
    robot = ctx.robot
    start_comp = ctx.component(start_q[:3])
    geo = ctx.geodesic_from(ctx.footprint_centre(start_q[:3]))
    poses = _candidate_poses(ctx, target_p, goal_base, opts, geo)
    if target_p is None:
        if len(poses):
            q = robot.home(poses[0])
            yield GoalCandidate(q, 0.0, None, 0.0, _route(ctx, geo, q))
        return
    found, attempts = [], 0
    for pose in poses:
        if attempts >= opts.max_ik_attempts or len(found) >= opts.max_candidates:
            return
        if ctx.component(pose) != start_comp or _near_any(pose, found):
            continue
        attempts += 1
        q0 = np.concatenate([pose, READY_ARM])
        solver = _IkSolver(ctx, target_p, target_R, base_free=goal_base is None)
        q, e_p, e_o, slack = solver.solve(q0, opts.ik_iterations)
        e_o_n = None if e_o is None else float(np.linalg.norm(e_o))
        ok = np.linalg.norm(e_p) <= pos_tol and (e_o_n is None or e_o_n <= ori_tol)
        ok = ok and slack >= -2e-3 and robot.within_limits(q) and not robot.self_collision(q)
        ok = ok and ctx.component(q[:3]) == start_comp
        log.debug("IK from %s: err %.4f m, slack %.3f, ok %s", pose, np.linalg.norm(e_p), slack, ok)
        if ok:
            cand = GoalCandidate(
                q, float(np.linalg.norm(e_p)), e_o_n, float(slack), _route(ctx, geo, q)
            )
            found.append(cand)
            yield cand


def _near_any(pose, found) -> bool:
    for c in found:
        dth = abs(np.angle(np.exp(1j * (c.q[2] - pose[2]))))
        if np.hypot(*(c.q[:2] - pose[:2])) < 0.25 and dth < 0.5:
            return True
    return False


def find_goal_configurations(
    ctx,
    start_q,
    target_p,
    target_R=None,
    goal_base=None,
    opts: GoalOptions | None = None,
    pos_tol: float = 0.001,
    ori_tol: float = 0.05,
):
    """All candidates of :func:`iter_goal_configurations` as a list sorted by score."""
    cands = iter_goal_configurations(
        ctx, start_q, target_p, target_R, goal_base, opts, pos_tol, ori_tol
    )
    return sorted(cands, key=lambda c: c.score)


def _route(ctx, geo, q) -> float:
    i, j = ctx.costmap.cell_of(ctx.footprint_centre(q[:3])[None])[0]
    return float(geo[i, j])


def _candidate_poses(ctx, target_p, goal_base, opts, geo) -> np.ndarray:
    """Base poses to try: free footprints, ranked by route length, prior and margin."""
    if goal_base is not None:
        x, y, th = goal_base
        if th is None:
            th = 0.0 if target_p is None else float(np.arctan2(target_p[1] - y, target_p[0] - x))
        return np.array([[x, y, th]])
    poses, prior = base_pose_candidates(target_p, opts)
    circles = ctx.robot.footprint_circles
    pts = np.concatenate([footprint_points(circles, p) for p in poses])
    d = ctx.costmap.query(pts).reshape(len(poses), -1) - circles[:, 2]
    margin = d.min(axis=1)
    route = np.array([_route(ctx, geo, np.r_[p, np.zeros(6)]) for p in poses])
    ok = (margin >= ctx.clearance + 0.02) & np.isfinite(route)
    cost = route + prior - np.minimum(margin, 0.3)
    order = np.argsort(np.where(ok, cost, np.inf), kind="stable")
    return poses[order[: int(ok.sum())]]
