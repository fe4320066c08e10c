"""A look: stop, turn the base in place towards unseen space the motion will enter, replan.

When :meth:`wbmp.run.lookahead.Lookahead.look_target` finds space on the motion's
next seconds that no coming Kinect frame will show (it lies beside or behind the
camera's view along the path: a bend, a turn in place, a reach to the side), the
robot brakes along its path (:func:`wbmp.run.braking.brake_along`), turns in place to
face it (:func:`turn_in_place`), takes frames while it turns and once at rest, and
replans from there on the map those frames updated. A turn that would come closer
than the trigger clearance to the map, or enter unseen space itself, is not made.
"""

from __future__ import annotations

import math

import numpy as np

from wbmp.run.braking import brake_along
from wbmp.run.stitch import join, make_trajectory

#: share of the yaw-rate and yaw-acceleration limits a look's turn uses
TURN_SHARE = 0.8


def turn_in_place(q, heading: float, limits, dt: float, robot):
    """A turn in place (Trajectory from rest to rest) from ``q`` (9,) to ``heading`` (rad),
    the shorter way, with a trapezoidal yaw-rate profile within :data:`TURN_SHARE` of
    ``limits.base_yaw_rate`` (rad/s) and ``limits.base_yaw_accel`` (rad/s²)."""
    q = np.asarray(q, float)
    delta = math.remainder(float(heading) - float(q[2]), 2 * math.pi)
    w, a = TURN_SHARE * limits.base_yaw_rate, TURN_SHARE * limits.base_yaw_accel
    t_acc = min(w / a, math.sqrt(abs(delta) / a))
    t_flat = max(abs(delta) - a * t_acc**2, 0.0) / w
    total = 2 * t_acc + t_flat
    n = max(int(math.ceil(total / dt - 1e-9)), 1)
    stretch = total / (n * dt)  # the profile slowed to end on a sample: limits still hold
    tau = np.arange(n + 1) * dt * stretch  # profile time
    peak = a * t_acc
    rate = np.minimum.reduce([a * tau, np.full_like(tau, peak), a * np.maximum(total - tau, 0.0)])
    angle = np.where(
        tau < t_acc,
        0.5 * a * tau**2,
        np.where(
            tau < t_acc + t_flat,
            0.5 * a * t_acc**2 + peak * (tau - t_acc),
            abs(delta) - 0.5 * a * np.maximum(total - tau, 0.0) ** 2,
        ),
    )
    rate = rate * stretch
    sign = 1.0 if delta >= 0 else -1.0
    Q = np.repeat(q[None, :], len(tau), axis=0)
    Q[:, 2] = q[2] + sign * angle
    Qd = np.zeros_like(Q)
    Qd[:, 2] = sign * rate
    Qd[-1] = 0.0
    Qdd = np.gradient(Qd, dt, axis=0)
    Qdd[-1] = 0.0
    return make_trajectory(0.0, dt, Q, Qd, Qdd, robot)


def look_motion(traj, i: int, centroid, check, unseen, limits, dt: float, robot, clearance):
    """``traj`` up to sample ``i``, a stop along it, and a turn to face ``centroid`` (3,) m.

    Returns the stitched Trajectory ending at rest, or None when the turn would come
    closer than ``clearance`` (m) to the map (``check``) or enter space ``unseen``
    (a :class:`wbmp.run.unseen.UnseenSteps`) reports as never observed.
    """
    stop = brake_along(traj, i, limits, dt)
    stopped = make_trajectory(0.0, dt, stop["q"], stop["qd"], stop["qdd"], robot)
    q = stopped.q[-1]
    heading = math.atan2(float(centroid[1] - q[1]), float(centroid[0] - q[0]))
    turn = turn_in_place(q, heading, limits, dt, robot)
    per, _ = check.clearances(turn.q[::5])
    if float(per.min()) < clearance or unseen.would_enter(turn.q[::5]):
        return None
    out = join(traj, i, stopped, robot)
    return join(out, len(out.t) - 1, turn, robot)
