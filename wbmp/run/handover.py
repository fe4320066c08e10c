"""Where a replan takes over: keep driving on the old motion while it is clear, then stop.

When a frame shows that the rest of the motion collides, the robot need not brake at
once. If the old motion stays clear of the map for a while, it keeps following it for
up to :data:`DRIVE_ON` s while the replan runs (planning overlaps driving instead of
waiting), and brakes along its path from there (:mod:`wbmp.run.braking`); the new
motion starts where that stop ends. This is chosen only when the driven stretch and
the stop keep at least :data:`DRIVE_ON_CLEARANCE` from the map, the first
collision of the old motion is at least :data:`DRIVE_ON_MARGIN` s after the stop
ends, and the robot comes to rest where the map leaves it at least as much room as
where braking at once would (a tighter spot made a replan of dyn_1_001 find no way
out). Otherwise it brakes at once (the handover is the trigger).

By default the new motion starts at rest. A run that takes over at speed
(``run(..., take_over=True)``, docs/take-over.md) starts it from the moving state at a
drive-on handover instead (:func:`wbmp.run.replan.at_speed`), the stop being only its
fallback. A handover that brakes at once never takes over at speed (the new motion
could not be ready at the state the robot is in when the change is seen).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from wbmp.run.braking import brake_along
from wbmp.run.stitch import sample_index

log = logging.getLogger("wbmp")

#: longest drive on the old motion after a trigger, s (about a replan's latency)
DRIVE_ON = 0.5
#: the driven stretch and the stop after it keep at least this clearance (m) in the map
DRIVE_ON_CLEARANCE = 0.0
#: the old motion's first collision is at least this long after the stop ends, s (braking
#: at once on the bundled box_dropped problem leaves 0.12 s)
DRIVE_ON_MARGIN = 0.5


@dataclass(frozen=True)
class Handover:
    """Where the new motion takes over.

    Attributes
    ----------
    index : int
        Sample of the old motion where braking begins.
    drive_on_s : float
        Time driven on the old motion after the trigger, s (0: braking at once).
    stop : dict or None
        The stop from ``index`` (:func:`wbmp.run.braking.brake_along`) when computed.
    """

    index: int
    drive_on_s: float
    stop: dict | None = None


def first_collision(t, per, base, threshold: float) -> tuple[float, str]:
    """Time (s) of the first of the checked samples (times ``t`` (K,), clearances ``per``
    (K,) m, base closest ``base`` (K,) bool: :meth:`wbmp.run.motion_check.MotionCheck.clearances`)
    closer than ``threshold`` to the map, and what is closest there (``"base"`` or
    ``"arm"``); ``(inf, "")`` when none is."""
    bad = np.flatnonzero(np.asarray(per) < threshold)
    if bad.size == 0:
        return np.inf, ""
    j = int(bad[0])
    return float(t[j]), ("base" if base[j] else "arm")


def stop_time_bound(traj, j: int, limits) -> float:
    """A lower bound (s) of the time a stop from sample ``j`` takes: the slowest of the
    forward speed, yaw rate and arm joint speeds to reach zero at its acceleration limit."""
    cmd = traj.base_cmd
    speeds = np.r_[abs(cmd.v[j]), abs(cmd.omega[j]), np.abs(traj.qd[j, 3:])]
    amax = np.r_[limits.base_accel, limits.base_yaw_accel, np.asarray(limits.arm_accel, float)]
    return float((speeds / amax).max())


def handover(check, traj, i: int, t_collide: float, limits, dt: float) -> Handover:
    """The sample where braking begins after a trigger at sample ``i`` (see the module
    docstring); ``t_collide`` is the old motion's first collision time, s."""
    t_i = float(traj.t[i])
    j = sample_index(traj, t_i + DRIVE_ON)
    if j <= i or np.abs(traj.qd[j]).max() < 1e-9:
        return Handover(i, 0.0)
    if t_collide - float(traj.t[j]) - stop_time_bound(traj, j, limits) < DRIVE_ON_MARGIN:
        log.debug("handover: brake at once (collision at %.2f s, too soon)", t_collide)
        return Handover(i, 0.0)  # no room, whatever the stop (saves computing it)
    stop = brake_along(traj, j, limits, dt)
    t_stop = float(traj.t[j]) + dt * (len(stop["q"]) - 1)
    if t_collide - t_stop < DRIVE_ON_MARGIN:
        log.debug(
            "handover: brake at once (the stop ends %.2f s before the collision)",
            t_collide - t_stop,
        )
        return Handover(i, 0.0)
    path = np.vstack([traj.q[i : j + 1], stop["q"]])
    if check.clearances(path)[0].min() < DRIVE_ON_CLEARANCE:
        log.debug("handover: brake at once (the drive on or its stop is not clear)")
        return Handover(i, 0.0)
    now = brake_along(traj, i, limits, dt)
    ends = check.clearances(np.vstack([now["q"][-1], stop["q"][-1]]))[0]
    if ends[1] < ends[0]:
        log.debug("handover: brake at once (tighter rest %.3f < %.3f m)", ends[1], ends[0])
        return Handover(i, 0.0, now)  # it would stop somewhere tighter: less room to replan
    return Handover(j, float(traj.t[j]) - t_i, stop)
