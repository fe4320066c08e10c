"""The planner: Problem -> World/SDF -> goal -> seed -> trajopt -> timing -> verify -> Solution.

:class:`Planner` keeps what can be reused across problems (the robot, its
CasADi kinematics); :func:`plan` is the one-call API.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from wbmp.planning.attempts import (
    Outcome,
    StageClock,
    fail,
    finish_motion,
    goal_candidates,
    stage_timing,
    try_candidates,
)
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.goal.ik import GoalOptions
from wbmp.planning.optimise.nlp import compiled_nlp
from wbmp.planning.optimise.trajopt import GoalSpec, TrajectoryOptimiser, TrajoptOptions
from wbmp.planning.seed.lattice import SeedOptions
from wbmp.planning.seed.passage import unreachable_reason
from wbmp.planning.seed.plan import plan_seed_split
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.planning.warm import WarmStart  # noqa: F401  (re-exported: the replan's API)
from wbmp.solution import Solution, Status

log = logging.getLogger("wbmp")

#: highest tool point the arm reaches (shoulder 0.73 m + reach 1.03 m), m
MAX_TOOL_HEIGHT = 1.75
#: farthest horizontal distance from the base's footprint centre to a reachable target, m
MAX_HORIZONTAL_REACH = 1.35


@dataclass(frozen=True)
class PlannerOptions:
    """Options of the whole pipeline (problem ``options`` override knots/clearance/time)."""

    goal: GoalOptions = field(default_factory=GoalOptions)
    seed: SeedOptions = field(default_factory=SeedOptions)
    trajopt: TrajoptOptions = field(default_factory=TrajoptOptions)
    max_candidates: int = 3
    verify_step: float = 0.02
    #: simulate executing the motion (encoder odometry + Kanayama tracking) after planning;
    #: reported in ``metrics`` (``execution_*``), not counted in the planning time
    execution_check: bool = True
    #: after planning, measure the motion against the true primitives (when the problem has
    #: them) and report it (``metrics.min_clearance_truth_m``, a warning on contact); the
    #: planner's decisions never use them (:mod:`wbmp.planning.verify.truth`)
    truth_report: bool = True


#: contact (m) between evaluation points found by the exact check that is re-optimised with
#: the clearance raised by it (more is not a near miss)
REFINE_PENETRATION = 0.05


#: the stage clock and timings of :mod:`wbmp.planning.attempts` (old names kept for callers)
_Clock = StageClock
_timing = stage_timing


class Planner:
    """Reusable whole-body planner for one robot model.

    Parameters
    ----------
    robot : wbmp.robot.Robot, optional
        Loaded from the first problem when None.
    options : PlannerOptions, optional

    Attributes
    ----------
    worlds : wbmp.perception.world_cache.WorldCache
        Worlds built by :meth:`plan`, one per map source: problems in the same
        map reuse the world and its index.
    """

    def __init__(self, robot=None, options: PlannerOptions | None = None):
        from wbmp.perception.world_cache import WorldCache

        self.robot = robot
        self.options = options or PlannerOptions()
        self.worlds = WorldCache()

    def _robot_for(self, problem):
        from wbmp.robot import load_robot

        robot = load_robot(problem.robot_path)
        if self.robot is None or self.robot.model_yaml != robot.model_yaml:
            self.robot = robot
        return self.robot

    def plan(self, problem, progress=None, world=None) -> Solution:
        """Plan ``problem`` (a :class:`wbmp.problem.Problem`); never raises on planning failure.

        Parameters
        ----------
        progress : callable(stage: str, fraction: float or None, info: str), optional
        world : wbmp.perception.World, optional
            A world already built for this problem (skips the map stage).
        """
        robot = self._robot_for(problem)
        # one-off process set-up, outside the time budget: the timing library's import; the
        # NLP of each knot count is set up on first use (:func:`_ensure_nlp`, ``nlp_build``)
        t_build = time.perf_counter()
        import wbmp.planning.timing.topp  # noqa: F401  (toppra's first import is ~0.3 s)

        t_build = time.perf_counter() - t_build
        clock = StageClock(progress)
        if t_build > 0.05:
            clock.times["nlp_build"] = t_build
        if world is None:
            with clock.stage("map", "building the occupancy map and SDF (once per map)"):
                world, _ = self.worlds.get(problem, robot, progress=progress)
        sol = self._plan_in_world(problem, robot, world, clock)
        if self.options.truth_report:
            from wbmp.planning.verify.truth import add_truth_report

            add_truth_report(sol, world, robot, self.options.verify_step)
        from wbmp.perception.unseen import add_unseen_report

        add_unseen_report(sol, world, robot, problem)  # a sensed map: the unseen swept volume
        sol.world, sol.problem_spec = world, problem
        if getattr(problem, "source", None) is not None:
            sol.problem_file = str(problem.source)
        return sol

    def prepare(self, problem, replans: bool = False) -> float:
        """Set up the trajectory NLP of every knot count ``problem`` may use (s taken).

        :meth:`plan` sets each up on first use (about 0.25 s per knot count, reported as
        ``nlp_build``); a benchmark calls this once so that no timed plan pays for it.
        ``replans``: also the IPOPT instances of a replan's shorter rounds
        (:data:`wbmp.planning.warm.REPLAN_MAX_ITER`), as ``wbmp run`` does before it
        starts, so that no timed replan pays for them either.
        """
        from wbmp.planning.warm import REPLAN_MAX_ITER

        t0 = time.perf_counter()
        robot = self._robot_for(problem)
        for n in _knot_counts(problem):
            nlp = compiled_nlp(robot, n, compiled=self.options.trajopt.compiled)
            if replans:
                for warm in (False, True):
                    nlp.solver_with(warm, REPLAN_MAX_ITER)
        return time.perf_counter() - t0

    def replan(self, solution, world, t, q, qd, stop=None) -> Solution:
        """A Solution starting at state (``q``, ``qd``) at time ``t`` of ``solution``: a stop
        along its path (``stop``: already computed, :func:`wbmp.run.braking.brake_along`),
        then a new motion in ``world`` warm-started from the rest of the old one (see
        :mod:`wbmp.run.replan`)."""
        from wbmp.run.replan import replan

        return replan(self, solution, world, t, q, qd, stop=stop)

    def plan_warm(self, problem, world, warm) -> Solution:
        """Plan ``problem`` (its start: a state at rest) in ``world``, reusing an old motion
        (:class:`wbmp.planning.warm.WarmStart`): the replan's planning step, see
        :func:`wbmp.planning.warm.plan_warm`."""
        from wbmp.planning.warm import plan_warm

        return plan_warm(self, problem, world, warm)

    # ------------------------------------------------------------------
    def _plan_in_world(self, problem, robot, world, clock) -> Solution:
        opts = problem.options
        limits = opts.limits.apply(robot.limits)
        with clock.stage("map", "indexing the map (costmap, verifier mesh)"):
            ctx, verifier = world_index(world, robot, opts.clearance)
        q_start = start_configuration(problem, robot)
        goal = goal_spec(problem)
        early = self._early_status(ctx, verifier, q_start, goal)
        if early is not None:
            return self._fail(problem, early[0], early[1], clock)
        cands = goal_candidates(ctx, q_start, goal, self.options.goal)

        def attempt(cand, unfold):
            return self._attempt(problem, ctx, verifier, limits, q_start, goal, clock, cand, unfold)

        return try_candidates(
            problem,
            cands,
            clock,
            attempt,
            max_candidates=self.options.max_candidates,
            variants=(self.options.seed.unfold_fraction, 0.8),
            time_limit=opts.time_limit,
        )

    def _early_status(self, ctx, verifier, q_start, goal):
        """(status, message) for problems decided without planning, else None."""
        robot = ctx.robot
        dm, _, ds = verifier.clearances(q_start)  # the map and the robot only
        if dm < -1e-3:
            return Status.START_IN_COLLISION, f"the start configuration collides (map {dm:.3f} m)"
        if ds < -1e-3:
            return Status.START_IN_COLLISION, "the start configuration collides with itself"
        if not robot.within_limits(q_start):
            return Status.START_IN_COLLISION, "the start arm configuration is outside joint limits"
        if goal.position is not None:
            p = np.asarray(goal.position)
            if ctx.sdf.query(p[None])[0] < 0.04:
                return Status.GOAL_IN_COLLISION, "the target point lies inside an obstacle"
            if p[2] > MAX_TOOL_HEIGHT:
                return Status.UNREACHABLE_GOAL, f"the target is higher than {MAX_TOOL_HEIGHT} m"
            why = unreachable_reason(ctx, q_start, p[:2], MAX_HORIZONTAL_REACH)
            if why is not None:
                return Status.UNREACHABLE_GOAL, why
        if goal.base is not None:
            from wbmp.planning.core.costmap import footprint_clearance

            x, y, th = goal.base
            ths = [th] if th is not None else np.linspace(-np.pi, np.pi, 16, endpoint=False)
            clr = max(
                footprint_clearance(ctx.costmap, robot.footprint_circles, [[x, y, t]])[0]
                for t in ths
            )
            if clr < 0:
                return Status.GOAL_IN_COLLISION, "the goal base pose collides with the map"
            why = unreachable_reason(ctx, q_start, ctx.footprint_centre([x, y, ths[0]]), 0.5)
            if why is not None:
                return Status.UNREACHABLE_GOAL, why
        return None

    def _attempt(self, problem, ctx, verifier, limits, q_start, goal, clock, cand, unfold):
        """One try towards goal candidate ``cand``: seed (arm unfolding over the last
        ``unfold`` of the route), optimisation, finish, and one refinement on small contact."""
        opts = problem.options
        N = None if opts.knots is None else int(opts.knots)  # None: by route length
        with clock.stage("seed", "lattice search for the base route"):
            seed_opts = _replace(self.options.seed, unfold_fraction=unfold)
            deadline = clock.t0 + opts.time_limit
            prefix, seed = plan_seed_split(ctx, q_start, cand.q, N, seed_opts, deadline=deadline)
        if seed is None:
            return Outcome(Status.UNREACHABLE_GOAL, "no base route to the goal configuration", True)
        end = getattr(cand, "end_clearance", None)
        args = (problem, ctx, verifier, limits, prefix, seed, goal, clock)
        return self._optimise(*args, end_clearance=end)

    def _optimise(
        self, problem, ctx, verifier, limits, prefix, seed, goal, clock, end_clearance=None
    ):
        """Optimisation from ``seed`` (N, 9), finish, and one refinement on small contact;
        ``prefix`` (P, 9) or None: a base-only drive before the seed; ``end_clearance``
        (m) or None: the arm's clearance over the final approach
        (:class:`wbmp.planning.warm.WarmStart`)."""
        opts = problem.options
        _ensure_nlp(ctx.robot, len(seed), self.options.trajopt.compiled, clock)
        left = opts.time_limit - clock.elapsed()
        with clock.stage("optimise", "trajectory optimisation (IPOPT)"):
            res = TrajectoryOptimiser(ctx, len(seed), self.options.trajopt).solve(
                seed,
                goal,
                time_limit=max(0.5, left),
                progress=clock.progress,
                end_clearance=end_clearance,
            )
        if not res.ok:
            return Outcome(
                Status.INFEASIBLE,
                f"trajectory optimisation: IPOPT {res.status}, "
                f"largest collision-constraint violation {res.max_violation:.3f} m",
            )
        # a long drive: its base-only part, then the optimised whole-body window
        Q = res.Q if prefix is None else np.vstack([prefix[:-1], res.Q])
        sol = self._finish(problem, ctx, verifier, limits, Q, goal, clock)
        if prefix is None and 0.0 < getattr(sol, "penetration", 0.0) <= REFINE_PENETRATION:
            args = (problem, ctx, verifier, limits, res.Q, goal, clock, sol)
            sol = self._refine(*args, end_clearance=end_clearance)
        return sol

    def _refine(
        self, problem, ctx, verifier, limits, Q, goal, clock, sol, end_clearance=None
    ) -> Solution:
        """One more optimisation from ``Q`` with the clearance raised by the contact found
        between evaluation points by the exact check (spheres are constrained only at knots
        and midpoints); ``end_clearance`` (final approach) raised as much."""
        import dataclasses

        more = sol.penetration + 0.02
        ctx = dataclasses.replace(ctx, clearance=ctx.clearance + more)
        end = None if end_clearance is None else end_clearance + more
        log.debug(
            "re-optimising with clearance %.3f m after %.3f m of contact",
            ctx.clearance,
            sol.penetration,
        )
        with clock.stage("optimise", "trajectory optimisation (IPOPT), more clearance"):
            res = TrajectoryOptimiser(ctx, len(Q), self.options.trajopt).solve(
                Q,
                goal,
                time_limit=max(0.5, problem.options.time_limit - clock.elapsed()),
                end_clearance=end,
            )
        if not res.ok:
            return sol
        return self._finish(problem, ctx, verifier, limits, res.Q, goal, clock)

    def _finish(self, problem, ctx, verifier, limits, Q, goal, clock) -> Solution:
        """TOPP-RA, slip bound, verification, Solution (:func:`finish_motion`), then the
        execution check."""
        robot = ctx.robot
        sol = finish_motion(
            problem, robot, verifier, limits, Q, goal, clock, self.options.verify_step
        )
        if sol.success and self.options.execution_check:
            from types import SimpleNamespace

            tr = sol.trajectory
            timed = SimpleNamespace(ok=True, status="solved", t=tr.t, q=tr.q)
            t0 = time.perf_counter()
            _add_execution_check(sol, timed, robot, problem.options.seed)
            # an evaluation, not planning: timed apart (``timing_s.extra``), as the truth report
            sol.timing_s.extra["execution_check"] = time.perf_counter() - t0
        return sol

    def _fail(self, problem, status, message, clock) -> Solution:
        return fail(problem, status, message, clock)


def robot_circles(ctx) -> np.ndarray:
    """The footprint circles (C, 3) of a context's robot."""
    return np.asarray(ctx.robot.footprint_circles, float)


