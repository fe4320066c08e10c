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
(:func:`wbmp.run.warmstart.seed_from_rest`: no goal search, no whole-route
search), then a lattice seed to the old final configuration, and only then new
goal configurations.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from wbmp.planning.warm import WarmStart
from wbmp.run.braking import brake_along
from wbmp.run.stitch import make_trajectory, sample_index
from wbmp.run.warmstart import seed_from_rest
from wbmp.solution import Solution

log = logging.getLogger("wbmp")


#: a replan keeps at least this clearance (m) near the target (see :func:`goal_clearance`)
MIN_GOAL_CLEARANCE = 0.02
#: the arm keeps at least this clearance (m) over the final approach to the old goal
MIN_END_CLEARANCE = 0.005
#: tool spheres: those within this distance (m) of the tool point
TOOL_RADIUS = 0.15


def _problem_from(problem, q):
    return problem.with_start(base=np.asarray(q[:3], float), arm=np.asarray(q[3:], float))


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
    from wbmp.planning.core.kin import planner_kinematics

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


def replan(planner, solution, world, t: float, q, qd, problem=None, stop=None) -> Solution:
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
    robot = planner._robot_for(problem)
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
    new = planner.plan_warm(sub, world, warm)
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
