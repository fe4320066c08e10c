"""Replanning from a moving state: stop along the path, then a new motion warm-started
from the rest of the old one.

What the robot does while a replan runs (documented choice): it brakes along the
path it was following (:mod:`wbmp.run.braking`), as hard as the acceleration
limits allow, and the new motion starts from the configuration where it comes to
rest. That state is known as soon as braking begins, so planning starts at once
and overlaps the braking time; ``latency_s`` in ``run.json`` is the measured wall
clock from the frame that revealed the change (its fusion and the motion check) to
the new motion being ready. When planning takes longer than braking, a real robot
waits at rest for the difference; the simulated clock does not add that wait, so
that the same run gives the same motion (the latency is reported, not replayed).

The new motion is warm-started from the rest of the old one
(:func:`warm_start_plan`): the old final configuration is the first goal
candidate (no goal search) with a new lattice seed, and only then new goal
configurations are searched.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from wbmp.run.braking import brake_along
from wbmp.run.stitch import make_trajectory, sample_index
from wbmp.solution import Solution

log = logging.getLogger("wbmp")


def _problem_from(problem, q):
    return problem.with_start(base=np.asarray(q[:3], float), arm=np.asarray(q[3:], float))


def _resample(Q, N: int) -> np.ndarray:
    """N rows evenly spaced in arc length (joint-space) along Q (K, 9)."""
    seg = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 1e-9:
        return np.repeat(Q[:1], N, axis=0)
    u = np.linspace(0.0, s[-1], N)
    return np.column_stack([np.interp(u, s, Q[:, j]) for j in range(9)])


@dataclass(frozen=True)
class _OldGoal:
    """The old motion's final configuration offered as the first goal candidate."""

    q: np.ndarray


def warm_start_plan(planner, problem, world, rest_q):
    """Plan from ``rest_q[0]`` (at rest) warm-started from the rest of the old motion.

    1. The planner's early checks (a closed door: ``unreachable_goal`` at once).
    2. The planner's candidate loop (lattice seed, optimisation, timing,
       verification) with the old final configuration ``rest_q[-1]`` as the first
       goal candidate when the new map leaves it free (no goal search), then new
       candidates.

    The old path itself is not used as the optimiser's seed: it runs through the
    obstacle that triggered the replan, and IPOPT spent 1.6 s to declare it
    infeasible on ``problems/dynamic/box_dropped.yaml`` (a lattice seed to the old
    goal: 0.7 s to a solution).

    Returns
    -------
    (Solution, str)
        The result and which goal produced it (``"old_goal"``, ``"new_goal"`` or
        ``"early"``).
    """
    from wbmp.planning.attempts import StageClock, goal_candidates, try_candidates
    from wbmp.planning.planner import goal_spec, world_index

    robot = planner._robot_for(problem)
    opts = problem.options
    clock = StageClock(None)
    with clock.stage("map"):
        ctx, verifier = world_index(world, robot, opts.clearance)
    seed = _resample(np.asarray(rest_q, float), int(opts.knots or 40))
    goal = goal_spec(problem)
    early = planner._early_status(ctx, verifier, seed[0], goal)
    if early is not None:  # decided without optimising (e.g. the door closed)
        return planner._fail(problem, early[0], early[1], clock), "early"
    limits = opts.limits.apply(robot.limits)
    q_goal = np.asarray(rest_q[-1], float)
    first = []
    dm, _, ds = verifier.clearances(q_goal)
    if dm > 0.0 and ds > 0.0:
        first = [_OldGoal(q_goal)]
    log.debug("replan: old goal clearance %.3f m (map), %.3f m (self)", dm, ds)
    new = goal_candidates(ctx, seed[0], goal, planner.options.goal)
    used = []

    def cands():
        for c in first:
            used.append("old_goal")
            yield c
        for c in new:
            used.append("new_goal")
            yield c

    def attempt(cand, unfold):
        return planner._attempt(problem, ctx, verifier, limits, seed[0], goal, clock, cand, unfold)

    sol = try_candidates(
        problem,
        cands(),
        clock,
        attempt,
        max_candidates=planner.options.max_candidates + len(first),
        variants=(planner.options.seed.unfold_fraction, 0.8),
        time_limit=opts.time_limit,
    )
    return sol, (used[-1] if used else "new_goal")


def replan(planner, solution, world, t: float, q, qd, problem=None) -> Solution:
    """A Solution that starts at state (``q``, ``qd``) at time ``t`` of ``solution``.

    Parameters
    ----------
    planner : wbmp.planning.Planner
    solution : Solution
        The motion being executed (its ``trajectory`` passes through (q, qd) at ``t``;
        its ``problem_spec`` is used when ``problem`` is None).
    world : World
        The current map (updated by the robot's frames).
    t : float
        Time in s along ``solution.trajectory``.
    q, qd : array (9,)
        Current commanded state (the sample at ``t``).

    Returns
    -------
    Solution
        ``trajectory`` starts at time 0 at (q, qd): the stop along the old path, then
        the new motion. On failure the status says why and the trajectory is the stop
        alone (the robot ends at rest). ``metrics.extra`` holds ``brake_time_s``,
        ``replan_latency_s`` and ``warm_start`` (which one, see :func:`warm_start_plan`).
    """
    problem = problem or solution.problem_spec
    robot = planner._robot_for(problem)
    limits = problem.options.limits.apply(robot.limits)
    dt = float(problem.options.sample_dt)
    traj = solution.trajectory
    i0 = sample_index(traj, t)
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    if np.abs(qd).max() > 1e-9:
        stop = brake_along(traj, i0, limits, dt)
        brake = make_trajectory(0.0, dt, stop["q"], stop["qd"], stop["qdd"], robot)
        j_stop = i0 + 1
    else:
        brake = make_trajectory(0.0, dt, q[None], np.zeros((1, 9)), np.zeros((1, 9)), robot)
        j_stop = i0
    q_stop = brake.q[-1]
    # the old path from the stop point on (nearest old sample ahead of i0)
    ahead = traj.q[j_stop:]
    k = int(np.argmin(np.linalg.norm(ahead - q_stop, axis=1))) if len(ahead) else 0
    rest_q = (
        np.vstack([q_stop, ahead[k + 1 :]]) if len(ahead) > k + 1 else np.vstack([q_stop, q_stop])
    )
    sub = _problem_from(problem, q_stop)
    t0 = time.perf_counter()
    new, warm = warm_start_plan(planner, sub, world, rest_q)
    latency = time.perf_counter() - t0
    extra = {
        "brake_time_s": float(brake.duration),
        "replan_latency_s": float(latency),
        "warm_start": warm,
    }
    if not new.success:
        out = Solution.failure(problem.name, new.status, new.message, timing=new.timing_s)
        out.trajectory = brake
        out.metrics.extra.update(extra)
        return out
    arrs = [
        np.vstack([getattr(brake, a), getattr(new.trajectory, a)[1:]]) for a in ("q", "qd", "qdd")
    ]
    new.trajectory = make_trajectory(0.0, dt, *arrs, robot)
    new.metrics.extra.update(extra)
    return new
