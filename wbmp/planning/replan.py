"""The planning half of a replan: what it reuses from the old motion and what it demands.

A run (:mod:`wbmp.run.replan`) stops along the old path and asks
:meth:`wbmp.planning.planner.Planner.plan_warm` for a new motion from the rest state
with a :class:`WarmStart`: the old goal configuration, a seed from the rest of the old
motion repaired around the change (:func:`wbmp.planning.seed.repair.seed_from_rest`)
and the clearances of :func:`goal_clearance`. The order of its tries lives with plan's
in :func:`wbmp.planning.pipeline.plan_warm_attempt`: the optimiser from the warm seed,
a new goal (when that failed), a lattice seed to the old goal, and further new goals;
its optimiser gives up on stalled linearisations and keeps its rounds short
(:data:`REPLAN_STALL_RATIO`, :data:`REPLAN_MAX_ITER`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from wbmp.perception.costmap import footprint_clearance
from wbmp.planning.core.kin import planner_kinematics

log = logging.getLogger("wbmp")

#: SCP rounds of a replan's warm seed (a count, not a time, so that the same run gives the
#: same motion on any machine): the warm seeds that gave a motion in ``wbmp bench
#: --dynamic`` took one to three (19 replans); new goals and the old goal follow
WARM_ROUNDS = 3
#: IPOPT iterations of the request the warm seed may spend, its retry on more knots
#: included, so that a repair that fails leaves the new goals and the old goal's lattice
#: seed their share. Tuned on ``wbmp bench --dynamic problems/bench_dynamic`` and the dev
#: Kinect rooms (seed 1) with ``--look``: the warm seeds that gave a motion took 13-37
#: (18 replans); the ones that failed took 101-202 and left the new goal none
#: (dyn_1_011, dyn_1_017, kinect_free_s1_009)
WARM_SEED_ITERATIONS = 80
#: a replan's optimiser gives up on a stalled linearisation (``TrajoptOptions.stall_ratio``)
REPLAN_STALL_RATIO = 0.9
#: IPOPT iterations per round of a replan (its successful rounds took 11-56 in
#: ``wbmp bench --dynamic``; a round that needs 200 is far from a motion)
REPLAN_MAX_ITER = 80
#: lattice pops of all the searches of one replan together (the warm seed's repair, then
#: every goal candidate's route; :class:`wbmp.planning.core.budget.CountBudget`), about
#: 0.3-0.5 s of CPU. Tuned on ``wbmp bench --dynamic problems/bench_dynamic`` and
#: problems/dynamic: the replans that gave a motion took at most 1266 pops; the one that
#: found no route (dyn_1_001, a passage closed at a turn) took 25 000 and 3 s unbounded
REPLAN_EXPANSIONS = 4000
#: IPOPT iterations of all the optimisations of one replan together (warm seed, goal
#: candidates, seed variants, refinements), about 1 s of CPU at 40 knots. Tuned on ``wbmp
#: bench --dynamic problems/bench_dynamic`` and problems/dynamic: the replans that gave a
#: motion took at most 115 (dyn_1_002: one solve; dyn_1_009: a failed solve of 99, then 14)
REPLAN_ITERATIONS = 200
#: the warm seed is tried when the old goal configuration is at most this deep in the map, m
WARM_GOAL_DEPTH = 0.02
#: a replan keeps at least this clearance (m) near the target (see :func:`goal_clearance`)
MIN_GOAL_CLEARANCE = 0.02
#: the arm keeps at least this clearance (m) over the final approach to the old goal
MIN_END_CLEARANCE = 0.005
#: tool spheres: those within this distance (m) of the tool point
TOOL_RADIUS = 0.15


@dataclass(frozen=True)
class WarmStart:
    """What a replan reuses from the motion it replaces (``Planner.plan_warm``).

    Attributes
    ----------
    goal : ndarray (9,) or None
        The old motion's final configuration, tried before any goal search.
    seed : callable(PlanningContext, CountBudget) -> ndarray (N, 9) or None, optional
        The optimiser's seed from the start towards ``goal`` (e.g. the rest of the old
        motion repaired around the change, :func:`wbmp.planning.seed.repair.seed_from_rest`;
        its lattice searches take from the request's budget, the second argument);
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


def old_goal(warm, ctx, verifier):
    """``(seedable, first)``: whether the warm seed is tried (the old goal at most
    :data:`WARM_GOAL_DEPTH` deep, its footprint clear) and the old goal as the first goal
    candidate (``[]`` unless it keeps the clearance)."""
    if warm.goal is None:
        return False, []
    q_old = np.asarray(warm.goal, float)
    dm, _, ds = verifier.clearances(q_old)
    fc = footprint_clearance(
        ctx.costmap, np.asarray(ctx.robot.footprint_circles, float), q_old[None, :3]
    )[0]
    log.debug("replan: old goal map %.3f, footprint %.3f, self %.3f m", dm, fc, ds)
    # the optimiser may still move a goal the map grazes; a lattice search to a goal pose
    # closer than the clearance would only exhaust its budget
    seedable = fc >= 0.0 and dm > -WARM_GOAL_DEPTH and ds > 0.0
    ok = fc >= ctx.circle_clearance and min(dm, ds) > 0.0
    return seedable, ([GoalConfiguration(q_old, warm.end_clearance)] if ok else [])


def goal_clearance(robot, world, problem, q_goal) -> tuple[float, float | None]:
    """The clearances (m) a replan demands: (whole motion, final approach or None).

    The whole motion keeps the problem's clearance, or what the map leaves at the tool
    spheres of the old goal configuration ``q_goal`` (less 5 mm) when that is less, at
    least :data:`MIN_GOAL_CLEARANCE`; the arm's final approach to the old goal keeps
    what the map leaves there less 5 mm, at least :data:`MIN_END_CLEARANCE` (None when
    that is the whole motion's).

    The target is often a point just above a surface. The robot's frames add Kinect
    noise to that surface (one hit makes a voxel occupied during a run; far from the
    camera the noise is centimetres), so a target planned with 5 cm of clearance may
    keep only millimetres in the updated map, and every motion to it would be
    infeasible. The motion that is being replaced is itself only replanned when it
    comes within ``TRIGGER_CLEARANCE`` of the map; the replan keeps to the old goal
    with what it still has, like an allowed touch at the goal in MoveIt, and later
    frames from closer (less noise) check it again.
    """
    c = float(problem.options.clearance)
    kin = planner_kinematics(robot)
    q_goal = np.asarray(q_goal, float)
    C = kin.sphere_centres_batch(q_goal[None])[0]
    tool = np.asarray(kin.tool_pose(q_goal))[:3, 3]
    near = np.linalg.norm(C - tool, axis=1) < TOOL_RADIUS
    if not near.any():
        return c, None
    d = float((world.sdf.query(C[near]) - np.asarray(robot.sphere_radii, float)[near]).min())
    if d >= c:
        return c, None
    whole = max(MIN_GOAL_CLEARANCE, min(c, d - 0.005))
    end = max(MIN_END_CLEARANCE, d - 0.005)
    return whole, (end if end < whole else None)
