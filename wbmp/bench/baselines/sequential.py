"""``sequential`` baseline: the thesis' approach — drive the base to a parking pose, then reach.

Pipeline (wbmp's world, goal-candidate policy, finish and truth report, see
:mod:`wbmp.bench.baselines.common`), for each goal candidate in wbmp's order and
each of wbmp's number of variants (:data:`~wbmp.bench.baselines.common.VARIANTS`):

1. parking pose = base of the goal candidate;
2. base route: navfn-like Dijkstra on the 2-D costmap of the base's height
   band (8-connected cells whose distance to the nearest obstacle exceeds the
   inscribed radius plus half the clearance — all of it in the second variant —,
   each step's cost inflated near
   obstacles up to the circumscribed radius), from the start to the parking pose;
3. greedy line-of-sight shortening checked with the footprint circles on the
   costmap (clearance kept), rotate–drive–rotate conversion with each piece
   re-checked with coal (forward / backward alternatives) while the arm stays
   tucked;
4. arm alone, base parked, with 0.8 × the clearance as margin when the goal
   configuration allows it: joint-space straight line from the tucked arm to the
   reaching configuration; when it collides, a via posture (the ready posture or
   a raised one) and, failing that, an OMPL RRTConnect in the 6-D arm space
   (inside the problem's time limit: an even share of the time left, at most
   ``arm_rrt_time``);
5. TOPP-RA on the concatenation (base first, then arm), coal verification, Solution
   (:func:`wbmp.planning.attempts.finish_motion`).
"""

from __future__ import annotations

import logging

import numpy as np

from wbmp.bench.baselines.common import VARIANTS, Setup, convert_checked, wrap
from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.attempts import Outcome
from wbmp.planning.core.grid_graph import free_cell_graph, route_cells
from wbmp.planning.goal.ik import READY_ARM
from wbmp.solution import Solution, Status

log = logging.getLogger("wbmp")

#: half width of the base footprint, m
INSCRIBED = 0.34
#: farthest footprint corner from base_link's origin, m
CIRCUMSCRIBED = float(np.hypot(0.585, 0.34))
#: extra cost factor of a step at zero inflation distance
INFLATION_WEIGHT = 3.0


def grid_route(costmap, start_xy, goal_xy, radius: float) -> np.ndarray | None:
    """Cell-centre route (P, 2) from ``start_xy`` to ``goal_xy`` on a costmap, or None.

    8-connected Dijkstra over cells with distance > ``radius`` (m); a step costs
    its length × (1 + w · max(0, R − d) / R) with R the circumscribed radius.
    """
    d = costmap.dist
    free = d > radius
    s = tuple(costmap.cell_of(np.asarray(start_xy, float)[None])[0])
    g = tuple(costmap.cell_of(np.asarray(goal_xy, float)[None])[0])
    free[s] = free[g] = True
    pen = 1.0 + INFLATION_WEIGHT * np.clip(CIRCUMSCRIBED - d, 0, None) / CIRCUMSCRIBED
    c = route_cells(*free_cell_graph(free, costmap.resolution, pen), s, g)
    if c is None:
        return None
    xs, ys = costmap.cell_centres()
    return np.stack([xs[c[:, 0]], ys[c[:, 1]]], axis=1)


def _segment_poses(a, b_xy, step=0.05, turn_step=0.1) -> tuple[np.ndarray, float]:
    """Poses turning at ``a`` (3,) to face ``b_xy`` (or away, reversing) and driving there."""
    d = np.asarray(b_xy) - a[:2]
    dist = float(np.hypot(*d))
    if dist < 1e-9:
        return a[None].copy(), float(a[2])
    head = float(np.arctan2(d[1], d[0]))
    dth = float(wrap(head - a[2]))
    if abs(dth) > np.pi / 2:
        dth = float(wrap(head + np.pi - a[2]))
    th = a[2] + dth
    nt = max(1, int(np.ceil(abs(dth) / turn_step)))
    turn = np.stack(
        [np.full(nt + 1, a[0]), np.full(nt + 1, a[1]), a[2] + dth * np.linspace(0, 1, nt + 1)], 1
    )
    nd = max(1, int(np.ceil(dist / step)))
    f = np.linspace(0, 1, nd + 1)[:, None]
    drive = np.concatenate([a[:2] + f * d, np.full((nd + 1, 1), th)], axis=1)
    return np.concatenate([turn, drive]), th


