"""How many optimiser knots a motion gets: by route length and arm travel, from a small set.

A fixed 40 knots spaces a 12 m drive 0.3 m apart (the optimiser crawls and the
path between knots cuts corners); too many knots on a short reach only cost time.
The count is the smallest of :data:`KNOT_COUNTS` that keeps the spacing at most
:data:`BASE_SPACING` m of base travel (turns weighted by the half-track) and
:data:`ARM_SPACING` rad of the largest arm joint's travel. The set is small so
that the compiled optimiser (one NLP per knot count, built once per process) is
reused across problems.
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.timing.path import segment_arcs
from wbmp.robot.diffdrive import arc_pose

#: knot counts the planner uses (the NLP is built once per count and process). The cost
#: of an IPOPT iteration is close to linear in the knots and the iteration count does not
#: grow with fewer (docs/optimiser.md, "Fewer knots"); 20 and 30 were added after
#: ``wbmp bench problems/bench --planners wbmp`` (the dev split), run back to back on the
#: same machine: planning median 0.137 -> 0.101 s, p95 0.180 -> 0.165 s, 30/30 judged
#: solved both, motion time median 5.42 -> 5.27 s, smallest clearance 80 -> 83 mm
#: (a count of 24 as well changed nothing)
KNOT_COUNTS = (20, 30, 40, 60, 80)
#: base travel (m) and arm joint travel (rad) per knot interval. 0.25 / 0.15 instead of
#: 0.2 / 0.1 after the dev split (problems/bench, 30 plans, 3 repeats in one process, the
#: settings alternated): planning median 0.069 -> 0.062 s, p95 0.147 -> 0.085 s, 30/30
#: both, motion time summed 153.3 -> 152.5 s, median clearance 83.4 mm both. 0.3 / 0.2
#: (0.054 s) made a dev changing-room run (dyn_1_014, one replan) slide 0.010 m sideways
#: in all, the judge's limit (each motion's own limit is the same 0.01 m); a contact
#: between knots is optimised again on more knots
#: (:func:`wbmp.planning.pipeline.denser_knots`)
BASE_SPACING = 0.25
ARM_SPACING = 0.15
#: m of base travel per rad of turning in place
TURN_WEIGHT = 0.3


def route_length(route) -> float:
    """Arc length plus ``TURN_WEIGHT`` × turning of base poses (M, 3), m."""
    r = np.asarray(route, float)
    if len(r) < 2:
        return 0.0
    d = np.diff(r, axis=0)
    th = np.diff(np.unwrap(r[:, 2]))
    return float(np.sum(np.hypot(d[:, 0], d[:, 1])) + TURN_WEIGHT * np.sum(np.abs(th)))


def knots_for(route, arm_travel: float) -> int:
    """Knot count (one of :data:`KNOT_COUNTS`) for base poses ``route`` (M, 3) and
    the largest arm joint travel ``arm_travel`` (rad)."""
    need = max(route_length(route) / BASE_SPACING, float(arm_travel) / ARM_SPACING) + 1
    for n in KNOT_COUNTS:
        if n >= need:
            return n
    return KNOT_COUNTS[-1]


def route_pieces(route) -> list:
    """Index ranges [(i0, i1)] of the route's pieces: turns in place, straights, arcs.

    A new piece starts where the motion changes kind (turning only, driving
    straight, or an arc), direction (forward / backward) or curvature.
    """
    d = np.diff(route, axis=0)
    ds = np.hypot(d[:, 0], d[:, 1])
    heading = np.cos(route[:-1, 2]) * d[:, 0] + np.sin(route[:-1, 2]) * d[:, 1]
    sign = np.sign(np.where(ds < 1e-9, 0.0, heading))
    kind = np.where(ds < 1e-9, 0, np.where(np.abs(d[:, 2]) < 1e-9, 1, 2))
    curv = np.where(ds < 1e-9, 0.0, d[:, 2] / np.maximum(ds, 1e-12))
    change = (kind[1:] != kind[:-1]) | (sign[1:] != sign[:-1])
    change |= (kind[1:] == 2) & (np.abs(curv[1:] - curv[:-1]) > 1e-3)
    cuts = np.r_[0, np.flatnonzero(change) + 1, len(d)]
    return [(int(a), int(b)) for a, b in zip(cuts[:-1], cuts[1:], strict=True) if b > a]


def piecewise_knots(route, n_knots: int):
    """Knots (n_knots, 3) on a base route (M, 3) with a knot at every piece boundary.

    Each interval between knots then lies within one turn, straight or arc, so the
    seed meets the differential drive's arc condition exactly. Intervals are shared
    among the pieces in proportion to their length (:func:`route_length`), at least
    one each (largest remainders). None when the route has more pieces than
    intervals.
    """
    r = np.asarray(route, float).copy()
    r[:, 2] = np.unwrap(r[:, 2])
    pieces = route_pieces(r)
    m = n_knots - 1
    if not pieces or len(pieces) > m:
        return None
    w = np.array([max(route_length(r[a : b + 1]), 1e-6) for a, b in pieces])
    share = w / w.sum() * (m - len(pieces))
    alloc = 1 + np.floor(share).astype(int)
    rest = m - alloc.sum()
    alloc[np.argsort(-(share - np.floor(share)))[:rest]] += 1
    out = [r[:1]]
    for (a, b), k in zip(pieces, alloc, strict=True):
        out.append(piece_knots(r[a : b + 1], k))
    return np.vstack(out)


def piece_knots(seg, k: int) -> np.ndarray:
    """The ``k`` knots (k, 3) after the first pose of one piece ``seg`` (M, 3) of a route,
    evenly spaced in its :func:`route_length` (the last at its end)."""
    dd = np.diff(seg, axis=0)
    s = np.r_[0.0, np.cumsum(np.hypot(dd[:, 0], dd[:, 1]) + TURN_WEIGHT * np.abs(dd[:, 2]))]
    t = np.linspace(0.0, s[-1], k + 1)[1:]
    return np.column_stack([np.interp(t, s, seg[:, i]) for i in range(3)])


def resample_arcs(Q, n: int) -> np.ndarray:
    """``n`` configurations (n, 9) along the knots ``Q`` (K, 9, θ unwrapped), ends kept,
    evenly spaced in base travel (turns weighted by :data:`TURN_WEIGHT`) plus the
    largest arm joint's travel.

    Each interval is taken as the drive between its knots
    (:func:`wbmp.planning.timing.path.segment_arcs`: a circular arc, forwards or
    backwards, the arm moving linearly), so the new knots lie on that drive
    (:func:`wbmp.robot.diffdrive.arc_pose`) and every new interval within one old one is
    again an exact arc.
    """
    Q = np.asarray(Q, float)
    d = np.diff(Q, axis=0)
    L, dth, _ = segment_arcs(Q)
    w = np.hypot(d[:, 0], d[:, 1]) + TURN_WEIGHT * np.abs(dth) + np.abs(d[:, 3:]).max(axis=1)
    s = np.r_[0.0, np.cumsum(w)]
    if s[-1] <= 1e-12:
        return np.repeat(Q[:1], n, axis=0)
    u = np.linspace(0.0, s[-1], n)
    k = np.clip(np.searchsorted(s, u, side="right") - 1, 0, len(w) - 1)
    f = np.clip((u - s[k]) / np.where(w[k] > 0, w[k], 1.0), 0.0, 1.0)
    out = Q[k] + f[:, None] * d[k]
    out[:, :3] = arc_pose(Q[k, :3].T, f * L[k], f * dth[k]).T
    out[0], out[-1] = Q[0], Q[-1]
    return out
