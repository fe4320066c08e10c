"""Goal configurations: base poses around the target and whole-body IK as QP steps.

Each IK step is the QP (a damped least-squares step with inequality constraints,
as in task-priority IK with constraints, e.g. Kanoun et al. 2011)

    min  |J_p dq - e_p|² + w_o |J_o dq - e_o|² + λ |dq|² + μ |q + dq - q_ref|²_W
    s.t. joint limits and a trust region as bounds on dq,
         d_j + ∇d_jᵀ J_j dq >= r_j + clearance   (nearest arm spheres, 3-D SDF)
         d_i + ∇d_iᵀ J_i dq >= r_i + clearance   (nearest footprint circles, 2-D field)
         s_k + ∇s_kᵀ dq >= margin                 (nearest self-collision pairs)

solved exactly by a dense dual active-set method (:mod:`wbmp.planning.goal.qp`;
the rows become ℓ1-penalised only when they cannot all hold). The kinematics of
a step come from one pinocchio pass (:mod:`wbmp.planning.goal.reach`). Steps
stop once the tool is within half the goal tolerances, or when the error
stalls; a search stuck against an obstacle far from the target gives up early
so the next base pose is tried.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbmp.perception.costmap import footprint_points
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.goal.poses import candidate_poses, route_lengths
from wbmp.planning.goal.qp import solve_step
from wbmp.planning.goal.reach import reach_kinematics
from wbmp.planning.goal.start import VIA_TOL, pre_reach_point, wrist_seed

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
    max_ik_steps : int
        QP steps of all the IK attempts of one goal search together: no attempt
        starts once they are spent (a count; a target no base pose reaches then
        fails after a few attempts, not after ``max_ik_attempts`` of up to
        ``4 · ik_iterations`` steps each).
    skip : int
        Goal configurations found but not yielded, best-ranked first (an earlier
        try's; a run's ``further_goals`` recovery try, :mod:`wbmp.run.recovery`):
        the search then yields up to ``max_candidates`` more.
    """

    shoulder_distances: tuple = (0.55, 0.7, 0.85, 1.0)
    n_angles: int = 16
    heading_offsets: tuple = (0.0, 0.5, -0.5)
    max_candidates: int = 3
    max_ik_attempts: int = 12
    ik_iterations: int = 40
    # ~0.4 s of CPU at ~1.3 ms a step. Tuned on problems/bench, problems/bench_dynamic,
    # problems/dynamic and the bundled problems: a search that found its goal took at most
    # 145 steps (dyn_1_017's replan, 4 attempts; static plans 13, at their first attempt);
    # one that found none took 478 (dyn_1_009's, 12 attempts; its old goal then solved)
    max_ik_steps: int = 300
    skip: int = 0

    def __post_init__(self):
        if self.n_angles < 1 or self.max_candidates < 1 or self.ik_iterations < 1:
            raise ValueError("GoalOptions counts must be >= 1")
        if self.skip < 0 or self.max_ik_attempts < 1 or self.max_ik_steps < 1:
            raise ValueError("GoalOptions: skip must be >= 0, max_ik_attempts/steps >= 1")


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