class SequentialPlanner:
    """Base first, then arm (reusable across problems).

    Parameters
    ----------
    robot : wbmp.robot.Robot, optional
    arm_rrt_time : float
        Seconds for the arm-space RRTConnect fallback.
    """

    name = "sequential"

    def __init__(self, robot=None, arm_rrt_time: float = 2.0):
        self.robot = robot
        self.arm_rrt_time = float(arm_rrt_time)

    def plan(self, problem, world=None, progress=None, index=None) -> Solution:
        """Plan ``problem`` in ``world`` (built when None; ``index``: its
        :class:`~wbmp.planning.index.WorldIndex`); never raises on planning failure."""
        robot, su = Setup.for_plan(self.robot, problem, world, index)
        checker = su.checker(0.0)
        if not checker.valid(su.q_start):
            return su.fail(Status.START_IN_COLLISION, "the start configuration collides")
        return su.run(lambda cand, k: self._attempt(su, checker, cand.q, k), range(VARIANTS))

    def _attempt(self, su, checker, q_goal, variant=0):
        """Base route to the parking pose of ``q_goal`` (9,), then the arm; Solution or Outcome.

        Variant k keeps (1 + k) / 2 of the clearance between the route and the obstacles
        (k = 0: half, as before; k = 1: all of it, a route further from the walls), and
        the arm's RRTConnect fallback gets an even share of the time left
        (:meth:`~wbmp.bench.baselines.common.Setup.share`), at most ``arm_rrt_time``.
        """

        robot, clr = su.robot, su.problem.options.clearance
        cm, circles = su.ctx.costmap, robot.footprint_circles
        inflate = 0.5 * (1 + int(variant)) * clr
        with su.clock.stage("seed", "grid route of the base"):
            route = grid_route(cm, su.q_start[:2], q_goal[:2], INSCRIBED + inflate)
        if route is None:
            return Outcome(Status.UNREACHABLE_GOAL, "no base route to the parking pose", True)
        route[0], route[-1] = su.q_start[:2], q_goal[:2]

        def ok(poses):
            return footprint_clearance(cm, circles, poses).min() >= clr

        with su.clock.stage("optimise", "line of sight, rotate-drive-rotate, arm"):
            # greedy line of sight: from the current pose, drive to the farthest route cell
            pose, i, way = su.q_start[:3].copy(), 0, [su.q_start[:3].copy()]
            n = len(route)
            while i < n - 1:
                j = i + 1
                while j + 1 < n and ok(_segment_poses(pose, route[j + 1])[0]):
                    j += 1
                _, th = _segment_poses(pose, route[j])
                pose = np.r_[route[j], th]
                way.append(pose.copy())
                i = j
            way = np.array(way)
            W = np.concatenate([way, np.tile(su.q_start[3:], (len(way), 1))], axis=1)
            base_knots = convert_checked(W, q_goal[2], checker)
            if base_knots is None:
                return Outcome(Status.INFEASIBLE, "the base route collides (arm tucked)")
            arm_knots = None
            for margin in (0.8 * clr, 0.0):  # keep a margin for the arm where the goal allows
                arm_chk = su.checker(margin)
                if arm_chk.valid(q_goal) or margin == 0.0:
                    rrt_time = min(self.arm_rrt_time, su.share(variant))
                    arm_knots = self._arm_motion(su, arm_chk, base_knots[-1], q_goal, rrt_time)
                if arm_knots is not None:
                    break
        if arm_knots is None:
            return Outcome(Status.INFEASIBLE, "no collision-free arm motion at the parking pose")
        return su.finish(np.concatenate([base_knots, arm_knots[1:]]))

    def _arm_motion(self, su, checker, q_park, q_goal, rrt_time):
        """Arm-only knots (K, 9) from ``q_park`` (arm tucked) to the reaching arm, or None."""

        qa = q_park.copy()
        qb = q_park.copy()
        qb[3:] = q_goal[3:]
        if checker.motion_valid(np.array([qa, qb])):
            return np.array([qa, qb])
        raised = qa.copy()
        raised[3:] = READY_ARM
        raised[3] = q_goal[3]
        for via_arm in (
            READY_ARM,
            raised[3:],
            0.5 * (qa[3:] + qb[3:]) + np.r_[0, -0.3, 0, 0, 0, 0],
        ):
            via = qa.copy()
            via[3:] = via_arm
            K = np.array([qa, via, qb])
            if checker.motion_valid(K):
                return K
        return self._arm_rrt(su, checker, qa, qb, rrt_time)

    def _arm_rrt(self, su, checker, qa, qb, rrt_time):
        # lazy: needs OMPL, an optional extra
        from wbmp.bench.baselines.ompl_planner import CHECK_RESOLUTION, ompl_modules, seed_ompl_once

        ob, og, ou = ompl_modules()
        seed_ompl_once(ou, int(su.problem.options.seed))
        robot = su.robot
        space = ob.RealVectorStateSpace(6)
        b = ob.RealVectorBounds(6)
        for i in range(6):
            b.setLow(i, float(robot.lower[3 + i]))
            b.setHigh(i, float(robot.upper[3 + i]))
        space.setBounds(b)
        ss = og.SimpleSetup(space)
        q = qa.copy()

        def valid(s):
            for i in range(6):
                q[3 + i] = s[i]
            return checker.valid(q)

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(CHECK_RESOLUTION)
        st, gl = si.allocState(), si.allocState()
        for i in range(6):
            st[i], gl[i] = float(qa[3 + i]), float(qb[3 + i])
        ss.setStartAndGoalStates(st, gl)
        ss.setPlanner(og.RRTConnect(si))
        if rrt_time <= 0.05:  # the time limit is used up
            return None
        ss.solve(float(0.8 * rrt_time))
        if not ss.haveExactSolutionPath():
            return None
        ss.simplifySolution(float(0.2 * rrt_time))
        path = ss.getSolutionPath()
        out = []
        for k in range(path.getStateCount()):
            s = path.getState(k)
            r = qa.copy()
            r[3:] = [s[i] for i in range(6)]
            out.append(r)
        out[0], out[-1] = qa, qb
        return np.array(out)
