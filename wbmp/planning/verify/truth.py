"""After planning: how the motion fares against the ground-truth obstacles (docs/design.md §3).

The planner decides everything from the map it perceived (occupancy, SDF,
costmap) and its own self-collision model, never from ``world.primitives``:
a real robot has only its map. When a problem also gives the true obstacles,
this module measures the accepted motion against them *afterwards* and
reports it in the solution:

* ``metrics.min_clearance_truth_m``: smallest distance (m) between the URDF
  collision geometry and the true primitives over the densely resampled motion;
* ``metrics.map_missed_obstacle_m`` and a line in ``Solution.warnings`` when
  the motion enters a true obstacle (the map missed it by that depth, m).

The status stays ``solved`` (the planner did what its map allowed); ``wbmp
solve`` prints the warning and ``wbmp bench`` counts such a result as a failure.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from wbmp.planning.verify.coal_check import MotionVerifier

#: penetration (m) of a true obstacle below which the motion counts as touching, not entering
TRUTH_TOLERANCE = 1e-3


@dataclass(frozen=True)
class TruthReport:
    """Result of :func:`truth_report`.

    Attributes
    ----------
    min_clearance : float
        Smallest distance (m) to a true primitive (capped at 0.5 m; negative inside one).
    missed_by : float
        Depth (m, >= 0) by which the motion enters a true obstacle; 0 when clear.
    n_samples : int
        Configurations checked.
    time_s : float
    """

    min_clearance: float
    missed_by: float
    n_samples: int
    time_s: float

    @property
    def warning(self) -> str:
        """The user-facing warning ("" when the motion is clear of the true obstacles)."""
        if self.missed_by <= 0.0:
            return ""
        return (
            f"the map missed a true obstacle: the motion enters it by "
            f"{self.missed_by * 1000:.0f} mm (planned on the map only)"
        )


def truth_verifier(world, robot) -> MotionVerifier | None:
    """A verifier of the true primitives alone (no map); None without any.

    Built anew on each call; :meth:`wbmp.planning.index.WorldIndex.truth_verifier` keeps
    one per world.
    """
    prims = list(getattr(world, "primitives", None) or [])
    if not prims:
        return None
    g = world.grid
    empty = np.zeros((1, 1, 1), bool)  # no map: only the primitives are measured
    return MotionVerifier(robot, empty, g.origin, g.resolution, prims, check_self=False)


def truth_report(
    world, robot, Q, max_step: float = 0.02, samples=None, verifier=None
) -> TruthReport | None:
    """Measure the motion through Q (M, 9) against the true primitives; None without any.

    ``max_step`` (m): largest travel of any robot point between checked samples;
    ``samples`` (S, 9), optional: Q already resampled at ``max_step`` (the planner's
    verification samples), reused instead of resampling again; ``verifier``: the
    world's :func:`truth_verifier` when the caller keeps one.
    """
    if verifier is None:
        verifier = truth_verifier(world, robot)
    if verifier is None:
        return None
    t0 = time.perf_counter()
    rep = verifier.verify(
        np.asarray(Q, float), max_step=max_step, tolerance=TRUTH_TOLERANCE, samples=samples
    )
    d = float(rep.min_clearance_truth)
    missed = -d if d < -TRUTH_TOLERANCE else 0.0
    return TruthReport(d, missed, rep.n_samples, time.perf_counter() - t0)


def add_truth_report(
    solution, world, robot, max_step: float = 0.02, verifier=None
) -> TruthReport | None:
    """Measure a solved ``solution``'s trajectory against the truth and record it in place.

    Sets ``metrics.min_clearance_truth_m``, lowers ``metrics.min_clearance_m`` to it
    when smaller (docs/design.md §4: map and ground truth), and on contact sets
    ``metrics.map_missed_obstacle_m`` and appends the warning to ``solution.warnings``.
    The check's time goes to ``timing_s.extra["truth_report"]`` (not in ``total``).
    ``verifier``: the world's :func:`truth_verifier` when the caller keeps one.
    """
    if not solution.success:
        return None
    Q = solution.trajectory.q
    # the planner's verification samples of this very motion (see finish_motion)
    seen = solution.verified
    samples = seen.samples if seen is not None and seen.q is Q and seen.step == max_step else None
    rep = truth_report(world, robot, Q, max_step, samples=samples, verifier=verifier)
    if rep is None:
        return None
    m = solution.metrics
    m.extra["min_clearance_truth_m"] = rep.min_clearance
    if m.min_clearance_m is None or rep.min_clearance < m.min_clearance_m:
        m.min_clearance_m = rep.min_clearance
    if rep.missed_by > 0.0:
        m.extra["map_missed_obstacle_m"] = rep.missed_by
        solution.warnings.append(rep.warning)
    solution.timing_s.extra["truth_report"] = rep.time_s
    return rep
