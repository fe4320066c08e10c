"""The two TOPP-RA backends of :func:`wbmp.planning.timing.topp.time_parameterise`.

``solve_reach`` (default): :mod:`wbmp.planning.timing.reachability`, each stage's two-variable
LP in closed form in NumPy, on every spline piece split in :data:`REACH_SPLIT` stages,
under the rows of :mod:`wbmp.planning.timing.stage_rows`. ``solve_toppra``: toppra's
seidel solver with the constraint objects of :mod:`wbmp.planning.timing.constraints`.
Both return ``(ss, sd, message, elapsed)``.

Reference: H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path
Parameterization Based on Reachability Analysis", IEEE T-RO 34(3), 2018.
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.planning.timing.constraints import (
    BaseArmAccelerationConstraint,
    BaseArmVelocityConstraint,
)
from wbmp.planning.timing.path import GeometricPath
from wbmp.planning.timing.reachability import solve_stages
from wbmp.planning.timing.stage_rows import limit_rows, toppra_rows
from wbmp.planning.timing.toppra_import import algo, toppra

DEFAULT_MARGIN = 0.99  # limits are scaled by this inside toppra (discretisation error)
#: the reach backend imposes the limits inside every stage: half the margin is enough
REACH_MARGIN = 0.995
#: stages per spline piece of the reach backend's default grid
REACH_SPLIT = 2


def default_gridpoints(path: GeometricPath) -> int:
    """Two gridpoints per spline piece, clipped to [200, 1000]."""
    return int(np.clip(2 * len(path.s_dense), 200, 1000))


def make_gridpoints(path: GeometricPath, n: int) -> np.ndarray:
    """About ``n`` increasing gridpoints containing the spline breakpoints.

    q″ of a cubic spline is linear between breakpoints, so its extremes (the
    yaw/forward acceleration peaks where arcs of different curvature meet)
    are at breakpoints; putting gridpoints there keeps TOPP-RA from missing
    them. With ``n`` smaller than the breakpoint count, a uniform grid is used.
    """
    brk = path.s_dense
    if n < len(brk):
        return np.linspace(0.0, path.s_end, n)
    # near-left limits: q″ of a C¹ path jumps at breakpoints. They sit 5 % of the piece
    # before each breakpoint: much closer and seidel's LPs on the near-empty stage can
    # return NaN (an "uncontrollable" instance on a perfectly drivable path).
    eps = 0.05 * np.diff(brk)
    ss = np.union1d(brk, np.linspace(0.0, path.s_end, max(n - 2 * len(brk), 0) + 2))
    ss = np.union1d(ss, brk[1:] - eps)
    return _distinct(ss, path.s_end)


def _distinct(ss: np.ndarray, s_end: float) -> np.ndarray:
    """Sorted gridpoints ``ss`` without near-duplicates (closer than 1e-9 of the
    path length), the last one exactly at ``s_end``."""
    keep = np.concatenate([[True], np.diff(ss) > 1e-9 * max(1.0, s_end)])
    ss = ss[keep]
    ss[-1] = s_end
    return ss


def solve_toppra(
    path: GeometricPath,
    limits,
    half_track,
    n_grid,
    margin=DEFAULT_MARGIN,
    extra_constraints=(),
    gridpoints=None,
):
    """Run TOPP-RA on ``path`` (rest to rest) with the exact base/arm constraints.

    ``extra_constraints`` are further toppra constraint objects (9 DoF);
    ``gridpoints`` (increasing, from 0 to ``path.s_end``) overrides ``n_grid``.

    Returns
    -------
    ss : ndarray, shape (N+1,)
        Gridpoints.
    sd : ndarray or None, shape (N+1,)
        Path velocities ṡ (None on failure).
    message : str
        Empty on success.
    elapsed : float
        Wall time in s.
    """
    ss = make_gridpoints(path, int(n_grid)) if gridpoints is None else np.asarray(gridpoints)
    cons = [
        BaseArmVelocityConstraint(limits, half_track, margin),
        BaseArmAccelerationConstraint(limits, margin),
        *extra_constraints,
    ]
    t0 = time.perf_counter()
    try:
        inst = algo.TOPPRA(cons, path.spline, gridpoints=ss, solver_wrapper="seidel")
        _, sd, _ = inst.compute_parameterization(0.0, 0.0)
        code = inst.problem_data.return_code
    except (ValueError, RuntimeError, toppra.exceptions.ToppraError) as exc:
        return ss, None, f"TOPP-RA raised {type(exc).__name__}: {exc}", time.perf_counter() - t0
    elapsed = time.perf_counter() - t0
    if sd is None or code != algo.ParameterizationReturnCode.Ok or not np.all(np.isfinite(sd)):
        return ss, None, f"TOPP-RA found no parameterisation (return code {code})", elapsed
    return ss, np.maximum(sd, 0.0), "", elapsed


def reach_gridpoints(path: GeometricPath, n: int | None = None) -> np.ndarray:
    """Gridpoints of the reachability backend: every spline piece split into
    :data:`REACH_SPLIT` equal stages (default), or the breakpoints' union with ``n``
    uniform points; ``n`` below the breakpoint count gives a uniform grid.

    Its rows sample every stage inside (:mod:`wbmp.planning.timing.stage_rows`), the
    stage end from the left, so no points just left of breakpoints are needed.
    """
    brk = path.s_dense
    if n is None:
        f = np.arange(REACH_SPLIT) / REACH_SPLIT
        ss = (brk[:-1, None] + f[None, :] * np.diff(brk)[:, None]).ravel()
        return np.append(ss, brk[-1])
    if n < len(brk):
        return np.linspace(0.0, path.s_end, max(int(n), 2))
    ss = np.union1d(brk, np.linspace(0.0, path.s_end, int(n)))
    return _distinct(ss, path.s_end)


def solve_reach(
    path: GeometricPath,
    limits,
    half_track,
    n_grid=None,
    margin=REACH_MARGIN,
    extra_constraints=(),
    gridpoints=None,
    sd_start=0.0,
):
    """Reachability TOPP-RA in NumPy (:mod:`~wbmp.planning.timing.reachability`), from path
    speed ``sd_start`` (ṡ at s = 0; 0: at rest) to rest, under the rows of
    :func:`~wbmp.planning.timing.stage_rows.limit_rows`.

    Same arguments and returns as :func:`solve_toppra` (``n_grid`` None: the breakpoints);
    ``extra_constraints`` are toppra constraint objects, turned into rows.
    """
    ss = reach_gridpoints(path, n_grid) if gridpoints is None else np.asarray(gridpoints, float)
    t0 = time.perf_counter()
    A, B, G = limit_rows(path, ss, limits, half_track, margin)
    if extra_constraints:
        more = toppra_rows(extra_constraints, path.spline, ss)
        A, B, G = (np.hstack([m, e]) for m, e in zip((A, B, G), more, strict=True))
    res = solve_stages(np.diff(ss), A, B, G, x_start=float(sd_start) ** 2)
    elapsed = time.perf_counter() - t0
    if not res.ok:
        return ss, None, f"TOPP-RA found no parameterisation ({res.message})", elapsed
    return ss, np.sqrt(res.x), "", elapsed


#: time-parameterisation backends: the NumPy reachability solver and toppra's seidel
BACKENDS = {"reach": solve_reach, "toppra": solve_toppra}