class _IkSolver:
    """Whole-body IK for one target: QP steps (:func:`wbmp.planning.goal.qp.solve_step`).

    Parameters
    ----------
    ctx : PlanningContext
    target_p : ndarray (3,)
    target_R : ndarray (3, 3) or None
    base_free : bool
        False: the base stays where it starts.
    pos_tol, ori_tol : float
        Tolerances (m, rad) of an acceptable goal; the steps stop at half of them.
    """

    def __init__(
        self, ctx: PlanningContext, target_p, target_R, base_free: bool, pos_tol=1e-3, ori_tol=0.05
    ):
        self.ctx, self.p, self.R = ctx, np.asarray(target_p, float), target_R
        self.base_free = base_free
        self.robot = ctx.robot
        self.kin = reach_kinematics(ctx.robot)
        self.pos_tol, self.ori_tol = float(pos_tol), float(ori_tol)
        self.steps = 0

    def errors(self, q):
        """Tool position error (3,) m and orientation error (3,) rad or None at q (9,)."""
        return self._errors(self.kin.tool_pose(q))

    def _errors(self, T):
        e_p = self.p - T[:3, 3]
        e_o = None if self.R is None else pin.log3(self.R @ T[:3, :3].T)
        return e_p, e_o

    def _rows(self, q, st):
        """Linearised clearance rows (A (k, 9), lower (k,)) for the nearest spheres/circles,
        and the smallest clearance slack (m)."""
        ctx, c, c2 = self.ctx, self.ctx.sphere_clearance, self.ctx.circle_clearance
        d, g = ctx.sdf.query_with_gradient(st.centres)
        slack = d - self.kin.radii - c
        near = _nearest(slack, N_SDF_ROWS)
        A1 = np.einsum("kj,kjn->kn", g[near], st.centres_jac[near])
        circles = self.robot.footprint_circles
        pts = footprint_points(circles, q[:3])
        d2, g2 = ctx.costmap.query_with_gradient(pts)
        slack2 = d2 - circles[:, 2] - c2
        near2 = _nearest(slack2, N_BASE_ROWS)
        th = q[2]
        lx, ly = circles[near2, 0], circles[near2, 1]
        dth = np.stack([-np.sin(th) * lx - np.cos(th) * ly, np.cos(th) * lx - np.sin(th) * ly], 1)
        A2 = np.zeros((len(near2), 9))
        A2[:, 0], A2[:, 1] = g2[near2, 0], g2[near2, 1]
        A2[:, 2] = (g2[near2] * dth).sum(1)
        ds = st.self_dist
        near3 = _nearest(ds, N_SELF_ROWS)
        A = np.vstack([A1, A2, st.self_jac[near3]])
        low = np.concatenate([-slack[near], -slack2[near2], SELF_MARGIN - ds[near3]])
        return A, low, min(slack.min(), slack2.min(), ds.min() - SELF_MARGIN)

    def _step(self, q, q_ref, base_ref, st, e_p, e_o, rows):
        """One damped least-squares step dq (9,) (None when the QP failed)."""
        robot = self.robot
        J6 = st.tool_jac
        H = J6[:3].T @ J6[:3] + 1e-4 * np.eye(9)
        f = -J6[:3].T @ e_p
        if e_o is not None:
            H += 0.3 * J6[3:].T @ J6[3:]
            f += -0.3 * J6[3:].T @ e_o
        H += np.diag(_W)
        f += _W * (q - q_ref)
        lo = np.maximum(robot.lower - q, -_STEP)
        hi = np.minimum(robot.upper - q, _STEP)
        if self.base_free:
            lo[:2] = np.maximum(lo[:2], base_ref[:2] - 0.35 - q[:2])
            hi[:2] = np.minimum(hi[:2], base_ref[:2] + 0.35 - q[:2])
        else:
            lo[:3] = hi[:3] = 0.0
        A, low, _ = rows
        dq, _ = solve_step(H, f, np.minimum(lo, hi), hi, A, low, PENALTY)
        return dq

    def _measure(self, q):
        st = self.kin.state(q)
        e_p, e_o = self._errors(st.tool)
        rows = self._rows(q, st)
        return st, e_p, e_o, rows

    def solve(self, q0, iterations: int, via=None):
        """Iterate QP steps from ``q0`` (9,); return (q, e_p, e_o, clearance slack).

        Stops when the tool is within half the tolerances and the clearance rows
        hold, when the error stalls close to the target, or when it has stopped
        shrinking far from it (a local minimum against an obstacle). With ``via``
        (3,), the tool first goes to that point (within ``VIA_TOL``, no orientation):
        a pre-reach in front of a target in a compartment, so that the tool enters
        it instead of coming down on the board above.
        """
        q, base_ref = q0.copy(), q0[:3].copy()
        if via is not None:
            target = self.p, self.R, self.pos_tol, self.ori_tol
            self.p, self.R, self.pos_tol = np.asarray(via, float), None, 2 * VIA_TOL
            try:
                q, *_ = self._iterate(q, q0, base_ref, iterations)
            finally:
                self.p, self.R, self.pos_tol, self.ori_tol = target
        return self._iterate(q, q0, base_ref, iterations)

    def _iterate(self, q, q0, base_ref, iterations: int):
        errs = []
        st, e_p, e_o, rows = self._measure(q)
        for _ in range(iterations):
            err_p = float(np.linalg.norm(e_p))
            err_o = 0.0 if e_o is None else float(np.linalg.norm(e_o))
            slack = rows[2]
            if err_p <= 0.5 * self.pos_tol and err_o <= 0.5 * self.ori_tol and slack >= -1e-3:
                break
            err = err_p + 0.1 * err_o
            within = err_p <= self.pos_tol and err_o <= self.ori_tol and slack >= -1e-3
            if within and errs and errs[-1] - err < 2e-5:
                break  # stalled on an active constraint, close enough for a goal seed
            if len(errs) >= STUCK_WINDOW and err > 0.9 * errs[-STUCK_WINDOW] and err > 0.05:
                break  # stuck far from the target
            errs.append(err)
            dq = self._step(q, q0, base_ref, st, e_p, e_o, rows)
            self.steps += 1
            if dq is None or not np.all(np.isfinite(dq)) or np.abs(dq).max() < 1e-7:
                break  # no step possible (or none left: a fixed point)
            q = np.clip(q + dq, self.robot.lower, self.robot.upper)
            st, e_p, e_o, rows = self._measure(q)
        return q, e_p, e_o, rows[2]


