"""Trajectory pieces: cut, shift and join sampled motions (uniform ``dt``)."""

from __future__ import annotations

import numpy as np

from wbmp.robot.diffdrive import base_commands
from wbmp.solution import BaseCommand, Trajectory


def make_trajectory(t0: float, dt: float, q, qd, qdd, robot) -> Trajectory:
    """Trajectory with samples ``t0 + k dt`` and base commands computed from (q, q̇)."""
    q, qd, qdd = (np.asarray(a, float).reshape(-1, 9) for a in (q, qd, qdd))
    t = t0 + dt * np.arange(len(q))
    cmd = base_commands(q, qd, robot.wheel_radius, robot.half_track)
    return Trajectory(t, q, qd, qdd, BaseCommand(**cmd))


def join(first: Trajectory, i_cut: int, second: Trajectory, robot) -> Trajectory:
    """``first`` up to (not including) sample ``i_cut``, then ``second`` (its own times ignored).

    ``second[0]`` must be the state at ``first.t[i_cut]``; the result is re-timed on
    ``first``'s uniform grid.
    """
    dt = float(first.t[1] - first.t[0]) if len(first.t) > 1 else float(second.t[1] - second.t[0])
    arrs = [np.vstack([getattr(first, k)[:i_cut], getattr(second, k)]) for k in ("q", "qd", "qdd")]
    return make_trajectory(float(first.t[0]), dt, *arrs, robot)


def hold(traj: Trajectory, robot) -> Trajectory:
    """A one-sample trajectory at rest at ``traj``'s last configuration."""
    q = traj.q[-1:]
    return make_trajectory(float(traj.t[-1]), 0.01, q, np.zeros_like(q), np.zeros_like(q), robot)


def sample_index(traj: Trajectory, t: float) -> int:
    """Index of the last sample at or before time ``t`` (clipped to the trajectory)."""
    return int(np.clip(np.searchsorted(traj.t, t + 1e-9, side="right") - 1, 0, len(traj.t) - 1))
