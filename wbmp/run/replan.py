"""Replanning from a moving state: take over at speed, or stop along the path, then a new
motion warm-started from the rest of the old one.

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

Taking over at speed (``take_over``, docs/take-over.md): from a moving state, the new
motion is first planned from that state itself, the warm seed only, its first segments
held along the state's velocity
(:mod:`wbmp.planning.optimise.start_tangent`) and its timing starting at it
(``time_parameterise(qd_start=...)``): no stop at the handover, position and velocity
continuous there. When that fails (no warm seed, the optimiser, the timing or the
verification), the replan stops and plans from rest as above, so a run with it does
no worse. ``metrics.extra["take_over"]`` says which: ``"at_speed"`` or ``"stopped"``
(``""``: not asked, or at rest); ``take_over_failed`` why the at-speed plan failed.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from wbmp.planning.replan import WarmStart, goal_clearance
from wbmp.planning.seed.repair import seed_from_rest
from wbmp.run.braking import brake_along
from wbmp.run.stitch import make_trajectory, sample_index
from wbmp.schemas.checks import arm_joint_limits
from wbmp.solution import Solution

log = logging.getLogger("wbmp")


#: a measured arm joint may lie past its limit by the round-off of the timed path's
#: interpolation (1.7e-8 rad in a Kinect-room run); a replan starts from it clamped to the
#: limit when within this (rad), a larger excess is still an error of the start problem
START_LIMIT_TOL = 1e-6


def start_problem(problem, q):
    """``problem`` starting at the robot's state ``q`` (9,): base pose and arm, each arm
    joint past its limit by at most :data:`START_LIMIT_TOL` rad clamped to it."""
    arm = np.asarray(q[3:], float)
    lo, hi = arm_joint_limits(problem.robot_path)
    near = (arm >= lo - START_LIMIT_TOL) & (arm <= hi + START_LIMIT_TOL)
    arm = np.where(near, np.clip(arm, lo, hi), arm)
    return problem.with_start(base=np.asarray(q[:3], float), arm=arm)


def _warm(robot, world, problem, sub, rest_q):
    """The WarmStart from the old path's rest ``rest_q`` (M, 9) and the start problem
    ``sub`` (its clearance lowered to what the map leaves near the target)."""
    c, end = goal_clearance(robot, world, problem, rest_q[-1])
    if c < problem.options.clearance:
        log.debug("replan: clearance %.3f m (the map near the target), %s", c, end)
        sub = sub.with_options(clearance=c)
    return sub, WarmStart(goal=rest_q[-1], seed=seed_from_rest(rest_q), end_clearance=end)


def at_speed(planner, problem, world, traj, i0: int, qd, index=None, options=None) -> Solution:
    """The new motion from the moving sample ``i0`` of ``traj`` (velocity ``qd`` (9,)):
    :meth:`wbmp.planning.planner.Planner.plan_warm` with ``qd_start``, the warm seed from
    the rest of the old path. Its trajectory starts at time 0 at (``traj.q[i0]``, ``qd``)."""
    robot = planner.robot_for(problem)
    q = traj.q[i0]
    ahead = traj.q[i0 + 1 :]
    rest_q = np.vstack([q, ahead]) if len(ahead) else np.vstack([q, q])
    sub, warm = _warm(robot, world, problem, start_problem(problem, q), rest_q)
    new = planner.plan_warm(sub, world, warm, index=index, options=options, qd_start=qd)
    if new.success:
        dt = float(problem.options.sample_dt)
        tr = new.trajectory
        new.trajectory = make_trajectory(0.0, dt, tr.q, tr.qd, tr.qdd, robot)
    return new


def replan(
    planner,
    solution,
    world,
    t: float,
    q,
    qd,
    problem=None,
    stop=None,
    index=None,
    options=None,
    take_over: bool = False,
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
    take_over : bool
        From a moving state, first try the new motion from that state at speed
        (:func:`at_speed`); the stop and a plan from rest when it fails.

    Returns
    -------
    Solution
        ``trajectory`` starts at time 0 at (q, qd): the stop along the old path, then
        the new motion. On failure the status says why and the trajectory is the stop
        alone (the robot ends at rest). ``metrics.extra`` holds ``brake_time_s``,
        ``replan_latency_s``, ``warm_start`` (which step gave the motion, see
        :meth:`wbmp.planning.planner.Planner.plan_warm`) and ``take_over`` (see the
        module docstring); at speed, the trajectory is the new motion alone.
    """
    problem = problem or solution.problem_spec
    robot = planner.robot_for(problem)
    limits = problem.options.limits.apply(robot.limits)
    dt = float(problem.options.sample_dt)
    traj = solution.trajectory
    i0 = sample_index(traj, t)
    q, qd = np.asarray(q, float), np.asarray(qd, float)
    moving = np.abs(qd).max() > 1e-9
    t0 = time.perf_counter()
    took = {}
    if take_over and moving and planner.options.trajopt.backend == "ipopt":
        new = at_speed(planner, problem, world, traj, i0, qd, index=index, options=options)
        if new.success:
            new.metrics.extra.update(
                brake_time_s=0.0,
                replan_latency_s=float(time.perf_counter() - t0),
                warm_start=new.metrics.extra.get("warm_start", ""),
                take_over="at_speed",
            )
            return new
        log.debug("replan: no take-over at speed (%s); stopping", new.message)
        took = {"take_over": "stopped", "take_over_failed": new.message}
    if moving:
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
    sub, warm = _warm(robot, world, problem, start_problem(problem, q_stop), rest_q)
    new = planner.plan_warm(sub, world, warm, index=index, options=options)
    latency = time.perf_counter() - t0
    extra = {
        "brake_time_s": float(brake.duration),
        "replan_latency_s": float(latency),
        "warm_start": new.metrics.extra.get("warm_start", ""),
        **{k: new.metrics.extra.get(k, 0) for k in ("lattice_expansions", "ipopt_iterations")},
        **took,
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
