"""``ompl`` and ``ompl_rs`` baselines: OMPL RRTConnect over the 9-DoF space, simplified, timed.

Pipeline (wbmp's world, goal-candidate policy, finish and truth report, see
:mod:`wbmp.bench.baselines.common`), for each goal candidate and each of
``attempts`` searches (as many as wbmp's variants, the time left split evenly
between the searches still to come on a candidate):

1. search: OMPL RRTConnect on (base space) × R⁶, state validity =
   :class:`CoalChecker` (coal ``collide`` with the problem clearance as security
   margin, self-collision with pinocchio), OMPL's discrete motion checking at
   :data:`CHECK_RESOLUTION` of the space's extent;
2. ``SimpleSetup.simplifySolution`` (OMPL's PathSimplifier: shortcutting,
   vertex reduction, smoothing);
3. knots a differential drive executes:

   * ``ompl`` (:class:`OmplPlanner`): the base is searched as holonomic
     (SE(2)) and converted to rotate–drive–rotate (turn to face the next
     waypoint, drive straight, arm interpolated along), every piece densely
     re-checked with half the clearance as margin; a colliding piece is retried
     driving forward or backward (the final turn either way round);
   * ``ompl_rs`` (:class:`OmplReedsSheppPlanner`): the base is OMPL's
     Reeds–Shepp space (forward and backward arcs of radius
     :data:`TURNING_RADIUS` and straight lines), so the search itself knows the
     base drives like a car; the simplified path is sampled along its
     Reeds–Shepp curves (every :data:`RS_KNOT_STEP` of travel and at every
     cusp), no conversion, and those knots densely re-checked with half the
     clearance as margin (as ``ompl``'s conversion is);
4. TOPP-RA, verification, Solution (:func:`wbmp.planning.attempts.finish_motion`).

OMPL's RNG is seeded once per process (OMPL allows one seed) with the first problem's
``options.seed``, so a run over the same problems in the same order repeats.
"""

from __future__ import annotations

import logging

import numpy as np

from wbmp.bench.baselines.common import VARIANTS, Setup, convert_checked
from wbmp.planning.attempts import Outcome
from wbmp.solution import Solution, Status

log = logging.getLogger("wbmp")

#: OMPL's discrete motion-check resolution, fraction of the state space's extent.
#: Chosen by measurement (``wbmp bench problems/bench --planners ompl`` at 0.005, 0.01,
#: 0.02 and 0.04; README, Benchmark): the fastest with the best verified success.
CHECK_RESOLUTION = 0.01
#: turning radius of the ``ompl_rs`` base, m (the RobuTER turns in place: a small radius
#: lets the car-like search turn almost on the spot, at the yaw-rate limit)
TURNING_RADIUS = 0.2
#: largest base travel between two knots of an ``ompl_rs`` path, m
RS_KNOT_STEP = 0.05


def ompl_modules():
    # lazy: OMPL is an optional extra (bench baselines)
    from ompl import base as ob

    # lazy: OMPL is an optional extra (bench baselines)
    from ompl import geometric as og

    # lazy: OMPL is an optional extra (bench baselines)
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
    return ob, og, ou


_SEEDED = []


def seed_ompl_once(ou, seed: int) -> None:
    """Seed OMPL's RNG (allowed once per process; later planners draw from that stream)."""
    if not _SEEDED:
        ou.RNG.setSeed(max(1, int(seed) + 1))
        _SEEDED.append(seed)