def world_index(world, robot, clearance: float):
    """(PlanningContext, MotionVerifier) of a world, built once and kept on the world object.

    They depend only on the map (not on the query), so re-planning in the same
    world — another goal, another planner — reuses them; their build time is
    reported in the ``map`` stage. The verifier checks the map and self-collision
    only: planning never reads the ground-truth primitives (DESIGN.md §3).
    """
    from wbmp.perception.world import sdf_mask

    cache = world.__dict__.setdefault("_wbmp_index", {})
    key = (robot.model_yaml, world.unknown_as)
    g = world.grid
    if key not in cache:
        mask = sdf_mask(g, world.unknown_as)
        # the broad phase reads the SDF (distance to occupied centres − res/2) where it looks
        verifier = MotionVerifier(robot, mask, g.origin, g.resolution, (), sdf=world.sdf.values)
        cache[key] = (mask, verifier)
    mask, verifier = cache[key]
    ckey = (*key, float(clearance))
    if ckey not in cache:
        cache[ckey] = PlanningContext.build(
            robot,
            planner_kinematics(robot),
            world.sdf,
            mask,
            g.origin,
            g.resolution,
            clearance,
            costmap=getattr(world, "costmap", None),
        )
        cache[ckey].route_graphs()  # the Dijkstra graphs of goal ranking and seed, once
    return cache[ckey], verifier


