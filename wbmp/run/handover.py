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

The new motion still starts at rest. The timing stage can take over at speed
(``time_parameterise(qd_start=...)``, a start velocity along the path's tangent), but
the optimiser does not yet hold the new path's start tangent to the moving state's
velocity, so a run does not blend into the new motion at speed.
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
#: a run taking over at speed (docs/take-over.md) also tries this shorter drive on and
#: margin (s) when the one above is refused: the new motion starts there, moving, and the
#: stop from there (which these rules keep clear) is only its fallback
TAKE_OVER_LEAD = (0.25, 0.25)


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


def _drive_on(check, traj, i: int, t_collide: float, limits, dt: float, lead, margin, now):
    """The handover ``lead`` s after sample ``i`` when its rules hold (see the module
    docstring; ``margin``: s between the stop's end and the first collision), else None.
    ``now``: ``[stop]`` from ``i`` once computed (a list, filled on first use)."""
    t_i = float(traj.t[i])
    j = sample_index(traj, t_i + lead)
    if j <= i or np.abs(traj.qd[j]).max() < 1e-9:
        return None
    if t_collide - float(traj.t[j]) - stop_time_bound(traj, j, limits) < margin:
        log.debug("handover: no drive on %.2f s (collision at %.2f s, too soon)", lead, t_collide)
        return None  # no room, whatever the stop (saves computing it)
    stop = brake_along(traj, j, limits, dt)
    t_stop = float(traj.t[j]) + dt * (len(stop["q"]) - 1)
    if t_collide - t_stop < margin:
        log.debug(
            "handover: no drive on %.2f s (its stop ends %.2f s before the collision)",
            lead,
            t_collide - t_stop,
        )
        return None
    path = np.vstack([traj.q[i : j + 1], stop["q"]])
    if check.clearances(path)[0].min() < DRIVE_ON_CLEARANCE:
        log.debug("handover: no drive on %.2f s (it or its stop is not clear)", lead)
        return None
    if not now:
        now.append(brake_along(traj, i, limits, dt))
    ends = check.clearances(np.vstack([now[0]["q"][-1], stop["q"][-1]]))[0]
    if ends[1] < ends[0]:  # it would stop somewhere tighter: less room to replan
        log.debug("handover: no drive on %.2f s (tighter rest %.3f < %.3f m)", lead, *ends[::-1])
        return None
    return Handover(j, float(traj.t[j]) - t_i, stop)


def handover(check, traj, i: int, t_collide: float, limits, dt: float, leads=None) -> Handover:
    """The sample where braking begins after a trigger at sample ``i`` (see the module
    docstring); ``t_collide`` is the old motion's first collision time, s.

    ``leads``: ``(drive on s, margin s)`` pairs tried in order (None: ``((DRIVE_ON,
    DRIVE_ON_MARGIN),)``; a run taking over at speed adds :data:`TAKE_OVER_LEAD`); the
    first whose rules hold is the handover, else it brakes at once.
    """
    now = []
    for lead, margin in leads or ((DRIVE_ON, DRIVE_ON_MARGIN),):
        hand = _drive_on(check, traj, i, t_collide, limits, dt, lead, margin, now)
        if hand is not None:
            return hand
    return Handover(i, 0.0, now[0] if now else None)
