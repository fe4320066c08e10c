"""Geometric path through optimised knots, ready for TOPP-RA.

The trajectory optimiser returns K knots q_k (9,) whose base segments satisfy the
midpoint non-holonomic constraint: the chord p_{k+1} − p_k points along
θ_k + Δθ_k / 2, i.e. each base segment is (close to) a circular arc of the
differential drive (thesis eq. 2.9). A cubic spline through the knots alone
would wiggle sideways between them, and the piecewise arcs themselves have
curvature jumps at the knots (an instantaneous change of ω, i.e. unbounded
yaw acceleration). The path is therefore built as follows:

1. θ is unwrapped and exact duplicate knots are removed.
2. Each segment gets a chord-length-like parameter length
   ``ℓ_k = max(sqrt(L_k² + (l Δθ_k)² + (ρ |Δq_arm,k|)²), floor)``
   (L_k signed arc length, l the half-track so that l Δθ is wheel travel from
   turning, ρ in m/rad weighting arm travel). Zero-length base segments
   (the base stops while the arm moves) therefore keep a positive length.
3. The base integrates the unicycle model p′ = D′(s) (cos θ, sin θ) with θ(s)
   and the travelled distance D(s) monotone piecewise-cubic (PCHIP) through
   the knots (continuous curvature; lines and constant-curvature arcs are
   reproduced exactly; D′ = 0 where the base stops or reverses), plus a
   per-segment heading bump that removes the sideways error of the chord
   (see :func:`base_samples`; at most :data:`MAX_BUMP`, or :data:`WIDE_BUMP` in
   a segment that would keep more than :data:`WIDE_RESIDUAL` of it, e.g. a sharp
   turn in a short last segment). The arm is a PCHIP interpolant of its knots
   (no overshoot where the arm rests).
4. The handed-over path is a C¹ cubic Hermite interpolant of ``n_sub`` samples
   per segment with their exact slopes (:class:`HermitePath`); no global
   spline, hence no ringing. The lateral speed of the final timed
   trajectory is measured by the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator
from toppra.interpolator import AbstractGeometricPath

from wbmp.errors import InputError

ARM_SCALE = 0.5  # m per rad of arm joint travel in the path parameter
LENGTH_FLOOR = 1e-3  # smallest segment length in the path parameter
MAX_BUMP = 0.3  # rad, largest heading bump; what it cannot fix is left as sideways slip
#: a segment left with more sideways mismatch (m) than this gets the wider bump below
WIDE_RESIDUAL = 2e-3
WIDE_BUMP = 1.5  # rad (a heading wiggle of at most 1.5/16 rad ≈ 5° inside the segment)


class HermitePath(AbstractGeometricPath):
    """Piecewise-cubic Hermite q(s) (C¹) through samples with exact slopes, for toppra.

    Parameters
    ----------
    s : ndarray, shape (D,)
        Increasing breakpoints.
    q, dq : ndarray, shape (D, n)
        Values and derivatives dq/ds at the breakpoints.
    """

    def __init__(self, s, q, dq):
        self._spl = CubicHermiteSpline(s, q, dq, axis=0)
        self._deriv = {0: self._spl}  # derivative splines, built on first use
        self._interval = np.array([s[0], s[-1]], dtype=float)
        self._dof = q.shape[1]

    def __call__(self, path_positions, order=0):
        """q (order 0), q′ (1) or q″ (2) at ``path_positions``."""
        if order not in self._deriv:
            self._deriv[order] = self._spl.derivative(order)
        return self._deriv[order](path_positions)

    def eval_all(self, s):
        """q, q′ and q″ at ``s`` (M,), each (M, n), with one interval search (Horner)."""
        x, c = self._spl.x, self._spl.c  # c: (4, pieces, n), highest power first
        s = np.asarray(s, dtype=float)
        i = np.clip(np.searchsorted(x, s, side="right") - 1, 0, len(x) - 2)
        t = (s - x[i])[:, None]
        c3, c2, c1, c0 = c[0, i], c[1, i], c[2, i], c[3, i]
        q = ((c3 * t + c2) * t + c1) * t + c0
        dq = (3.0 * c3 * t + 2.0 * c2) * t + c1
        ddq = 6.0 * c3 * t + 2.0 * c2
        return q, dq, ddq

    @property
    def dof(self):
        """Number of coordinates (9)."""
        return self._dof

    @property
    def path_interval(self):
        """[s_start, s_end]."""
        return self._interval

    @property
    def breakpoints(self):
        """Breakpoints s, shape (D,)."""
        return self._spl.x


@dataclass(frozen=True)
class GeometricPath:
    """A 9-DoF path q(s) for TOPP-RA plus its bookkeeping.

    Attributes
    ----------
    spline : HermitePath
        q(s), q'(s), q''(s) via ``spline(s, order)``; s ∈ [0, s_end].
    s_knots : ndarray, shape (K,)
        Parameter of every input knot (duplicates share a value).
    knots : ndarray, shape (K', 9)
        De-duplicated knots with θ unwrapped.
    s_dense, q_dense : ndarray, shapes (D,), (D, 9)
        The arc samples the spline interpolates.
    lateral_residual : ndarray, shape (K' − 1, 2)
        Per segment, the world-frame position mismatch (m) left after the
        heading correction and blended in with a smoothstep; its sideways
        part is the only lateral motion of the path (≈ 0 for optimiser knots).
    """

    spline: HermitePath
    s_knots: np.ndarray
    knots: np.ndarray
    s_dense: np.ndarray
    q_dense: np.ndarray
    lateral_residual: np.ndarray

    @property
    def s_end(self) -> float:
        """Path parameter at the end."""
        return float(self.s_dense[-1])


def unwrap_and_dedup(path_q):
    """Unwrap θ and drop exact consecutive duplicates.

    Parameters
    ----------
    path_q : array_like, shape (K, 9)

    Returns
    -------
    knots : ndarray, shape (K', 9)
        θ continuous (no 2π jumps), first θ unchanged.
    index : ndarray of int, shape (K,)
        For each input knot, the row of ``knots`` it maps to.
    """
    q = np.array(path_q, dtype=float)
    if q.ndim != 2 or q.shape[1] != 9 or q.shape[0] < 1:
        raise InputError(f"path must have shape (K, 9), got {q.shape}", field="path_q")
    if not np.all(np.isfinite(q)):
        raise InputError("path contains NaN or infinite values", field="path_q")
    q[:, 2] = np.unwrap(q[:, 2])
    keep = np.ones(len(q), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(q, axis=0)) > 1e-12, axis=1)
    index = np.cumsum(keep) - 1
    return q[keep], index


def segment_arcs(knots):
    """Arc geometry of each base segment.

    Parameters
    ----------
    knots : ndarray, shape (K, 9)
        θ unwrapped.

    Returns
    -------
    length : ndarray, shape (K − 1,)
        Signed arc length L (m, negative when reversing).
    dtheta : ndarray, shape (K − 1,)
        Heading change Δθ (rad).
    lateral : ndarray, shape (K − 1,)
        Chord component normal to θ + Δθ/2 (m); 0 for an exact arc.
    """
    dp = np.diff(knots[:, :2], axis=0)
    dth = np.diff(knots[:, 2])
    mid = knots[:-1, 2] + 0.5 * dth
    fwd = dp[:, 0] * np.cos(mid) + dp[:, 1] * np.sin(mid)
    lat = -dp[:, 0] * np.sin(mid) + dp[:, 1] * np.cos(mid)
    sinc = np.sinc(dth / (2.0 * np.pi))  # sin(Δθ/2)/(Δθ/2)
    sinc = np.where(np.abs(sinc) < 0.05, 0.05, sinc)
    return fwd / sinc, dth, lat


def segment_lengths(knots, half_track, arm_scale=ARM_SCALE, floor=LENGTH_FLOOR):
    """Weighted chord length ℓ_k of each segment (see module notes), shape (K − 1,)."""
    length, dth, _ = segment_arcs(knots)
    arm = np.linalg.norm(np.diff(knots[:, 3:], axis=0), axis=1)
    ell = np.sqrt(length**2 + (half_track * dth) ** 2 + (arm_scale * arm) ** 2)
    return np.maximum(ell, floor)


def _smoothstep(t):
    """3t² − 2t³: 0 → 1 with zero slope at both ends."""
    return t * t * (3.0 - 2.0 * t)


def _smoothstep_d(t):
    """d/dt of :func:`_smoothstep`."""
    return 6.0 * t * (1.0 - t)


def _bump_d(t):
    """d/dt of :func:`_bump`."""
    return 2.0 * t * (1.0 - t) * (1.0 - 2.0 * t)


def _bump(t):
    """t²(1 − t)²: zero value and slope at both ends, mean 1/30."""
    return (t * (1.0 - t)) ** 2


def _segments(theta, ddist, knots, s_k, n_fine, iters=4, clip=None):
    """Heading-bump amplitudes and integrated displacements of all segments at once.

    On segment k, θ_k(s) = PCHIP(s) + c_k·bump(τ); c_k is found by Newton steps so that
    the integrated chord has no sideways component with respect to the knot chord
    direction θ_k + Δθ_k/2 (a segment stops iterating once converged), |c_k| ≤ ``clip``
    (K − 1,) (default :data:`MAX_BUMP`).

    Returns
    -------
    c : ndarray, shape (K − 1,)
        Bump amplitudes in rad.
    sf : ndarray, shape (K − 1, n_fine + 1)
        Quadrature points of each segment.
    cum : ndarray, shape (K − 1, n_fine + 1, 2)
        Integrated displacement from each segment's first knot.
    """
    tau = np.linspace(0.0, 1.0, n_fine + 1)
    sf = s_k[:-1, None] + tau[None, :] * np.diff(s_k)[:, None]
    sf[:, -1] = s_k[1:]
    th0, dv = theta(sf), ddist(sf)
    mid = 0.5 * (knots[:-1, 2] + knots[1:, 2])
    normal = np.column_stack([-np.sin(mid), np.cos(mid)])
    dp = np.diff(knots[:, :2], axis=0)
    w = np.diff(sf, axis=1)[:, :, None]
    bump = _bump(tau)[None, :]
    c = np.zeros(len(mid))
    clip = np.full(len(mid), MAX_BUMP) if clip is None else clip
    done = np.zeros(len(mid), dtype=bool)
    for _ in range(iters + 1):
        th = th0 + c[:, None] * bump
        vel = dv[:, :, None] * np.stack([np.cos(th), np.sin(th)], axis=-1)
        steps = np.cumsum(0.5 * (vel[:, 1:] + vel[:, :-1]) * w, axis=1)
        cum = np.concatenate([np.zeros((len(mid), 1, 2)), steps], axis=1)
        resid = np.einsum("kj,kj->k", dp - cum[:, -1], normal)
        slope = np.trapezoid(dv * bump * np.cos(th - mid[:, None]), sf, axis=1)
        done |= (np.abs(slope) < 1e-9) | (np.abs(resid) < 1e-10)
        if done.all():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(done, 0.0, resid / slope)
        c = np.where(done, c, np.clip(c + step, -clip, clip))
    return c, sf, cum


def base_samples(knots, s_k, s_eval, n_fine=32):
    """Non-holonomic base (x, y, θ) at parameters ``s_eval``.

    θ(s) and the travelled distance D(s) are monotone piecewise-cubic (PCHIP)
    interpolants of the knot headings and cumulative signed arc lengths, so
    curvature is continuous, straight lines and arcs of constant curvature
    are reproduced exactly, and D′ = 0 where the base stops or reverses. A
    per-segment bump c_k τ²(1−τ)² added to θ (values and slopes at knots
    unchanged) removes the sideways error of the integrated chord. The
    position integrates p′ = D′ (cos θ, sin θ) from each knot; the remaining
    mismatch e_k with the next knot (mostly along the chord) is blended in
    with a smoothstep.

    Parameters
    ----------
    knots : ndarray, shape (K, 9)
    s_k : ndarray, shape (K,)
        Knot parameters, strictly increasing.
    s_eval : ndarray, shape (D,)
        Parameters to evaluate, within [s_k[0], s_k[-1]].
    n_fine : int
        Quadrature points per segment.

    Returns
    -------
    base : ndarray, shape (D, 3)
    dbase : ndarray, shape (D, 3)
        Exact derivatives d(x, y, θ)/ds of the construction.
    mismatch : ndarray, shape (K − 1, 2)
        e_k in m (world frame).
    """
    length, _, _ = segment_arcs(knots)
    theta = PchipInterpolator(s_k, knots[:, 2])
    ddist = PchipInterpolator(s_k, np.concatenate([[0.0], np.cumsum(length)])).derivative()
    seg = np.clip(np.searchsorted(s_k, s_eval, side="right") - 1, 0, len(s_k) - 2)
    c, sf, cum = _segments(theta, ddist, knots, s_k, n_fine)
    mismatch = np.diff(knots[:, :2], axis=0) - cum[:, -1]
    mid = 0.5 * (knots[:-1, 2] + knots[1:, 2])
    sideways = np.abs(-np.sin(mid) * mismatch[:, 0] + np.cos(mid) * mismatch[:, 1])
    wide = sideways > WIDE_RESIDUAL
    if wide.any():  # a sharp turn in a short segment: allow a larger bump there only
        clip = np.where(wide, WIDE_BUMP, MAX_BUMP)
        c, sf, cum = _segments(theta, ddist, knots, s_k, n_fine, iters=8, clip=clip)
        mismatch = np.diff(knots[:, :2], axis=0) - cum[:, -1]
    h = np.diff(s_k)[seg]
    tau = (s_eval - s_k[seg]) / h
    # linear interpolation of the integrated displacement on the segment's uniform grid
    pos = np.clip(tau, 0.0, 1.0) * n_fine
    j = np.minimum(pos.astype(int), n_fine - 1)
    frac = ((s_eval - sf[seg, j]) / (sf[seg, j + 1] - sf[seg, j]))[:, None]
    inner = cum[seg, j] + frac * (cum[seg, j + 1] - cum[seg, j])
    out = np.empty((len(s_eval), 3))
    der = np.empty((len(s_eval), 3))
    out[:, :2] = knots[seg, :2] + inner + _smoothstep(tau)[:, None] * mismatch[seg]
    out[:, 2] = theta(s_eval) + c[seg] * _bump(tau)
    head = np.column_stack([np.cos(out[:, 2]), np.sin(out[:, 2])])
    der[:, :2] = ddist(s_eval)[:, None] * head
    der[:, :2] += _smoothstep_d(tau)[:, None] * mismatch[seg] / h[:, None]
    der[:, 2] = theta.derivative()(s_eval) + c[seg] * _bump_d(tau) / h
    return out, der, mismatch


def build_path(path_q, half_track=0.28, n_sub=8, arm_scale=ARM_SCALE) -> GeometricPath:
    """Build the TOPP-RA path through optimised knots.

    Parameters
    ----------
    path_q : array_like, shape (K, 9)
        Knots in the order of docs/design.md §2; K ≥ 2 distinct knots.
    half_track : float
        l in m (weights turning in the path parameter).
    n_sub : int
        Arc samples per knot segment (≥ 2).
    arm_scale : float
        ρ in m/rad, weight of arm travel in the path parameter.

    Returns
    -------
    GeometricPath
    """
    knots, index = unwrap_and_dedup(path_q)
    if len(knots) < 2:
        raise InputError("path has fewer than two distinct knots: nothing to time", field="path_q")
    if n_sub < 2:
        raise InputError(f"n_sub must be >= 2, got {n_sub}", field="n_sub")
    ell = segment_lengths(knots, half_track, arm_scale)
    s_k = np.concatenate([[0.0], np.cumsum(ell)])
    tau = np.arange(n_sub) / n_sub
    s_dense = (s_k[:-1, None] + tau[None, :] * ell[:, None]).ravel()
    s_dense = np.concatenate([s_dense, [s_k[-1]]])
    base, dbase, mismatch = base_samples(knots, s_k, s_dense, n_fine=4 * n_sub)
    arm_fn = PchipInterpolator(s_k, knots[:, 3:], axis=0)
    arm, darm = arm_fn(s_dense), arm_fn.derivative()(s_dense)
    q_dense = np.hstack([base, arm])
    q_dense[::n_sub] = knots  # exact at knots
    dq_dense = np.hstack([dbase, darm])
    spline = HermitePath(s_dense, q_dense, dq_dense)
    return GeometricPath(spline, s_k[index], knots, s_dense, q_dense, mismatch)
