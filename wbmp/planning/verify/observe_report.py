"""After planning with ``world.unknown: observe``: how much of the arm's final approach
the robot will have observed before it starts (docs/observe.md).

The final approach starts at the first trajectory sample whose arm has left the
posture it drove in by more than :data:`ARM_MOVED` rad. Its *unseen* volume is the
voxels the arm's spheres sweep from there to the end that no sensor of the map has
observed, at most the camera's height (above it: ``approach_blind_m3``, space the
mast's Kinect observes only in front of a surface, see :mod:`wbmp.run.lookahead`).
Of that volume, the part the Kinect observes from the motion's poses before the
approach (the drive and the view, every :data:`POSE_SPACING_S` s, with the map's
known-occupied voxels occluding: :func:`wbmp.perception.visibility.observed_from`)
is ``approach_observed_m3`` (``approach_observed_fraction``): a lower bound, since only
the surfaces the map knows return there; ``approach_observable_fraction`` also counts a
return from unseen space within :data:`~wbmp.perception.visibility.UNSEEN_BACKGROUND`
behind (the estimate the view was chosen on). A frame from the robot observes the first,
and the second when the space behind holds a surface; the run checks what it saw.
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.perception.unseen import arm_spheres, arm_voxels
from wbmp.perception.visibility import observed_from
from wbmp.planning.seed.observe import COVER_MIN, camera_height, unseen

#: arm travel (rad, largest joint) from the driving posture that starts the final approach
ARM_MOVED = 0.01
#: time between the swept samples of the final approach, and between camera poses, s
SWEEP_SPACING_S = 0.04
POSE_SPACING_S = 0.2


def approach_start(Q, tol: float = ARM_MOVED) -> int:
    """Index of the sample of ``Q`` (M, 9) after the last one whose arm is within ``tol``
    rad (largest joint) of its start posture (M - 1 when the arm ends there)."""
    Q = np.asarray(Q, float)
    still = np.flatnonzero(np.abs(Q[:, 3:] - Q[0, 3:]).max(axis=1) <= tol)
    return min(int(still[-1]) + 1, len(Q) - 1)


def add_observe_report(solution, grid, robot, view) -> dict:
    """Record in ``solution.metrics.extra`` how much of the final approach's unseen
    volume the poses before it observe, and the view ``view`` (a
    :class:`wbmp.planning.seed.observe.ViewPlan`); a warning line when no view could
    be added while the final approach sweeps unseen space, or when the poses before
    it observe less than :data:`~wbmp.planning.seed.observe.COVER_MIN` of it. Returns
    the entries (time in ``timing_s.extra["observe_report"]``, outside the total)."""
    t0 = time.perf_counter()
    tr = solution.trajectory
    t, Q = np.asarray(tr.t, float), np.asarray(tr.q, float)
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.01
    k = approach_start(Q)
    mask = arm_spheres(robot)
    stride = max(1, round(SWEEP_SPACING_S / dt))
    rows = list(range(k, len(Q), stride)) + [len(Q) - 1]
    flat = np.unique(np.concatenate([arm_voxels(grid, robot, Q[r], mask) for r in rows]))
    flat = flat[unseen(grid, flat)]
    low = grid.flat_centres(flat)[:, 2] <= camera_height(robot, Q[0])
    region, blind = flat[low], flat[~low]
    poses = [robot.camera_pose(Q[r]) for r in range(0, k + 1, max(1, round(POSE_SPACING_S / dt)))]
    poses.append(robot.camera_pose(Q[k]))
    vox = grid.resolution**3
    c = grid.flat_centres(region)
    seen = observed_from(grid, robot.kinect, poses, c)
    maybe = observed_from(grid, robot.kinect, poses, c, unknown_returns=True)
    out = {
        "approach_start_t_s": float(t[k]),
        "approach_unseen_m3": float(len(region) * vox),
        "approach_blind_m3": float(len(blind) * vox),
        "approach_observed_m3": float(seen.sum() * vox),
        "approach_observed_fraction": float(seen.mean()) if len(region) else 1.0,
        "approach_observable_fraction": float(maybe.mean()) if len(region) else 1.0,
        "observed_view_added": bool(view.added),
        "observed_view_region_fraction": float(view.covered),
    }
    out.update(_view_entries(t, Q, k, view))
    solution.metrics.extra.update(out)
    solution.timing_s.extra["observe_report"] = time.perf_counter() - t0
    frac, upper = out["approach_observed_fraction"], out["approach_observable_fraction"]
    if not view.added and view.reason and len(region):
        solution.warnings.append(
            f"unseen space in the final approach (observe): no view of the target region "
            f"could be added ({view.reason}); the arm sweeps "
            f"{out['approach_unseen_m3']:.3f} m³ unseen, {frac:.0%} of it observed before"
        )
    elif upper < COVER_MIN:
        solution.warnings.append(
            f"unseen space in the final approach (observe): the poses before it observe "
            f"{frac:.0%} of the {out['approach_unseen_m3']:.3f} m³ unseen the arm sweeps "
            f"({upper:.0%} if unseen space just behind holds a surface)"
        )
    return out


def _view_entries(t, Q, k, view) -> dict:
    """``observed_view_{t_s,x_m,y_m,theta_rad,turn_rad}``: the sample before the final
    approach nearest the view pose (None when no view was added)."""
    if not view.added:
        names = ("t_s", "x_m", "y_m", "theta_rad", "turn_rad")
        return {f"observed_view_{n}": None for n in names}
    qv = np.asarray(view.q_view, float)
    d = np.hypot(Q[: k + 1, 0] - qv[0], Q[: k + 1, 1] - qv[1])
    d = d + np.abs(np.angle(np.exp(1j * (Q[: k + 1, 2] - qv[2]))))
    j = int(np.argmin(d))
    return {
        "observed_view_t_s": float(t[j]),
        "observed_view_x_m": float(Q[j, 0]),
        "observed_view_y_m": float(Q[j, 1]),
        "observed_view_theta_rad": float(Q[j, 2]),
        "observed_view_turn_rad": float(view.turn_rad),
    }
