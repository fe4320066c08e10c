"""A replan's planning step: plan from a state at rest reusing the motion it replaces.

:func:`plan_warm` (behind :meth:`wbmp.planning.planner.Planner.plan_warm`) tries, in
order, the optimiser from the rest of the old motion repaired around the change, a new
goal (when that failed), a lattice seed to the old goal, and further new goals; its
optimiser gives up on stalled linearisations and keeps its rounds short
(:data:`REPLAN_STALL_RATIO`, :data:`REPLAN_MAX_ITER`). :mod:`wbmp.run.replan` calls it
after the stop along the old path.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from wbmp.planning.attempts import StageClock, goal_candidates, try_candidates
from wbmp.solution import Solution

log = logging.getLogger("wbmp")

#: SCP rounds of a replan's warm seed (a count, not a time, so that the same run gives the
#: same motion on any machine): the warm seeds that gave a motion in ``wbmp bench
#: --dynamic`` took one to three (19 replans); new goals and the old goal follow
WARM_ROUNDS = 3
#: a replan's optimiser gives up on a stalled linearisation (``TrajoptOptions.stall_ratio``)
REPLAN_STALL_RATIO = 0.9
#: IPOPT iterations per round of a replan (its successful rounds took 11-56 in
#: ``wbmp bench --dynamic``; a round that needs 200 is far from a motion)
REPLAN_MAX_ITER = 80
#: the warm seed is tried when the old goal configuration is at most this deep in the map, m
WARM_GOAL_DEPTH = 0.02


@dataclass(frozen=True)
class WarmStart:
    """What a replan reuses from the motion it replaces (:func:`plan_warm`).

    Attributes
    ----------
    goal : ndarray (9,) or None
        The old motion's final configuration, tried before any goal search.
    seed : callable(PlanningContext) -> ndarray (N, 9) or None, optional
        The optimiser's seed from the start towards ``goal`` (e.g. the rest of the old
        motion repaired around the change, :func:`wbmp.run.warmstart.seed_from_rest`);
        returning None skips it.
    end_clearance : float or None
        Clearance (m) the arm keeps over the final approach to ``goal`` when it is less
        than the problem's (the map leaves less at a noisy target), see
        :meth:`wbmp.planning.optimise.trajopt.TrajectoryOptimiser.solve`.
    """

    goal: np.ndarray | None = None
    seed: object = None
    end_clearance: float | None = None


@dataclass(frozen=True)
class GoalConfiguration:
    """A goal candidate given as a configuration (9,) (``end_clearance``: see WarmStart)."""

    q: np.ndarray
    end_clearance: float | None = None


def plan_warm(planner, problem, world, warm: WarmStart) -> Solution:
    """Plan ``problem`` (its start: a state at rest) in ``world``, reusing an old motion.

    The replan's planning step (:mod:`wbmp.run.replan`). In order: the early checks
    (a closed door: ``unreachable_goal`` at once); when the map does not hold the
    old goal ``warm.goal`` (its footprint clear, the rest at most
    :data:`WARM_GOAL_DEPTH` deep), the optimiser from ``warm.seed`` (no goal search,
    no whole-route search; at most :data:`WARM_ROUNDS` SCP rounds);
    when the old goal keeps the clearance, a lattice seed to it; then new goal
    candidates as :meth:`Planner.plan`. When the warm seed was tried and failed, the first
    new goal comes before the old goal (the warm seed ends in the old goal's final
    approach, which is then likely blocked: in ``wbmp bench --dynamic`` this took
    the replans that found it so from 2-2.5 s to under 1 s). No
    execution check or truth report (they are evaluations, and a replan is timed).
    ``metrics.extra["warm_start"]`` says which step gave the result: ``"seed"``,
    ``"old_goal"``, ``"new_goal"`` or ``"early"``.
    """
    from wbmp.planning.planner import (
        _replace,
        _replace_trajopt,
        goal_spec,
        start_configuration,
        world_index,
    )

    trajopt = _replace(
        planner.options.trajopt, stall_ratio=REPLAN_STALL_RATIO, max_iter=REPLAN_MAX_ITER
    )
    fast = _replace_trajopt(planner, trajopt)
    fast.options = _replace(fast.options, execution_check=False)
    robot = planner._robot_for(problem)
    opts = problem.options
    clock = StageClock(None)
    with clock.stage("map", "indexing the map (costmap, verifier mesh)"):
        ctx, verifier = world_index(world, robot, opts.clearance)
    limits = opts.limits.apply(robot.limits)
    q_start = start_configuration(problem, robot)
    goal = goal_spec(problem)
    early = planner._early_status(ctx, verifier, q_start, goal)
    if early is not None:
        sol, used = planner._fail(problem, early[0], early[1], clock), "early"
    else:
        args = (problem, ctx, verifier, limits, q_start, goal, clock)
        sol, used = _warm_attempts(fast, warm, *args)
    sol.metrics.extra["warm_start"] = used
    sol.world, sol.problem_spec = world, problem
    return sol


def _old_goal(warm, ctx, verifier):
    """``(seedable, first)``: whether the warm seed is tried (the old goal at most
    :data:`WARM_GOAL_DEPTH` deep, its footprint clear) and the old goal as the first goal
    candidate (``[]`` unless it keeps the clearance)."""
    from wbmp.planning.core.costmap import footprint_clearance
    from wbmp.planning.planner import robot_circles

    if warm.goal is None:
        return False, []
    q_old = np.asarray(warm.goal, float)
    dm, _, ds = verifier.clearances(q_old)
    fc = footprint_clearance(ctx.costmap, robot_circles(ctx), q_old[None, :3])[0]
    log.debug("replan: old goal map %.3f, footprint %.3f, self %.3f m", dm, fc, ds)
    # the optimiser may still move a goal the map grazes; a lattice search to a goal pose
    # closer than the clearance would only exhaust its budget
    seedable = fc >= 0.0 and dm > -WARM_GOAL_DEPTH and ds > 0.0
    ok = fc >= ctx.circle_clearance and min(dm, ds) > 0.0
    return seedable, ([GoalConfiguration(q_old, warm.end_clearance)] if ok else [])


def _warm_seed(planner, warm, problem, ctx, verifier, limits, goal, clock):
    """The optimiser from ``warm.seed`` (:data:`WARM_ROUNDS` rounds): a Solution, or None
    when there is no seed, or the failure (an Outcome or failed Solution)."""
    from wbmp.planning.planner import _replace, _replace_trajopt

    with clock.stage("seed", "the old motion repaired around the change"):
        seed = warm.seed(ctx)
    if seed is None:
        return None
    args = (problem, ctx, verifier, limits, None, seed, goal, clock)
    warm_opts = _replace(planner.options.trajopt, max_rounds=WARM_ROUNDS)
    return _replace_trajopt(planner, warm_opts)._optimise(*args, end_clearance=warm.end_clearance)


def _warm_attempts(planner, warm, problem, ctx, verifier, limits, q_start, goal, clock):
    """(Solution, step) of :func:`plan_warm` after its early checks."""
    seedable, first = _old_goal(warm, ctx, verifier)
    warm_failed = False
    if seedable and warm.seed is not None:
        out = _warm_seed(planner, warm, problem, ctx, verifier, limits, goal, clock)
        if isinstance(out, Solution) and out.success:
            return out, "seed"
        if out is not None:
            log.debug("replan: the warm seed gave %s (%s)", out.status, out.message)
            warm_failed = True  # its final approach is the old goal's: a new goal first
    new = goal_candidates(ctx, q_start, goal, planner.options.goal)
    tried = []

    def cands():
        if warm_failed:
            c = next(new, None)
            if c is not None:
                tried.append("new_goal")
                yield c
        for c in first:
            tried.append("old_goal")
            yield c
        for c in new:
            tried.append("new_goal")
            yield c

    def attempt(cand, unfold):
        return planner._attempt(problem, ctx, verifier, limits, q_start, goal, clock, cand, unfold)

    sol = try_candidates(
        problem,
        cands(),
        clock,
        attempt,
        max_candidates=planner.options.max_candidates + len(first),
        variants=(planner.options.seed.unfold_fraction, 0.8),
        time_limit=problem.options.time_limit,
    )
    return sol, (tried[-1] if tried else "new_goal")
