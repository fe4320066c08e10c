"""Time-optimal timing of a 9-DoF path with TOPP-RA and sampling of the result.

The path (``wbmp.planning.timing.path.build_path``) is parameterised by
reachability analysis (TOPP-RA, Pham & Pham, IEEE T-RO 2018) under the exact
base and wheel constraints, rest to rest, by one of two backends:

* ``"reach"`` (default): :mod:`wbmp.planning.timing.reachability`, each stage's
  two-variable LP in closed form in NumPy, on a grid of every spline piece split
  in :data:`REACH_SPLIT` (rows of :mod:`wbmp.planning.timing.stage_rows`);
* ``"toppra"``: toppra's seidel solver with the constraint objects of
  ``wbmp.planning.timing.constraints``; gridpoints contain the path's breakpoints
  and points just left of them (q″ of the C¹ path jumps there).

Between gridpoints the path acceleration s̈ is constant (what TOPP-RA's
discretisation assumes), so the trajectory is sampled in closed form:
s(t) = s_i + ṡ_i τ + ½ u_i τ², q = q(s), q̇ = q′ ṡ, q̈ = q′ s̈ + q″ ṡ².
Stages where a limit is exceeded between gridpoints are split and re-solved
(``refine`` rounds), so the sampled trajectory respects the limits, not only the
gridpoints. Limits are scaled by ``margin`` (0.995 reach, 0.99 toppra).
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass

import numpy as np

from wbmp.errors import InputError
from wbmp.planning.timing.backends import (  # noqa: F401  (re-exported)
    BACKENDS,
    DEFAULT_MARGIN,
    REACH_MARGIN,
    REACH_SPLIT,
    default_gridpoints,
    make_gridpoints,
    reach_gridpoints,
    solve_reach,
    solve_toppra,
)
from wbmp.planning.timing.constraints import acceleration_rows, velocity_bounds, velocity_rows
from wbmp.planning.timing.path import GeometricPath, build_path, unwrap_and_dedup
from wbmp.planning.timing.stage_rows import path_at
from wbmp.robot.diffdrive import lateral_speed

log = logging.getLogger("wbmp")

SOLVED = "solved"
INFEASIBLE = "infeasible"
SLIP_WARN_M = 0.01  # m of integrated sideways slip before the result warns
#: points inside the reach backend's stages where the result is checked (then split)
REACH_CHECK = (0.25, 0.5, 0.75)


@dataclass(frozen=True)
class TimingResult:
    """Outcome of :func:`time_parameterise`.

    Attributes
    ----------
    ok : bool
        True when a trajectory was found.
    status : str
        ``"solved"`` or ``"infeasible"``.
    message : str
        Human-readable reason when not ok.
    t : ndarray, shape (M,)
        Sample times in s, 0 … duration, every ``sample_dt`` plus the exact end.
    q, qd, qdd : ndarray, shape (M, 9)
        Positions, velocities and accelerations (SI units, θ unwrapped).
    duration : float
        Motion time in s (0 when not ok).
    s_knots : ndarray, shape (K,)
        Path parameter of each input knot.
    path_s, path_q : ndarray, shapes (D,), (D, 9)
        Samples of the geometric path (for the Solution's ``path`` field).
    toppra_time_s : float
        Wall time of constraint evaluation plus TOPP-RA, s.
    gridpoints : int
        Number of TOPP-RA gridpoints used.
    max_lateral_speed : float
        max |−sinθ ẋ + cosθ ẏ| over the samples, m/s (0 for a perfect
        non-holonomic path).
    lateral_slip_m : float
        ∫ |lateral speed| dt, m; above 1 cm ``message`` warns that the path
        is not non-holonomic (it is still timed, sideways speed ≤ base_speed).
    geometric_path : GeometricPath or None
        The path object, for diagnostics.
    """

    ok: bool
    status: str
    message: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    duration: float
    s_knots: np.ndarray
    path_s: np.ndarray
    path_q: np.ndarray
    toppra_time_s: float
    gridpoints: int = 0
    max_lateral_speed: float = 0.0
    lateral_slip_m: float = 0.0
    geometric_path: GeometricPath | None = None

    @property
    def s(self) -> np.ndarray:
        """Alias of ``s_knots`` (INTERFACES.md name)."""
        return self.s_knots


def _failure(status, message, path=None, elapsed=0.0, n=0) -> TimingResult:
    empty = np.zeros((0, 9))
    return TimingResult(
        ok=False,
        status=status,
        message=message,
        t=np.zeros(0),
        q=empty,
        qd=empty.copy(),
        qdd=empty.copy(),
        duration=0.0,
        s_knots=path.s_knots if path is not None else np.zeros(0),
        path_s=path.s_dense if path is not None else np.zeros(0),
        path_q=path.q_dense if path is not None else empty.copy(),
        toppra_time_s=elapsed,
        gridpoints=n,
        geometric_path=path,
    )


def stage_excess(path: GeometricPath, ss, sd, limits, half_track, fractions=(0.25, 0.5, 0.75)):
    """Worst limit ratio inside each stage (between gridpoints), shape (N,).

    TOPP-RA enforces the constraints at the gridpoints only; with u constant
    and x = ṡ² linear in s on a stage, the exact speeds and accelerations are
    evaluated at interior points. A value above 1 means a limit is exceeded.
    """
    x = sd**2
    vmax = velocity_bounds(limits)
    amax = np.array([limits.base_accel, limits.base_yaw_accel, *limits.arm_accel])
    u = (x[1:] - x[:-1]) / (2.0 * np.diff(ss))
    worst = np.zeros(len(u))
    for f in fractions:
        sm = ss[:-1] + f * np.diff(ss)
        xm = x[:-1] + f * (x[1:] - x[:-1])
        q, qs, qss = path_at(path.spline, sm)
        vel = np.abs(velocity_rows(q, qs, half_track)) * np.sqrt(xm)[:, None] / vmax
        a, b = acceleration_rows(q, qs, qss)
        acc = np.abs(a * u[:, None] + b * xm[:, None]) / amax
        worst = np.maximum(worst, np.maximum(vel.max(axis=1), acc.max(axis=1)))
    return worst


#: the velocity change a start velocity may need to lie on the path's start tangent, as a
#: fraction of what the acceleration limits allow in one sample period: the join of a
#: take-over then stays within the limits (a relative 1e-3 of the speed refused starts at
#: 1 m/s that needed 1-2 mm/s, a twelfth of what one 10 ms period allows)
START_JUMP_FRACTION = 0.5


def start_path_speed(path: GeometricPath, qd) -> tuple[float, np.ndarray]:
    """``(ṡ, jump)``: the path speed at s = 0 whose velocity ``q'(0) ṡ`` is nearest to
    ``qd`` (9,) (least squares, ṡ >= 0) and the velocity change ``q'(0) ṡ - qd`` (9,)."""
    qd = np.asarray(qd, float)
    _, qs, _ = path_at(path.spline, np.zeros(1))
    qs = qs[0]
    sd = max(0.0, float(qs @ qd) / float(qs @ qs))
    return sd, qs * sd - qd


def start_jump_excess(jump, limits, sample_dt: float) -> float:
    """Largest ratio (>= 0) of a start velocity change ``jump`` (9,) (SI) to what the
    acceleration limits allow in ``START_JUMP_FRACTION`` of a sample period ``sample_dt``
    (s): base translation (norm) against ``base_accel``, heading against
    ``base_yaw_accel``, each arm joint against its ``arm_accel``; <= 1 when allowed."""
    allow = START_JUMP_FRACTION * float(sample_dt)
    jump = np.abs(np.asarray(jump, float))
    return float(
        max(
            np.hypot(jump[0], jump[1]) / (limits.base_accel * allow),
            jump[2] / (limits.base_yaw_accel * allow),
            np.max(jump[3:] / (np.asarray(limits.arm_accel, float) * allow)),
        )
    )


def stage_times(ss, sd):
    """Times t_i at the gridpoints and constant path accelerations u_i per stage.

    Parameters
    ----------
    ss, sd : ndarray, shape (N+1,)

    Returns
    -------
    t_grid : ndarray, shape (N+1,)
    u : ndarray, shape (N,)
        s̈ on each stage, from x_{i+1} = x_i + 2 u_i Δs_i.
    """
    ds = np.diff(ss)
    vsum = sd[:-1] + sd[1:]
    if np.any(vsum <= 1e-12):
        raise FloatingPointError("path velocity vanishes on a stage inside the path")
    t_grid = np.concatenate([[0.0], np.cumsum(2.0 * ds / vsum)])
    u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
    return t_grid, u


def sample_times(duration, dt):
    """0, dt, 2dt, … < duration, then exactly ``duration``; shape (M,)."""
    t = np.arange(0.0, duration, dt)
    if duration - t[-1] < 1e-9 * max(1.0, duration):
        t = t[:-1]
    return np.append(t, duration)


def sample_trajectory(path: GeometricPath, ss, sd, dt):
    """Closed-form samples of the constant-s̈-per-stage trajectory (``sd[0]``: the start
    path speed, 0 at rest; it ends at rest).

    Returns
    -------
    t : ndarray, shape (M,)
    q, qd, qdd : ndarray, shape (M, 9)
    """
    t_grid, u = stage_times(ss, sd)
    t = sample_times(t_grid[-1], dt)
    i = np.clip(np.searchsorted(t_grid, t, side="right") - 1, 0, len(u) - 1)
    tau = t - t_grid[i]
    s = np.clip(ss[i] + sd[i] * tau + 0.5 * u[i] * tau**2, ss[i], ss[i + 1])
    sdot = np.maximum(sd[i] + u[i] * tau, 0.0)
    s[-1] = ss[-1]
    sdot[0], sdot[-1] = sd[0], 0.0
    q, qs, qss = path_at(path.spline, s)
    qd = qs * sdot[:, None]
    qdd = qs * u[i][:, None] + qss * (sdot**2)[:, None]
    q[0] = path.knots[0]
    q[-1] = path.knots[-1]
    return t, q, qd, qdd


def time_parameterise(
    path_q,
    limits,
    half_track=0.28,
    sample_dt=0.01,
    gridpoints=None,
    margin=None,
    n_sub=8,
    extra_constraints=(),
    refine=3,
    backend="reach",
    qd_start=None,
) -> TimingResult:
    """Fastest trajectory along the knots under all robot limits, from rest (or from
    ``qd_start``) to rest.

    Parameters
    ----------
    path_q : array_like, shape (K, 9)
        Optimised knots (the order of docs/design.md §2); θ may wrap, duplicates are removed.
    limits : wbmp.robot.limits.RobotLimits
        Speed/acceleration bounds (forward, yaw, wheel rim, arm).
    half_track : float
        l in m.
    sample_dt : float
        Sampling period of the output in s.
    gridpoints : int, optional
        TOPP-RA gridpoints (default: the path's breakpoints for ``"reach"``,
        :func:`default_gridpoints` for ``"toppra"``).
    margin : float, optional
        Factor in (0, 1] on every limit inside TOPP-RA, so the sampled
        trajectory stays within the limits despite discretisation (default
        :data:`REACH_MARGIN` for ``"reach"``, :data:`DEFAULT_MARGIN` for ``"toppra"``).
    n_sub : int
        Arc samples per knot segment for the geometric path.
    extra_constraints : sequence of toppra constraints
        Added to the base/arm constraints (e.g. a clearance-dependent speed cap).
    refine : int
        Rounds of grid refinement: stages where a limit is exceeded between
        gridpoints (:func:`stage_excess`) are split and TOPP-RA is re-run.
    backend : str
        ``"reach"`` (:func:`solve_reach`, default) or ``"toppra"`` (:func:`solve_toppra`).
    qd_start : array_like (9,) or None
        Start velocity (SI): the motion takes over from a moving state. It must lie
        along the path's start tangent (:func:`start_path_speed`); ``"reach"`` only.
        None: from rest.

    Returns
    -------
    TimingResult
        ``ok`` False and ``status`` ``"infeasible"`` if TOPP-RA finds nothing;
        arrays are then empty, never None.
    """
    if not (np.isfinite(sample_dt) and sample_dt > 0):
        raise InputError(f"sample_dt must be positive, got {sample_dt}", field="sample_dt")
    if backend not in BACKENDS:
        raise InputError(
            f"backend must be one of {sorted(BACKENDS)}, got {backend!r}", field="backend"
        )
    if margin is None:
        margin = REACH_MARGIN if backend == "reach" else DEFAULT_MARGIN
    if gridpoints is not None and int(gridpoints) < 2:
        raise InputError(f"gridpoints must be >= 2, got {gridpoints}", field="gridpoints")
    if not 0 < margin <= 1:
        raise InputError(f"margin must be in (0, 1], got {margin}", field="margin")
    knots, _ = unwrap_and_dedup(path_q)
    if len(knots) == 1:  # nothing moves: a zero-length motion
        zero = np.zeros((1, 9))
        return TimingResult(
            True,
            SOLVED,
            "",
            np.zeros(1),
            knots.copy(),
            zero,
            zero.copy(),
            0.0,
            np.zeros(len(path_q)),
            np.zeros(1),
            knots.copy(),
            0.0,
        )
    solve = BACKENDS[backend]
    path = build_path(path_q, half_track, n_sub=n_sub)
    if qd_start is not None and np.abs(np.asarray(qd_start, float)).max() > 0.0:
        if backend != "reach":
            raise InputError("qd_start needs the 'reach' backend", field="qd_start")
        sd0, jump = start_path_speed(path, qd_start)
        excess = start_jump_excess(jump, limits, sample_dt)
        if excess > 1.0:
            msg = (
                f"the start velocity leaves the path's tangent: {excess:.3g} x the change "
                f"the acceleration limits allow in {START_JUMP_FRACTION} of a sample period"
            )
            return _failure(INFEASIBLE, msg, path)
        solve = functools.partial(solve_reach, sd_start=sd0)
    n = None if gridpoints is None else int(gridpoints)
    if backend == "reach":
        check = REACH_CHECK
    else:
        n, check = n or default_gridpoints(path), (0.25, 0.5, 0.75)
    ss, sd, msg, elapsed = solve(path, limits, half_track, n, margin, extra_constraints)
    n = len(ss)
    for _ in range(refine if sd is not None else 0):
        bad = stage_excess(path, ss, sd, limits, half_track, check) > 1.0
        if not np.any(bad):
            break
        ss = np.sort(np.concatenate([ss, 0.5 * (ss[:-1] + ss[1:])[bad]]))
        ss, sd, msg, dt_solve = solve(
            path, limits, half_track, 0, margin, extra_constraints, gridpoints=ss
        )
        elapsed += dt_solve
        n = len(ss)
    if sd is None:
        log.warning("time parameterisation failed: %s", msg)
        return _failure(INFEASIBLE, msg, path, elapsed, n)
    try:
        t, q, qd, qdd = sample_trajectory(path, ss, sd, sample_dt)
    except FloatingPointError as exc:
        log.warning("time parameterisation failed: %s", exc)
        return _failure(INFEASIBLE, str(exc), path, elapsed, n)
    lat = np.abs(lateral_speed(q, qd))
    slip = float(np.sum(0.5 * (lat[1:] + lat[:-1]) * np.diff(t)))
    note = ""
    if slip > SLIP_WARN_M:
        note = f"path is not non-holonomic: {slip:.3f} m of sideways slip (max {lat.max():.2f} m/s)"
        log.warning(note)
    return TimingResult(
        ok=True,
        status=SOLVED,
        message=note,
        t=t,
        q=q,
        qd=qd,
        qdd=qdd,
        duration=float(t[-1]),
        s_knots=path.s_knots,
        path_s=path.s_dense,
        path_q=path.q_dense,
        toppra_time_s=elapsed,
        gridpoints=n,
        max_lateral_speed=float(lat.max()),
        lateral_slip_m=slip,
        geometric_path=path,
    )