def _nearest(v, n: int) -> np.ndarray:
    """Indices of the ``n`` smallest entries of ``v`` (all when it has no more), unordered."""
    return np.arange(len(v)) if len(v) <= n else np.argpartition(v, n)[:n]


#: regularisation weights towards the start posture (base free, arm lightly held)
_W = np.r_[0.0, 0.0, 0.0, np.full(6, 1e-3)]
#: trust region of one step (m, m, rad, arm rad)
_STEP = np.r_[0.08, 0.08, 0.15, np.full(6, 0.25)]
#: steps over which an error shrinking by less than 10 % far from the target means stuck
STUCK_WINDOW = 6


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
    try something different; the first ``opts.skip`` found are not yielded. At most
    ``opts.max_ik_attempts`` IK attempts and ``opts.max_ik_steps`` QP steps over all
    of them (counts).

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
    poses = candidate_poses(ctx, target_p, goal_base, opts, geo)
    if target_p is None:
        if len(poses):
            q = robot.home(poses[0])
            yield GoalCandidate(q, 0.0, None, 0.0, _route(ctx, geo, q))
        return
    found, attempts, steps = [], 0, 0
    for pose in poses:
        if attempts >= opts.max_ik_attempts or len(found) >= opts.max_candidates + opts.skip:
            return
        if steps >= opts.max_ik_steps:
            log.debug("goal search: %d QP steps spent after %d IK attempts", steps, attempts)
            return
        if ctx.component(pose) != start_comp or _near_any(pose, found):
            continue
        attempts += 1
        res = _ik_at(ctx, pose, target_p, target_R, goal_base is None, opts, pos_tol, ori_tol)
        q, e_p, e_o, slack, ok, n = res
        steps += n
        ok = ok and ctx.component(q[:3]) == start_comp
        # the base moves during IK: a start pose far from the earlier ones may still end at one
        ok = ok and not _near_any(q[:3], found)
        log.debug("IK from %s: err %.4f m, slack %.3f, ok %s", pose, e_p, slack, ok)
        if ok:
            cand = GoalCandidate(q, e_p, e_o, float(slack), _route(ctx, geo, q))
            found.append(cand)
            if len(found) > opts.skip:
                yield cand


def _ik_at(ctx, pose, target_p, target_R, base_free, opts, pos_tol, ori_tol):
    """IK from base pose ``pose`` (3,): (q (9,), |e_p| m, |e_o| rad or None, slack m, ok,
    QP steps taken).

    Starts from :data:`READY_ARM` (through :func:`pre_reach_point` for a target
    under a board); for an oriented target with the wrist angles of
    :func:`wrist_seed` (from the ready wrist the search often stalls against a
    wrist joint limit), and once more from the ready wrist when that misses.
    """
    robot = ctx.robot
    via = pre_reach_point(ctx, pose, target_p, target_R)
    q0 = np.concatenate([pose, READY_ARM])
    starts = [q0]
    if target_R is not None:
        q1 = q0.copy()
        q1[6:] = wrist_seed(reach_kinematics(robot), q0, target_R)
        starts.insert(0, q1)
    steps = 0
    for q_init in starts:
        solver = _IkSolver(ctx, target_p, target_R, base_free, pos_tol=pos_tol, ori_tol=ori_tol)
        q, e_p, e_o, slack = solver.solve(q_init, opts.ik_iterations, via=via)
        steps += solver.steps
        e_p = float(np.linalg.norm(e_p))
        e_o = None if e_o is None else float(np.linalg.norm(e_o))
        ok = e_p <= pos_tol and (e_o is None or e_o <= ori_tol)
        ok = ok and slack >= -2e-3 and robot.within_limits(q) and not robot.self_collision(q)
        if ok:
            break
    return q, e_p, e_o, slack, ok, steps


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
    return float(route_lengths(ctx, geo, np.asarray(q)[:3])[0])