class OmplPlanner:
    """RRTConnect baseline with a holonomic base search (reusable across problems).

    Parameters
    ----------
    robot : wbmp.robot.Robot, optional
        Loaded from the problem when None.
    simplify_time : float
        Seconds given to OMPL's simplifier.
    attempts : int
        Searches (new samples) per goal candidate, as many as wbmp's variants
        (:data:`~wbmp.bench.baselines.common.VARIANTS`); each gets an even share of
        the time left (:meth:`~wbmp.bench.baselines.common.Setup.share`).
    check_resolution : float
        OMPL's motion-check resolution (fraction of the space's extent).
    """

    name = "ompl"
    #: what :meth:`_knots` makes (named when it collides)
    knots_name = "rotate-drive-rotate path"

    def __init__(
        self,
        robot=None,
        simplify_time: float = 1.0,
        attempts: int = VARIANTS,
        check_resolution: float = CHECK_RESOLUTION,
    ):
        self.robot = robot
        self.simplify_time = float(simplify_time)
        self.attempts = int(attempts)
        self.check_resolution = float(check_resolution)

    def plan(self, problem, world=None, progress=None, index=None) -> Solution:
        """Plan ``problem`` in ``world`` (built when None; ``index``: its
        :class:`~wbmp.planning.index.WorldIndex`); never raises on planning failure."""
        robot, su = Setup.for_plan(self.robot, problem, world, index)
        checker = su.checker(problem.options.clearance)
        if not checker.valid(su.q_start):
            # the margin can make a tight start invalid: search without it
            checker = su.checker(0.0)
            if not checker.valid(su.q_start):
                return su.fail(Status.START_IN_COLLISION, "the start configuration collides")
        seed = int(problem.options.seed)

        def attempt(cand, k):
            q_goal = cand.q
            chk = checker if checker.valid(q_goal) else su.checker(0.0)
            found = self._search(su, chk, q_goal, seed + k, su.share(k, self.attempts))
            if found is None:
                return Outcome(Status.INFEASIBLE, "RRTConnect found no path")
            with su.clock.stage("optimise", "simplified path to drivable knots"):
                K = self._knots(su, chk, q_goal, found)
            if K is None:
                return Outcome(Status.INFEASIBLE, f"the {self.knots_name} collides")
            return su.finish(K)

        return su.run(attempt, range(self.attempts))

    # -- the two variants differ only here ----------------------------------------------
    def _base_space(self, ob):
        return ob.SE2StateSpace()

    def _knots(self, su, checker, q_goal, found):
        """Drivable knots (M, 9) from the simplified path, or None."""
        W, _, _ = found
        # the converted path keeps half the clearance (the verifier, the arbiter, keeps none)
        return convert_checked(W, q_goal[2], su.checker(0.5 * checker.margin))

    # ----------------------------------------------------------------------------------
    def _search(self, su, checker, q_goal, seed, budget):
        """RRTConnect + simplification within ``budget`` s: (waypoints (K, 9), path, space)
        or None."""
        ob, og, ou = ompl_modules()
        seed_ompl_once(ou, seed)
        lo, hi = np.asarray(su.world.bounds[0], float), np.asarray(su.world.bounds[1], float)
        robot = su.robot
        base = self._base_space(ob)
        b = ob.RealVectorBounds(2)
        for i in range(2):
            b.setLow(i, float(lo[i]))
            b.setHigh(i, float(hi[i]))
        base.setBounds(b)
        arm = ob.RealVectorStateSpace(6)
        b2 = ob.RealVectorBounds(6)
        for i in range(6):
            b2.setLow(i, float(robot.lower[3 + i]))
            b2.setHigh(i, float(robot.upper[3 + i]))
        arm.setBounds(b2)
        space = ob.CompoundStateSpace()
        space.addSubspace(base, 1.0)
        space.addSubspace(arm, 0.5)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(lambda s: checker.valid(state_to_q(s)))
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.check_resolution)
        start, goal = si.allocState(), si.allocState()
        q_to_state(su.q_start, start)
        q_to_state(q_goal, goal)
        ss.setStartAndGoalStates(start, goal)
        ss.setPlanner(og.RRTConnect(si))
        simplify = min(self.simplify_time, 0.25 * budget)
        with su.clock.stage("seed", "OMPL RRTConnect"):
            status = ss.solve(float(max(0.05, budget - simplify)))
        if not ss.haveExactSolutionPath():
            log.info("%s: %s", self.name, status)
            return None
        with su.clock.stage("optimise", "OMPL path simplification"):
            ss.simplifySolution(max(0.01, simplify))
            path = ss.getSolutionPath()
            W = np.array([state_to_q(path.getState(k)) for k in range(path.getStateCount())])
        W[0], W[-1] = su.q_start, q_goal
        return W, path, (space, base, ss)