def _ensure_nlp(robot, n_knots: int, compiled: bool, clock) -> None:
    """Set up the NLP of ``n_knots`` knots on first use (cached by :func:`compiled_nlp`),
    timed as ``nlp_build``: one-off process set-up, outside the stages, the total and
    ``options.time_limit`` (the clock's start moves on by its duration)."""
    t0 = time.perf_counter()
    compiled_nlp(robot, int(n_knots), compiled=compiled)
    dt = time.perf_counter() - t0
    if dt > 1e-3:
        clock.times["nlp_build"] = clock.times.get("nlp_build", 0.0) + dt
        clock.t0 += dt


def _knot_counts(problem) -> tuple:
    """Knot counts a problem may use: its ``options.knots``, else the route-length set."""
    from wbmp.planning.seed.knots import KNOT_COUNTS

    k = problem.options.knots
    return KNOT_COUNTS if k is None else (int(k),)


def _add_execution_check(sol, timed, robot, seed) -> None:
    from wbmp.planning.execute.tracking import simulate_execution

    rep = simulate_execution(timed, robot, seed=int(seed))
    sol.metrics.extra.update(
        {
            "execution_ok": bool(rep.ok),
            "execution_max_base_error_m": float(rep.max_base_error_m),
            "execution_rms_base_error_m": float(rep.rms_base_error_m),
            "execution_final_tool_error_m": float(rep.final_tool_error_m),
        }
    )


