"""Replanning from a moving state: stop along the path, then a new motion warm-started
from the rest of the old one.

What the robot does while a replan runs (documented choice): it keeps following the
old motion for up to half a second when that stays clear (:mod:`wbmp.run.handover`),
and brakes along the path it was following (:mod:`wbmp.run.braking`), as hard as the
acceleration limits allow; the new motion starts from the configuration where it
comes to rest. That state is known as soon as the handover is chosen, so planning
starts at once and overlaps the driving and braking time; ``latency_s`` in
``run.json`` is the measured wall clock from the frame that revealed the change (its
fusion and the motion check) to the new motion being ready. When planning takes
longer than driving on and braking, a real robot waits at rest for the difference;
the simulated clock does not add that wait, so that the same run gives the same
motion (the latency is reported, not replayed).

The new motion is warm-started from the rest of the old one
(:meth:`wbmp.planning.planner.Planner.plan_warm`): first the optimiser from the
rest of the old path with its blocked stretch replaced by a local base route
(:func:`wbmp.planning.seed.repair.seed_from_rest`: no goal search, no whole-route
search), then a lattice seed to the old final configuration, and only then new
goal configurations. That planning half (what a replan demands and reuses) is
:mod:`wbmp.planning.replan`; this module only stops, asks and stitches.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from wbmp.planning.replan import WarmStart, goal_clearance
from wbmp.planning.seed.repair import seed_from_rest
from wbmp.run.braking import brake_along
from wbmp.run.stitch import make_trajectory, sample_index
from wbmp.solution import Solution

log = logging.getLogger("wbmp")


def _problem_from(problem, q):
    return problem.with_start(base=np.asarray(q[:3], float), arm=np.asarray(q[3:], float))


def replan(
    planner, solution, world, t: float, q, qd, problem=None, stop=None, index=None, options=None
) -> Solution:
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
    stop : dict, optional
        :func:`wbmp.run.braking.brake_along` from the sample at ``t``, when known.
    index : wbmp.planning.index.WorldIndex, optional
        The index of ``world`` the caller keeps up to date (a run's).
    options : wbmp.planning.planner.PlannerOptions, optional
        For this replan only (:mod:`wbmp.run.recovery`'s wider searches).

    Returns
    -------
    Solution
        ``trajectory`` starts at time 0 at (q, qd): the stop along the old path, then
        the new motion. On failure the status says why and the trajectory is the stop
        alone (the robot ends at rest). ``metrics.extra`` holds ``brake_time_s``,
        ``replan_latency_s`` and ``warm_start`` (which step gave the motion, see
        :meth:`wbmp.planning.planner.Planner.plan_warm`).
    """
    problem = problem or solution.problem_spec
    robot = planner.robot_for(problem)
    limits = problem.options.limits.apply(robot.limits)
    dt = float(problem.options.sample_dt)
    traj = solution.trajectory
    i0 = sample_index(traj, t)
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    if np.abs(qd).max() > 1e-9:
        stop = stop if stop is not None else brake_along(traj, i0, limits, dt)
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
    c, end = goal_clearance(robot, world, problem, rest_q[-1])
    if c < problem.options.clearance:
        log.debug("replan: clearance %.3f m (the map near the target), %s", c, end)
        sub = sub.with_options(clearance=c)
    t0 = time.perf_counter()
    warm = WarmStart(goal=rest_q[-1], seed=seed_from_rest(rest_q), end_clearance=end)
    new = planner.plan_warm(sub, world, warm, index=index, options=options)
    latency = time.perf_counter() - t0
    extra = {
        "brake_time_s": float(brake.duration),
        "replan_latency_s": float(latency),
        "warm_start": new.metrics.extra.get("warm_start", ""),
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
