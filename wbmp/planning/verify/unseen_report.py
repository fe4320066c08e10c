"""After planning on a sensed map: how much of the motion's swept volume no sensor observed.

The measurement itself is :func:`wbmp.perception.unseen.unseen_swept`; this module decides
when it applies (a map from sensors) and records it in the solution.
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.perception.unseen import UnseenReport, unseen_swept

#: time between the trajectory samples whose swept voxels are measured, s
SAMPLE_SPACING_S = 0.04


def sensed_map(problem) -> bool:
    """True when the problem's map comes from sensors (simulated Kinect views of its
    primitives, depth frames, point clouds or a ROS bag), not from exact geometry."""
    w = problem.world
    if getattr(w, "map", None) is not None:
        return False
    kinect = getattr(w.sensing, "mode", "kinect") == "kinect" and bool(w.obstacles)
    recorded = bool(w.depth_frames) or bool(w.point_clouds) or getattr(w, "rosbag", None)
    return bool(kinect or recorded)


def add_unseen_report(solution, world, robot, problem) -> UnseenReport | None:
    """For a solved motion in a sensed map: record the unseen swept volume in
    ``solution.metrics.extra`` and, when some is swept, one line in ``solution.warnings``
    (its time in ``timing_s.extra["unseen_report"]``, outside the total)."""
    if not solution.success or not sensed_map(problem) or len(solution.trajectory.t) == 0:
        return None
    t0 = time.perf_counter()
    tr = solution.trajectory
    # samples 0.04 s apart: at the base's 1 m/s the body moves < one 5 cm voxel between them,
    # and each body voxelisation is dilated by half a voxel
    dt = float(np.median(np.diff(tr.t))) if len(tr.t) > 1 else 0.01
    rep = unseen_swept(world.grid, robot, tr.t, tr.q, stride=max(1, round(SAMPLE_SPACING_S / dt)))
    solution.metrics.extra.update(rep.metrics())
    solution.timing_s.extra["unseen_report"] = time.perf_counter() - t0
    if rep.warning:
        solution.warnings.append(rep.warning)
    return rep