def _replace_trajopt(planner, trajopt):
    """A shallow copy of ``planner`` whose optimiser options are ``trajopt``."""
    import copy

    out = copy.copy(planner)
    out.options = _replace(planner.options, trajopt=trajopt)
    return out


def _replace(obj, **kw):
    import dataclasses

    return dataclasses.replace(obj, **kw)


def start_configuration(problem, robot) -> np.ndarray:
    """Start configuration (9,) of a problem: its base pose and arm (``home`` or 6 angles)."""
    arm = problem.start.arm
    base = np.asarray(problem.start.base, float)
    if isinstance(arm, str):
        return robot.home(base)
    return np.concatenate([base, np.asarray(arm, float)])


def goal_spec(problem) -> GoalSpec:
    """The optimiser's :class:`GoalSpec` of a problem (quaternion wxyz -> rotation matrix)."""
    from wbmp.transforms import quat_wxyz_to_matrix

    ee = problem.goal.end_effector
    base = problem.goal.base
    base = None if base is None else tuple(None if v is None else float(v) for v in base)
    if ee is None:
        return GoalSpec(None, None, 0.05, base)
    R = None if ee.orientation is None else quat_wxyz_to_matrix(ee.orientation)
    return GoalSpec(np.asarray(ee.position, float), R, float(ee.orientation_tolerance), base)


def plan(problem, progress=None, planner: Planner | None = None, world=None) -> Solution:
    """Plan a whole-body reaching motion for ``problem``.

    Parameters
    ----------
    problem : wbmp.problem.Problem or str or Path
        The problem, or a path to its YAML file.
    progress : callable(stage, fraction, info), optional
    planner : Planner, optional
        Reuse a planner across problems.
    world : World, optional
        A prebuilt world for this problem.

    Returns
    -------
    Solution
        ``status`` says whether and why not it was solved.
    """
    if not hasattr(problem, "world"):
        from wbmp.problem import load_problem

        problem = load_problem(problem)
    return (planner or Planner()).plan(problem, progress=progress, world=world)