class OmplReedsSheppPlanner(OmplPlanner):
    """RRTConnect baseline whose base is OMPL's Reeds–Shepp space (car-like, reverses).

    Parameters
    ----------
    turning_radius : float
        m (default :data:`TURNING_RADIUS`); the others as :class:`OmplPlanner`.
    """

    name = "ompl_rs"
    knots_name = "Reeds-Shepp path"

    def __init__(self, robot=None, turning_radius: float = TURNING_RADIUS, **kw):
        super().__init__(robot, **kw)
        self.turning_radius = float(turning_radius)

    def _base_space(self, ob):
        return ob.ReedsSheppStateSpace(self.turning_radius)

    def _knots(self, su, checker, q_goal, found):
        """The Reeds–Shepp knots, densely re-checked with half the clearance as margin
        (as the ``ompl`` conversion is), or None when a piece collides."""
        _, path, (space, base, _) = found
        K = reeds_shepp_knots(space, base, path, RS_KNOT_STEP, self.turning_radius)
        K[:, 2] += 2 * np.pi * np.round((su.q_start[2] - K[0, 2]) / (2 * np.pi))
        K[0] = su.q_start
        if not su.checker(0.5 * checker.margin).motion_valid(K):
            return None
        return K


def state_to_q(s) -> np.ndarray:
    """Configuration (9,) of a compound (base, arm) OMPL state."""
    b, a = s[0], s[1]
    return np.array([b.getX(), b.getY(), b.getYaw(), *(a[i] for i in range(6))])


def q_to_state(q, s) -> None:
    """Write configuration q (9,) into a compound (base, arm) OMPL state (yaw wrapped)."""
    s[0].setX(float(q[0]))
    s[0].setY(float(q[1]))
    s[0].setYaw(float(np.angle(np.exp(1j * q[2]))))
    for i in range(6):
        s[1][i] = float(q[3 + i])


def reeds_shepp_knots(space, base, path, step: float, radius: float, fine: float = 0.005):
    """Knots (M, 9) along an OMPL path in a (Reeds–Shepp base, arm) compound space.

    Each edge is sampled with the space's own interpolation (the curve OMPL
    checked) every ``fine`` m of Reeds–Shepp length; kept are samples
    ``step`` m of base travel apart, the ends of every arc (``radius`` m) and line
    and every cusp (where the base reverses, so that TOPP-RA's path stops there),
    and the edge ends: each knot segment is then one arc or line, which TOPP-RA's
    path reproduces exactly. θ is unwrapped.

    Returns
    -------
    ndarray (M, 9)
    """
    tmp = space.allocState()
    out = [state_to_q(path.getState(0))]
    for k in range(path.getStateCount() - 1):
        a, b = path.getState(k), path.getState(k + 1)
        length = float(base.distance(a[0], b[0]))
        n = max(2, int(np.ceil(length / fine)))
        S = []
        for t in np.linspace(0.0, 1.0, n + 1)[1:]:
            space.interpolate(a, b, float(t), tmp)
            S.append(state_to_q(tmp))
        S = np.array([out[-1], *S])
        S[:, 2] = np.unwrap(S[:, 2])
        d = np.diff(S[:, :2], axis=0)
        th = 0.5 * (S[1:, 2] + S[:-1, 2])
        fwd = np.cos(th) * d[:, 0] + np.sin(th) * d[:, 1]  # signed travel of each fine step
        # piece of each fine step: direction (±1) and turn (-1 right, 0 straight, 1 left);
        # a knot goes where either changes (a cusp, or an arc meeting a line)
        moving = np.abs(fwd) > 1e-9
        turn = np.round(np.diff(S[:, 2]) * radius / np.where(moving, np.abs(fwd), 1.0))
        piece = np.stack([np.sign(fwd), turn], axis=1)[moving]
        idx = np.flatnonzero(moving)
        change = np.any(piece[1:] != piece[:-1], axis=1)
        breaks = set(idx[1:][change].tolist())  # first step of a new piece starts at S[i]
        travel = np.r_[0.0, np.cumsum(np.abs(fwd))]
        last = 0.0
        for i in range(1, len(S)):
            if i in breaks or travel[i] - last >= step or i == len(S) - 1:
                out.append(S[i])
                last = travel[i]
    K = np.array(out)
    K[:, 2] = np.unwrap(K[:, 2])
    return K
