"""TOPP-RA as every planner of the bench uses it: still joints snapped, one denser retry.

Shared by wbmp's pipeline and the baselines (:mod:`wbmp.bench.baselines`), so that
all motions are timed the same way.
"""

from __future__ import annotations

import numpy as np

#: factor on the default gridpoint count of the retry
RETRY_GRID_FACTOR = 1.37


def snap_still_joints(Q, tol: float = 1e-5) -> np.ndarray:
    """Hold joints whose total travel is below ``tol`` (rad or m) exactly at their start value.

    Parameters
    ----------
    Q : array_like (K, 9)
        Knots.

    Returns
    -------
    ndarray (K, 9)
        A copy; an optimiser leaves ~1e-7 noise on joints that should not move, and
        TOPP-RA's seidel solver can fail on the resulting degenerate constraint rows.
    """
    Q = np.array(Q, float)
    still = np.ptp(Q, axis=0) < tol
    Q[:, still] = Q[0, still]
    return Q


def time_parameterise_robust(Q, limits, robot, sample_dt: float):
    """TOPP-RA timing of knots Q (K, 9) with still joints snapped; retried once on a
    denser grid (``RETRY_GRID_FACTOR`` × the default) when seidel's LPs fail at one
    gridpoint. Returns :class:`wbmp.planning.timing.topp.TimingResult`."""
    from wbmp.planning.timing.path import build_path
    from wbmp.planning.timing.topp import default_gridpoints, time_parameterise

    Q = snap_still_joints(Q)
    timed = time_parameterise(Q, limits, half_track=robot.half_track, sample_dt=sample_dt)
    if not timed.ok:
        n = int(RETRY_GRID_FACTOR * default_gridpoints(build_path(Q, robot.half_track)))
        timed = time_parameterise(
            Q, limits, half_track=robot.half_track, sample_dt=sample_dt, gridpoints=n
        )
    return timed
