"""Pieces every baseline shares with wbmp: start, goal configuration, collision test, finish.

The baselines must be judged on the same ground as wbmp, so they share its code
(not copies of it):

* the same :class:`wbmp.perception.World` (the map the runner built once) and
  wbmp's per-world index (costmap, the map verifier: map and self-collision only,
  never the true primitives);
* the same goal-candidate policy (:meth:`Setup.run` =
  :func:`wbmp.planning.attempts.try_candidates`): up to ``max_candidates`` goal
  configurations of :func:`wbmp.planning.goal.ik.iter_goal_configurations`, in
  wbmp's order, several search variants each, the problem's time limit;
* the same finish (:meth:`Setup.finish` = :func:`wbmp.planning.attempts.finish_motion`):
  TOPP-RA with still joints snapped and one denser retry, the sideways-slip bound,
  the coal verification, :func:`wbmp.planning.outputs.build_solution`; and the same
  truth report after planning (:mod:`wbmp.planning.verify.truth`).

:class:`CoalChecker` is the fast yes/no collision test used *during* search:
coal ``collide`` (not ``distance``) of the URDF collision geometry against the
triangle mesh of the occupied voxels (the verifier's mesh), inflated by a
security margin, plus pinocchio self-collision.
"""

from __future__ import annotations

import logging

import coal
import numpy as np
import pinocchio as pin
from scipy import ndimage

from wbmp.perception.build import build_world
from wbmp.planning.attempts import StageClock, fail, finish_motion, goal_candidates, try_candidates
from wbmp.planning.index import WorldIndex
from wbmp.planning.pipeline import goal_spec, start_configuration
from wbmp.planning.planner import PlannerOptions
from wbmp.planning.verify.coal_check import bounding_radius, densify, voxel_mesh
from wbmp.planning.verify.truth import add_truth_report
from wbmp.robot import load_robot
from wbmp.solution import Solution

log = logging.getLogger("wbmp")

#: search variants per goal candidate of every baseline: as many as wbmp tries
#: (:meth:`wbmp.planning.Planner.plan`: two arm-unfolding fractions per candidate)
VARIANTS = 2


class CoalChecker:
    """Boolean collision test of configurations against one occupancy mask.

    Parameters
    ----------
    robot : wbmp.robot.Robot
    mask : ndarray of bool (nx, ny, nz)
        Occupied voxels (the planner's map).
    origin : ndarray (3,)
        Lower corner of voxel (0, 0, 0), m.
    resolution : float
        Voxel size, m.
    margin : float
        Security margin (m): geometry closer than this to the map counts as a collision.
    """

    def __init__(self, robot, mask, origin, resolution, margin: float = 0.0, verifier=None):

        self.robot, self.margin = robot, float(margin)
        self.origin, self.res = np.asarray(origin, float), float(resolution)
        self.mask = np.asarray(mask, bool)
        if verifier is not None:  # same mask: reuse its mesh and distance transform
            self.mesh, self.edt = verifier.mesh, verifier.edt
        else:
            self.mesh = voxel_mesh(self.mask, self.origin, self.res)
            self.edt = (
                ndimage.distance_transform_edt(~self.mask) * self.res
                if self.mask.any()
                else np.full(self.mask.shape, np.inf)
            )
        self.gm = robot.collision_model
        self.gd = pin.GeometryData(self.gm)
        self.radius = np.array([bounding_radius(g.geometry) for g in self.gm.geometryObjects])
        self.req = coal.CollisionRequest()
        self.req.security_margin = self.margin
        self.req.num_max_contacts = 1
        self.identity = coal.Transform3s()
        self.n_checks = 0

    def _cell(self, p):
        i = np.floor((p - self.origin) / self.res).astype(int)
        if np.any(i < 0) or np.any(i >= self.mask.shape):
            return None
        return tuple(i)

    def valid(self, q) -> bool:
        """True when configuration ``q`` (9,) is within joint limits and collision-free."""
        self.n_checks += 1
        robot = self.robot
        q = np.asarray(q, float)
        if np.any(q[3:] < robot.lower[3:]) or np.any(q[3:] > robot.upper[3:]):
            return False
        pin.framesForwardKinematics(robot.model, robot.data, q)
        pin.updateGeometryPlacements(robot.model, robot.data, self.gm, self.gd)
        if self.mesh is not None:
            for k, go in enumerate(self.gm.geometryObjects):
                M = self.gd.oMg[k]
                c = self._cell(M.translation)
                if c is None:
                    if M.translation[2] < 0 or M.translation[2] > 3.0:
                        return False
                    continue
                if self.mask[c]:
                    return False
                if self.edt[c] - self.radius[k] - self.res > self.margin:
                    continue
                tf = coal.Transform3s(M.rotation, M.translation)
                res = coal.CollisionResult()
                if coal.collide(go.geometry, tf, self.mesh, self.identity, self.req, res):
                    return False
        return not pin.computeCollisions(self.gm, self.gd, True)

    def motion_valid(self, Q, step: float = 0.03) -> bool:
        """True when the linear motion through Q (K, 9), densified to ``step`` m, is valid."""

        S = densify(self.robot, Q, step)
        return all(self.valid(q) for q in S)

    def first_invalid(self, Q, step: float = 0.03) -> int:
        """Index of the first segment of Q (K, 9) containing an invalid configuration, or -1."""
        for k in range(len(Q) - 1):
            if not self.motion_valid(Q[k : k + 2], step):
                return k
        return -1


