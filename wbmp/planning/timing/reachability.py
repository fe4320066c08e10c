"""TOPP-RA by reachability analysis in plain NumPy, each stage's LP solved in closed form.

A path parameterisation assigns x_i = ṡ² to gridpoints s_0 < … < s_N, with a
constant path acceleration u_i = (x_{i+1} − x_i) / (2 Δ_i) on stage i. Every
constraint of stage i is a row

    A u_i + B x_i ≤ G                                       (one row of (N, R) arrays)

(speeds and accelerations sampled anywhere in the stage are of this form, since
x(s) = x_i + 2 u_i (s − s_i) is linear on it). TOPP-RA (Pham & Pham 2018)
computes the controllable sets K_i = [lo_i, hi_i] backwards from K_N = {x_end}:
K_i is the set of x_i from which a feasible u_i reaches K_{i+1}; a greedy
forward pass then takes the largest x_{i+1} ∈ K_{i+1} at each stage, which is
the time-optimal parameterisation.

Each one-step set is a two-variable LP. In the variables (x, y) = (x_i, x_{i+1})
a row reads P x + Q y ≤ G with P = B − A/(2Δ), Q = A/(2Δ), and eliminating y
(Fourier–Motzkin) leaves

* pairs of rows bounding y from both sides: static (independent of K_{i+1}),
  one interval [L_i, U_i] per stage, found for all stages at once by Newton's
  method on the convex piecewise-linear gap max(lower y-bounds) −
  min(upper y-bounds), which terminates exactly;
* each row against K_{i+1}: P x ≤ G − Q⁺ lo_{i+1} − Q⁻ hi_{i+1}, a bound on x
  that is linear in (lo_{i+1}, hi_{i+1}).

Rows that cannot bind anywhere in their a-priori range are dropped beforehand
(vectorised), which leaves one to three per stage: the sequential part is a
short scalar loop (backward: the tightest bound at K_{i+1}; forward: the largest
x_{i+1} ≤ hi_{i+1} that the rows allow from x_i), and no LP solver is needed.
toppra's seidel solver solves the same LPs numerically; on the same rows both
give the same K and x (see the tests).

Reference: H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path
Parameterization Based on Reachability Analysis", IEEE T-RO 34(3), 2018.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

BIG = 1e30  # a bound that never binds (finite, so 0·BIG stays 0)
EPS = 1e-12  # a normalised coefficient below this is zero
TOL = 1e-9  # feasibility tolerance on x (relative to 1 + |x|)


@dataclass(frozen=True)
class ReachResult:
    """Outcome of :func:`solve_stages`.

    Attributes
    ----------
    x : ndarray, shape (N+1,) or None
        ṡ² at the gridpoints (None when infeasible).
    K : ndarray, shape (N+1, 2)
        Controllable sets [lo_i, hi_i] (NaN from the stage where they are empty).
    message : str
        Empty on success, else the stage that failed and why.
    """

    x: np.ndarray | None
    K: np.ndarray
    message: str = ""

    @property
    def ok(self) -> bool:
        """True when a parameterisation was found."""
        return self.x is not None


@dataclass(frozen=True)
class Stages:
    """The rows of every stage in the (x, y) = (x_i, x_{i+1}) plane, classified.

    Attributes
    ----------
    x_lo, x_hi : ndarray, shape (N,)
        Bounds on x from rows without y (x ≥ 0 included).
    y_lo, y_hi : ndarray, shape (N,)
        Bounds on y from rows without x (y ≥ 0 included).
    P, Q, G : ndarray, shape (N, W)
        The remaining rows P x + Q y ≤ G that can bind in the box of these bounds,
        normalised (max(|P|, |Q|) = 1), compacted to the left; ``valid`` marks them.
    valid : ndarray of bool, shape (N, W)
    bad : ndarray of bool, shape (N,)
        A stage with a row 0 ≤ G < 0.
    x_c, x_d, x_e : ndarray, shape (N, W)
        Each row as a bound on x given K_{i+1} = [lo, hi]: x ≤ c + d lo + e hi where
        P > 0 (from P x ≤ G − Q⁺ lo − Q⁻ hi, y eliminated), x ≥ … where P < 0.
    """

    x_lo: np.ndarray
    x_hi: np.ndarray
    y_lo: np.ndarray
    y_hi: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    G: np.ndarray
    valid: np.ndarray
    bad: np.ndarray
    x_c: np.ndarray
    x_d: np.ndarray
    x_e: np.ndarray


def _compact(mask, *arrays):
    """The entries of ``arrays`` (N, R) where ``mask``, moved left into (N, W) arrays."""
    n = mask.shape[0]
    width = max(int(mask.sum(axis=1).max(initial=0)), 1)
    rows, cols = np.nonzero(mask)
    pos = (np.cumsum(mask, axis=1) - 1)[rows, cols]
    out = []
    for a in arrays:
        m = np.zeros((n, width))
        m[rows, pos] = a[rows, cols]
        out.append(m)
    valid = np.zeros((n, width), dtype=bool)
    valid[rows, pos] = True
    return valid, out


def binding_rows(A, B, G):
    """Rows A u + B x ≤ G (N, R) that can bind, a mask (N, R).

    Rows without u give x ≤ X_i; every row with A ≠ 0 then bounds u on x ∈ [0, X_i]
    (A u ≤ G − min(0, B) X_i), and a row that holds on the whole box u ∈ [u_lo, u_hi],
    x ∈ [0, X_i] never binds (e.g. the acceleration of a joint that hardly moves).
    """
    scale = np.maximum(np.abs(A), np.abs(B))
    no_u = np.abs(A) <= EPS * scale
    with np.errstate(divide="ignore", invalid="ignore"):
        X = np.min(np.where(no_u & (B > 0), G / B, BIG), axis=1, keepdims=True)
        rhs = (G - np.minimum(B, 0.0) * X) / A
    u_hi = np.min(np.where(~no_u & (A > 0), rhs, BIG), axis=1, keepdims=True)
    u_lo = np.max(np.where(~no_u & (A < 0), rhs, -BIG), axis=1, keepdims=True)
    top = np.maximum(A * u_lo, A * u_hi) + np.maximum(B, 0.0) * X
    return no_u | ~(top <= G - EPS * np.abs(G))


def prepare(ds, A, B, G) -> Stages:
    """Rows A u + B x ≤ G (N, R) → :class:`Stages` (y = x + 2 Δ u)."""
    _, (A, B, G) = _compact(binding_rows(A, B, G), A, B, G)
    half = 0.5 / ds[:, None]
    P, Q, G = B - A * half, A * half, np.array(G, dtype=float)
    scale = np.maximum(np.abs(P), np.abs(Q))
    void = scale < EPS  # no variable left: 0 ≤ G
    bad = np.any(void & (G < 0), axis=1)
    scale = np.where(void, 1.0, scale)
    P, Q, G = P / scale, Q / scale, G / scale
    P = np.where(void | (np.abs(P) < EPS), 0.0, P)
    Q = np.where(void | (np.abs(Q) < EPS), 0.0, Q)
    xrow, yrow = (Q == 0) & (P != 0), (P == 0) & (Q != 0)
    gen = (P != 0) & (Q != 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        gp, gq = G / P, G / Q
    x_hi = np.min(np.where(xrow & (P > 0), gp, BIG), axis=1)
    x_lo = np.maximum(np.max(np.where(xrow & (P < 0), gp, -BIG), axis=1), 0.0)
    y_hi = np.min(np.where(yrow & (Q > 0), gq, BIG), axis=1)
    y_lo = np.maximum(np.max(np.where(yrow & (Q < 0), gq, -BIG), axis=1), 0.0)
    # a row that holds on the whole box [x_lo, x_hi] × [y_lo, y_hi] never binds
    top = np.maximum(P * x_lo[:, None], P * x_hi[:, None])
    top += np.maximum(Q * y_lo[:, None], Q * y_hi[:, None])
    keep = gen & (top > G - EPS * np.abs(G))
    valid, (P, Q, G) = _compact(keep, P, Q, G)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_c, x_d, x_e = G / P, -np.maximum(Q, 0.0) / P, -np.minimum(Q, 0.0) / P
    x_c, x_d, x_e = (np.where(valid, m, 0.0) for m in (x_c, x_d, x_e))
    return Stages(x_lo, x_hi, y_lo, y_hi, P, Q, G, valid, bad, x_c, x_d, x_e)


def _y_lines(st: Stages):
    """Lines c + d x bounding y from below and above, each (N, W + 1) (last: the y bounds)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        c, d = st.G / st.Q, -st.P / st.Q
    up, dn = st.valid & (st.Q > 0), st.valid & (st.Q < 0)
    zero = np.zeros((len(c), 1))
    c_hi = np.hstack([np.where(up, c, BIG), st.y_hi[:, None]])
    d_hi = np.hstack([np.where(up, d, 0.0), zero])
    c_lo = np.hstack([np.where(dn, c, -BIG), st.y_lo[:, None]])
    d_lo = np.hstack([np.where(dn, d, 0.0), zero])
    return c_lo, d_lo, c_hi, d_hi


