"""Turn a timed, verified motion into a :class:`wbmp.solution.Solution` (docs/design.md §4)."""

from __future__ import annotations

import numpy as np

from wbmp.robot.diffdrive import base_commands, lateral_speed
from wbmp.solution import (
    BaseCommand,
    EndEffectorResult,
    JointPath,
    Metrics,
    Solution,
    Status,
    Trajectory,
)
from wbmp.transforms import rotation_angle


def motion_metrics(t, q, qd) -> dict:
    """Path lengths and the largest sideways base speed of a sampled motion.

    Parameters
    ----------
    t : ndarray (M,), s
    q, qd : ndarray (M, 9)

    Returns
    -------
    dict with ``base_path_length_m``, ``arm_path_length_rad`` (sum of per-sample
    Euclidean arm steps), ``max_lateral_speed_mps``, ``motion_time_s``.
    """
    dq = np.diff(q, axis=0)
    return {
        "motion_time_s": float(t[-1] - t[0]) if len(t) else 0.0,
        "base_path_length_m": float(np.hypot(dq[:, 0], dq[:, 1]).sum()),
        "arm_path_length_rad": float(np.linalg.norm(dq[:, 3:], axis=1).sum()),
        "max_lateral_speed_mps": float(np.abs(lateral_speed(q, qd)).max()) if len(q) else 0.0,
    }


def build_solution(problem, robot, timed, report, goal, timing) -> Solution:
    """Solution of a solved problem from the TOPP-RA result and the verification report."""
    cmd = base_commands(timed.q, timed.qd, robot.wheel_radius, robot.half_track)
    traj = Trajectory(timed.t, timed.q, timed.qd, timed.qdd, BaseCommand(**cmd))
    m = motion_metrics(timed.t, timed.q, timed.qd)
    extra = {
        "min_clearance_map_m": report.min_clearance_map,
        "min_clearance_self_m": report.min_clearance_self,
        "verified_samples": report.n_samples,
    }
    if report.min_clearance_truth is not None:
        extra["min_clearance_truth_m"] = report.min_clearance_truth
    metrics = Metrics(min_clearance_m=report.min_clearance, extra=extra, **m)
    T = robot.tool_pose(timed.q[-1])
    ee = EndEffectorResult()
    if goal.position is not None:
        ori = None if goal.rotation is None else rotation_angle(goal.rotation, T[:3, :3])
        ee = EndEffectorResult(
            list(map(float, goal.position)),
            list(map(float, T[:3, 3])),
            float(np.linalg.norm(T[:3, 3] - goal.position)),
            ori,
        )
    path = JointPath(np.asarray(timed.path_s, float), np.asarray(timed.path_q, float))
    return Solution(
        problem=problem.name,
        status=Status.SOLVED,
        path=path,
        trajectory=traj,
        end_effector=ee,
        metrics=metrics,
        timing_s=timing,
    )