class Setup:
    """Start, goal spec, planning context, verifier and stage clock of one problem.

    The planning context and the verifier are wbmp's own per-world index
    (:class:`wbmp.planning.index.WorldIndex`: the map and self-collision only), shared
    with the other planners when the caller hands it (``index``).
    """

    def __init__(self, problem, robot, world, clock=None, index=None):
        self.problem, self.robot, self.world = problem, robot, world
        self.index = index if index is not None else WorldIndex(world)
        self.clock = clock if clock is not None else StageClock()
        opts = problem.options
        self.limits = opts.limits.apply(robot.limits)
        with self.clock.stage("map"):  # built once per world, by whichever planner comes first
            self.ctx, self.verifier = self.index.context(robot, opts.clearance)
        self.mask = self.verifier.mask
        self.origin, self.res = world.grid.origin, world.grid.resolution
        self.q_start = start_configuration(problem, robot)
        self.goal = goal_spec(problem)

    @classmethod
    def for_plan(cls, robot, problem, world, index=None):
        """(robot, Setup) at the top of a baseline's ``plan``: the robot loaded and the world
        built when not given (the world's build is not timed); ``index``: the world's
        :class:`~wbmp.planning.index.WorldIndex` when the caller keeps one."""
        robot = robot or load_robot(problem.robot_path)
        if index is not None:
            world = index.world
        elif world is None:
            world = build_world(problem, robot)
        return robot, cls(problem, robot, world, index=index)

    def checker(self, margin: float) -> CoalChecker:
        """A :class:`CoalChecker` on this problem's map sharing the verifier's mesh."""
        return CoalChecker(self.robot, self.mask, self.origin, self.res, margin, self.verifier)

    def run(self, attempt, variants) -> Solution:
        """wbmp's goal-candidate policy with a baseline's ``attempt(candidate, variant)``
        (:func:`wbmp.planning.attempts.try_candidates`: the same candidates in the same
        order, the same count, the problem's time limit), then the truth report."""

        defaults = PlannerOptions()
        cands = goal_candidates(self.ctx, self.q_start, self.goal, defaults.goal)
        sol = try_candidates(
            self.problem,
            cands,
            self.clock,
            attempt,
            max_candidates=defaults.max_candidates,
            variants=variants,
            time_limit=self.problem.options.time_limit,
        )
        verifier = self.index.truth_verifier(self.robot)
        add_truth_report(sol, self.world, self.robot, defaults.verify_step, verifier=verifier)
        return sol

    def finish(self, Q) -> Solution:
        """wbmp's finish for the geometric knots Q (K, 9): TOPP-RA (still joints snapped, a
        denser retry), the slip bound, verification, Solution
        (:func:`wbmp.planning.attempts.finish_motion`)."""

        return finish_motion(
            self.problem,
            self.robot,
            self.verifier,
            self.limits,
            Q,
            self.goal,
            self.clock,
            PlannerOptions().verify_step,
        )

    def fail(self, status, message) -> Solution:

        return fail(self.problem, status, message, self.clock)

    def remaining(self) -> float:
        """Seconds left of the problem's time limit."""
        return self.problem.options.time_limit - self.clock.elapsed()

    def share(self, variant: int, variants: int = VARIANTS) -> float:
        """Seconds for try ``variant`` (0-based) of ``variants`` on one goal candidate: the
        time left split evenly between the tries still to come, so a failed first search
        cannot use up the budget of the second."""
        return max(0.0, self.remaining()) / max(1, int(variants) - int(variant))