def _newton_end(lines, x0, side: int, iters: int = 100):
    """End of {x : lower y-lines ≤ upper y-lines} reached from ``x0`` (N,) outside it.

    The gap max_j(c_j + d_j x) − min_k(c_k + d_k x) is convex and piecewise linear; Newton
    steps from outside (``side`` +1: from the right, −1: from the left) stop exactly at its
    root. NaN where the set is empty on that side of ``x0``.
    """
    c_lo, d_lo, c_hi, d_hi = lines
    x = np.array(x0, dtype=float)
    rows = np.arange(len(x))
    for _ in range(iters):
        lo, hi = c_lo + d_lo * x[:, None], c_hi + d_hi * x[:, None]
        j, k = np.argmax(lo, axis=1), np.argmin(hi, axis=1)
        gap = lo[rows, j] - hi[rows, k]
        active = gap > TOL * (1.0 + np.abs(x))
        if not np.any(active):
            break
        slope = d_lo[rows, j] - d_hi[rows, k]
        stuck = active & (side * slope <= 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(stuck, np.nan, x - np.where(active & ~stuck, gap / slope, 0.0))
    return x


def static_bounds(st: Stages, lines):
    """Per stage [L_i, U_i] (N,): the x_i from which some x_{i+1} satisfies the stage's rows."""
    hi = _newton_end(lines, st.x_hi, +1)
    lo = _newton_end(lines, st.x_lo, -1)
    empty = st.bad | np.isnan(hi) | np.isnan(lo) | (lo > hi + TOL * (1.0 + np.abs(hi)))
    return np.where(empty, np.nan, lo), np.where(empty, np.nan, hi)


def _ragged(mask, *arrays):
    """Entries of (N, W) ``arrays`` where ``mask`` as flat lists, and stage offsets (N+1)."""
    starts = np.concatenate([[0], np.cumsum(mask.sum(axis=1))]).tolist()
    return starts, [a[mask].tolist() for a in arrays]


def _sweep_back(st: Stages, L, U, upper, lower, K, start):
    """Backward sweep over the ``upper``/``lower`` rows (N, W masks), stages ``start`` … 0.

    Fills K (N+1, 2) in place (K[start + 1] must be known) and returns the stage found
    empty (−1 if none).
    """
    c, d, e = st.x_c, st.x_d, st.x_e
    su, (cu, du, eu) = _ragged(upper, c, d, e)
    sl, (cl, dl, el) = _ragged(lower, c, d, e)
    y_lo, y_hi, Ll, Ul = st.y_lo.tolist(), st.y_hi.tolist(), L.tolist(), U.tolist()
    lo, hi = float(K[start + 1, 0]), float(K[start + 1, 1])
    out = []
    fail = -1
    for i in range(start, -1, -1):
        if lo < y_lo[i]:
            lo = y_lo[i]
        if hi > y_hi[i]:
            hi = y_hi[i]
        top, bot = Ul[i], Ll[i]
        if lo > hi + TOL * (1.0 + abs(hi)):
            fail = i
            break
        for r in range(su[i], su[i + 1]):
            v = cu[r] + du[r] * lo + eu[r] * hi
            if v < top:
                top = v
        for r in range(sl[i], sl[i + 1]):
            v = cl[r] + dl[r] * lo + el[r] * hi
            if v > bot:
                bot = v
        if bot > top + TOL * (1.0 + abs(top)):
            fail = i
            break
        lo, hi = bot, (top if top > bot else bot)
        out.append((lo, hi))
    if out:
        K[np.arange(start, start - len(out), -1)] = out
    return fail


def controllable_sets(st: Stages, L, U, x_end):
    """Backward pass: K (N+1, 2), and the stage found empty (−1 if none).

    A stage's bound on x_i is the tightest of its rows evaluated at K_{i+1}. K_{i+1} lies
    in [a, b] = [L_{i+1}, U_{i+1}] ∩ [y_lo, y_hi], and a row's bound is linear in its
    ends, so a row that is looser than the static U_i (upper) or L_i (lower) at all three
    vertices (a, a), (a, b), (b, b) of a ≤ lo ≤ hi ≤ b never binds; one sweep runs over
    the others (one to three per stage).
    """
    n = len(L)
    K = np.full((n + 1, 2), np.nan)
    K[n] = x_end
    bad = np.flatnonzero(np.isnan(L) | np.isnan(U))
    if len(bad):  # a stage without any feasible (x_i, x_{i+1})
        return K, int(bad[-1])
    c, d, e = st.x_c, st.x_d, st.x_e
    a = np.maximum(np.append(L[1:], x_end), st.y_lo)[:, None]
    b = np.maximum(a, np.minimum(np.append(U[1:], x_end), st.y_hi)[:, None])
    v = np.stack([c + (d + e) * a, c + d * a + e * b, c + (d + e) * b])
    upper = st.valid & (st.P > 0) & (v.min(axis=0) < U[:, None])
    lower = st.valid & (st.P < 0) & (v.max(axis=0) > L[:, None])
    # lower bounds rarely bind (with limits of the form |·| ≤ α, x = 0 stays reachable):
    # sweep without them, keep the result if none is tighter at it (then it is exact)
    fail = _sweep_back(st, L, U, upper, np.zeros_like(lower), K, n - 1)
    if fail >= 0 or not lower.any():
        return K, fail
    lo = np.maximum(K[1:, :1], st.y_lo[:, None])
    hi = np.minimum(K[1:, 1:], st.y_hi[:, None])
    bound = np.max(np.where(lower, c + d * lo + e * hi, -BIG), axis=1)
    if np.all(bound <= K[:-1, 0] + TOL * (1.0 + np.abs(K[:-1, 0]))):
        return K, -1
    return K, _sweep_back(st, L, U, upper, lower, K, n - 1)


def forward_pass(st: Stages, lines, K, x_start):
    """Greedy forward pass: the largest x_{i+1} ∈ K_{i+1} reachable from x_i; (N+1,).

    The upper y-lines c + d x_i are linear in x_i ∈ K_i: a line above the cap
    min(hi_{i+1}, y_hi) at both ends of K_i never binds; one sweep runs over the others.
    """
    n = len(K) - 1
    _, _, c_hi, d_hi = lines
    c_hi, d_hi = c_hi[:, :-1], d_hi[:, :-1]
    cap = np.minimum(K[1:, 1], st.y_hi)
    low = np.minimum(c_hi + d_hi * K[:-1, :1], c_hi + d_hi * K[:-1, 1:])
    binds = st.valid & (st.Q > 0) & (low < cap[:, None])
    starts, (cs, ds) = _ragged(binds, c_hi, d_hi)
    cap_l, floor = cap.tolist(), K[1:, 0].tolist()
    x = [float(x_start)] + [0.0] * n
    xi = x[0]
    for i in range(n):
        y = cap_l[i]
        for r in range(starts[i], starts[i + 1]):
            v = cs[r] + ds[r] * xi
            if v < y:
                y = v
        xi = y if y > floor[i] else floor[i]  # below floor by rounding only (x_i ∈ K_i)
        x[i + 1] = xi
    return np.array(x)


def violation(ds, A, B, G, x):
    """Largest (A u + B x − G) / (|A u| + |B x| + |G|) over all rows, for a solution x."""
    u = (x[1:] - x[:-1]) / (2.0 * ds)
    lhs_u, lhs_x = A * u[:, None], B * x[:-1, None]
    scale = np.abs(lhs_u) + np.abs(lhs_x) + np.abs(G) + 1e-300
    return float(np.max((lhs_u + lhs_x - G) / scale, initial=0.0))


def solve_stages(ds, A, B, G, x_start=0.0, x_end=0.0) -> ReachResult:
    """Time-optimal x = ṡ² at N+1 gridpoints under per-stage rows A u + B x ≤ G.

    Parameters
    ----------
    ds : ndarray, shape (N,)
        Stage lengths Δ_i = s_{i+1} − s_i > 0.
    A, B, G : ndarray, shape (N, R)
        Rows of stage i in u_i = s̈ and x_i = ṡ²(s_i); x_{i+1} = x_i + 2 Δ_i u_i.
        Rows that do not apply to a stage can be all zero (A = B = G = 0).
    x_start, x_end : float
        ṡ² at the ends (0: at rest).

    Returns
    -------
    ReachResult
    """
    ds = np.asarray(ds, dtype=float)
    if ds.ndim != 1 or len(ds) < 1 or np.any(ds <= 0):
        raise ValueError("stage lengths must be positive")
    A, B, G = (np.asarray(m, dtype=float) for m in (A, B, G))
    st = prepare(ds, A, B, G)
    lines = _y_lines(st)
    L, U = static_bounds(st, lines)
    K, fail = controllable_sets(st, L, U, x_end)
    if fail >= 0:
        return ReachResult(None, K, f"no controllable velocity at stage {fail} of {len(ds)}")
    if not K[0, 0] - TOL * (1.0 + K[0, 0]) <= x_start <= K[0, 1] + TOL * (1.0 + K[0, 1]):
        return ReachResult(None, K, "the start velocity is not controllable")
    x0 = min(max(x_start, K[0, 0]), K[0, 1])
    x = forward_pass(st, lines, K, x0)
    worst = violation(ds, A, B, G, x)
    if not worst <= 1e-6:
        return ReachResult(None, K, f"rows violated by {worst:.1e} (numerical failure)")
    return ReachResult(np.maximum(x, 0.0), K)
