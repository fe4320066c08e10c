"""TOPP-RA as every planner of the bench uses it: still joints snapped, the NumPy
reachability backend first, toppra (with one denser retry) where it finds nothing.

Shared by wbmp's pipeline and the baselines (:mod:`wbmp.bench.baselines`), so that
all motions are timed the same way.
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.timing.path import build_path, unwrap_and_dedup
from wbmp.planning.timing.topp import default_gridpoints, time_parameterise

#: factor on the default gridpoint count of the retry
RETRY_GRID_FACTOR = 1.37
#: samples per knot segment of the geometric path (``build_path``'s default ``n_sub``)
N_SUB = 8
#: the default grid's cap (:func:`wbmp.planning.timing.topp.default_gridpoints`)
MAX_DEFAULT_GRID = 1000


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


def time_parameterise_robust(
    Q, limits, robot, sample_dt: float, backend: str = "reach", qd_start=None
):
    """TOPP-RA timing of knots Q (K, 9) with still joints snapped.

    ``backend`` ``"reach"`` (default): the NumPy reachability solver, every spline piece of
    the geometric path split in two stages; where it finds nothing, the toppra procedure
    below runs.

    ``"toppra"``: every breakpoint of the geometric path a gridpoint, and one retry on a
    denser grid (``RETRY_GRID_FACTOR`` × the default) when seidel's LPs fail at one gridpoint.

    The default grid (:func:`wbmp.planning.timing.topp.default_gridpoints`) is capped at
    1000 points; a path with more breakpoints than that (a long path of many knots, e.g.
    a sampled Reeds–Shepp curve) would get a uniform grid that misses the acceleration
    peaks at its breakpoints (q″ of the C¹ path jumps there), so its grid keeps them all.

    ``qd_start`` (9,) or None: a start velocity (a motion taking over at speed,
    :func:`~wbmp.planning.timing.topp.time_parameterise`): the reach backend only, no
    toppra retry (toppra starts at rest).

    Returns
    -------
    wbmp.planning.timing.topp.TimingResult
    """
    Q = snap_still_joints(Q)
    if qd_start is not None and np.abs(np.asarray(qd_start, float)).max() > 0.0:
        return time_parameterise(
            Q, limits, half_track=robot.half_track, sample_dt=sample_dt, qd_start=qd_start
        )
    if backend == "reach":
        timed = time_parameterise(
            Q, limits, half_track=robot.half_track, sample_dt=sample_dt, backend="reach"
        )
        if timed.ok:
            return timed
    n_brk = N_SUB * (len(unwrap_and_dedup(Q)[0]) - 1) + 1
    grid = 2 * n_brk if 2 * n_brk > MAX_DEFAULT_GRID else None
    kw = dict(half_track=robot.half_track, sample_dt=sample_dt, backend="toppra")
    timed = time_parameterise(Q, limits, gridpoints=grid, **kw)
    if not timed.ok:
        n = int(RETRY_GRID_FACTOR * (grid or default_gridpoints(build_path(Q, robot.half_track))))
        timed = time_parameterise(Q, limits, gridpoints=n, **kw)
    return timed