def wrap(a):
    """Angle(s) wrapped to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(a, float)))


def rotate_drive_rotate(waypoints, final_theta=None, mode: str = "min_turn") -> np.ndarray:
    """Knots a differential drive can execute through waypoints (K, 9).

    Each base segment becomes: turn in place to face the next waypoint, drive
    straight; ``mode`` ``"min_turn"`` drives backwards when that needs less
    turning, ``"forward"`` / ``"backward"`` force the direction. The arm is
    interpolated linearly along each segment (turn and drive share it by their
    lengths, 0.3 m per rad of turn). At the end the base turns to
    ``final_theta`` (None: no final turn). Headings are continuous (unwrapped).

    Returns
    -------
    ndarray (M, 9)
        Knots, straight lines or turns in place between consecutive rows.
    """
    W = np.asarray(waypoints, float)
    th = float(W[0, 2])
    out = [W[0].copy()]
    for k in range(len(W) - 1):
        a, b = W[k], W[k + 1]
        d = b[:2] - a[:2]
        dist = float(np.hypot(*d))
        cur = out[-1]
        if dist < 1e-6:
            q = b.copy()
            q[:2], q[2] = cur[:2], th
            out.append(q)
            continue
        head = float(np.arctan2(d[1], d[0]))
        fwd, bwd = float(wrap(head - th)), float(wrap(head + np.pi - th))
        dth = {"forward": fwd, "backward": bwd}.get(mode, fwd if abs(fwd) <= abs(bwd) else bwd)
        turn_len, total = 0.3 * abs(dth), 0.3 * abs(dth) + dist
        if abs(dth) > 1e-6:
            th += dth
            q = a + (b - a) * (turn_len / total)
            q[:2], q[2] = cur[:2], th
            out.append(q)
        q = b.copy()
        q[2] = th
        out.append(q)
    if final_theta is not None:
        dth = float(wrap(final_theta - th))
        if abs(dth) > 1e-6:
            q = out[-1].copy()
            q[2] = th + dth
            out.append(q)
    return np.array(out)


def convert_checked(waypoints, final_theta, checker, step: float = 0.03):
    """Rotate–drive–rotate knots through ``waypoints`` (K, 9), each piece collision-checked.

    Segment by segment, the least-turning direction is tried first, then
    forward, then backward; the final turn to ``final_theta`` either way round.
    Returns the knots (M, 9), or None when some segment has no valid option.
    """
    W = np.asarray(waypoints, float)
    out = [W[0].copy()]
    for k in range(len(W) - 1):
        for mode in ("min_turn", "forward", "backward"):
            seg = rotate_drive_rotate(np.array([out[-1], W[k + 1]]), None, mode)
            if checker.motion_valid(seg, step):
                out += list(seg[1:])
                break
        else:
            return None
    if final_theta is not None:
        last = out[-1]
        dth = float(wrap(final_theta - last[2]))
        for turn in (dth, dth - 2 * np.pi if dth > 0 else dth + 2 * np.pi):
            q = last.copy()
            q[2] = last[2] + turn
            if abs(turn) < 1e-6:
                break
            mid = last.copy()
            mid[2] = last[2] + 0.5 * turn  # keeps every knot step below pi (TOPP-RA unwraps)
            if checker.motion_valid(np.array([last, mid, q]), step):
                out += [mid, q]
                break
        else:
            return None
    return np.array(out)
