"""``ompl`` baseline: OMPL RRTConnect over the 9-DoF space, simplified, made diff-drive, timed.

Pipeline (same world, goal configuration, verifier and TOPP-RA as wbmp, see
:mod:`wbmp.bench.baselines.common`):

1. goal configuration: first candidate of ``iter_goal_configurations``, as wbmp;
2. search: OMPL RRTConnect on SE(2) × R⁶ (the base treated as holonomic), state
   validity = :class:`CoalChecker` (coal ``collide`` with the problem clearance as
   security margin, self-collision with pinocchio), OMPL's discrete motion
   checking at 1 % of the space extent;
3. ``SimpleSetup.simplifySolution`` (OMPL's PathSimplifier: shortcutting,
   vertex reduction, smoothing);
4. rotate–drive–rotate conversion of the base (turn to face the next waypoint,
   drive straight, arm interpolated along), every piece densely re-checked
   with half the clearance as margin; a colliding piece is retried driving
   forward or backward (the final turn either way round); when no option is
   free, the problem is re-planned (new RRT samples) until the time limit;
5. TOPP-RA, coal verification, Solution.

OMPL's RNG is seeded once per process (OMPL allows one seed) with the first problem's
``options.seed``, so a run over the same problems in the same order repeats.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from wbmp.bench.baselines.common import Setup, convert_checked
from wbmp.solution import Solution, Status

log = logging.getLogger("wbmp")


def _ompl():
    from wbmp.errors import require

    ob, og, ou = (require(f"ompl.{m}") for m in ("base", "geometric", "util"))

    ou.setLogLevel(ou.LOG_ERROR)
    return ob, og, ou


_SEEDED = []


def _seed_once(ou, seed: int) -> None:
    """Seed OMPL's RNG (allowed once per process; later planners draw from that stream)."""
    if not _SEEDED:
        ou.RNG.setSeed(max(1, int(seed) + 1))
        _SEEDED.append(seed)


class OmplPlanner:
    """RRTConnect baseline (reusable across problems).

    Parameters
    ----------
    robot : wbmp.robot.Robot, optional
        Loaded from the problem when None.
    time_limit : float or None
        Seconds of search per problem (None: the problem's ``time_limit``).
    simplify_time : float
        Seconds given to OMPL's simplifier.
    attempts : int
        Searches (with new seeds) when the converted path collides.
    """

    name = "ompl"

    def __init__(
        self,
        robot=None,
        time_limit: float | None = 10.0,
        simplify_time: float = 1.0,
        attempts: int = 3,
    ):
        self.robot = robot
        self.time_limit = time_limit
        self.simplify_time = float(simplify_time)
        self.attempts = int(attempts)

    def plan(self, problem, world=None, progress=None) -> Solution:
        """Plan ``problem`` in ``world`` (built when None); never raises on planning failure."""
        t_start, robot, su = Setup.for_plan(self.robot, problem, world)
        clock = su.clock
        limit = self.time_limit if self.time_limit is not None else problem.options.time_limit
        checker = su.checker(problem.options.clearance)
        if not checker.valid(su.q_start):
            # the margin can make a tight start invalid: search without it
            checker = su.checker(0.0)
            if not checker.valid(su.q_start):
                return su.fail(
                    Status.START_IN_COLLISION, "the start configuration collides", t_start
                )
        q_goal = su.goal_configuration()
        if q_goal is None:
            return su.fail(Status.UNREACHABLE_GOAL, "no goal configuration found", t_start)
        if not checker.valid(q_goal):
            checker = su.checker(0.0)
        # the converted path keeps half the clearance (the verifier, the arbiter, keeps none)
        loose = su.checker(0.5 * checker.margin)
        seed = int(problem.options.seed)
        last = "no path found"
        for attempt in range(self.attempts):
            remaining = limit - (time.perf_counter() - t_start)
            if remaining <= 0.05:
                return su.fail(Status.TIMEOUT, f"time limit of {limit} s reached ({last})", t_start)
            W = self._search(su, checker, q_goal, seed + attempt, remaining, clock)
            if W is None:
                last = "RRTConnect found no path"
                continue
            t0 = time.perf_counter()
            K = convert_checked(W, q_goal[2], loose)
            clock["optimise"] = clock.get("optimise", 0.0) + time.perf_counter() - t0
            if K is not None:
                return su.finish(K, t_start)
            last = "the rotate-drive-rotate path collides"
            log.info("%s: ompl attempt %d: %s", problem.name, attempt, last)
        return su.fail(Status.INFEASIBLE, last, t_start)

    def _search(self, su, checker, q_goal, seed, time_left, clock):
        """RRTConnect + simplification; waypoints (K, 9) or None."""
        ob, og, ou = _ompl()
        _seed_once(ou, seed)
        lo, hi = np.asarray(su.world.bounds[0], float), np.asarray(su.world.bounds[1], float)
        robot = su.robot
        se2 = ob.SE2StateSpace()
        b = ob.RealVectorBounds(2)
        for i in range(2):
            b.setLow(i, float(lo[i]))
            b.setHigh(i, float(hi[i]))
        se2.setBounds(b)
        arm = ob.RealVectorStateSpace(6)
        b2 = ob.RealVectorBounds(6)
        for i in range(6):
            b2.setLow(i, float(robot.lower[3 + i]))
            b2.setHigh(i, float(robot.upper[3 + i]))
        arm.setBounds(b2)
        space = ob.CompoundStateSpace()
        space.addSubspace(se2, 1.0)
        space.addSubspace(arm, 0.5)
        ss = og.SimpleSetup(space)
        q = np.zeros(9)

        def to_q(s):
            q[0], q[1], q[2] = s[0].getX(), s[0].getY(), s[0].getYaw()
            for i in range(6):
                q[3 + i] = s[1][i]
            return q

        ss.setStateValidityChecker(lambda s: checker.valid(to_q(s)))
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(0.005)
        start, goal = si.allocState(), si.allocState()
        for st, v in ((start, su.q_start), (goal, q_goal)):
            st[0].setX(float(v[0]))
            st[0].setY(float(v[1]))
            st[0].setYaw(float(np.angle(np.exp(1j * v[2]))))
            for i in range(6):
                st[1][i] = float(v[3 + i])
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(si))
        t0 = time.perf_counter()
        status = ss.solve(float(max(0.05, time_left - self.simplify_time)))
        clock["seed"] = clock.get("seed", 0.0) + time.perf_counter() - t0
        if not ss.haveExactSolutionPath():
            log.info("ompl: %s", status)
            return None
        t0 = time.perf_counter()
        ss.simplifySolution(self.simplify_time)
        path = ss.getSolutionPath()
        W = np.array([to_q(path.getState(k)).copy() for k in range(path.getStateCount())])
        clock["optimise"] = clock.get("optimise", 0.0) + time.perf_counter() - t0
        W[0], W[-1] = su.q_start, q_goal
        return W
