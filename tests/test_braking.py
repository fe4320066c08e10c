"""``brake_along``: the stop along a planned motion, against the row-wise reference.

The reference below is the straightforward NumPy version (one interpolation of the
whole rows per bisection step); the run's version does the same IEEE operations on
Python floats, so the stops must be equal bit for bit. The motion is a real plan
(problems/dynamic/box_dropped.yaml, real pinocchio / IPOPT / TOPP-RA).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.planning.planner import Planner
from wbmp.problem import load_problem
from wbmp.run.braking import brake_along

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"


def _interp(t, arr, s):
    i = int(np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2))
    w = float(np.clip((s - t[i]) / (t[i + 1] - t[i]), 0.0, 1.0))
    return (1 - w) * arr[i] + w * arr[i + 1]


def _step(t, g, amax, s, sd, dt, iters=12):
    g0 = _interp(t, g, s) * sd

    def advance(sdd):
        sd1 = max(sd + sdd * dt, 0.0)
        return min(s + 0.5 * (sd + sd1) * dt, float(t[-1])), sd1

    def ok(sdd):
        s1, sd1 = advance(sdd)
        return bool(np.all(np.abs(_interp(t, g, s1) * sd1 - g0) <= amax * dt + 1e-12))

    lo, hi = -sd / dt, 0.0
    if ok(lo):
        return advance(lo)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return advance(hi)


def reference_brake(traj, i0, limits, dt):
    """The row-wise stop: (q, qd, v, omega, sdot) of the original implementation."""
    t = np.asarray(traj.t, float)
    v, w = np.asarray(traj.base_cmd.v, float), np.asarray(traj.base_cmd.omega, float)
    g = np.column_stack([v, w, traj.qd[:, 3:]])
    amax = np.array([limits.base_accel, limits.base_yaw_accel, *limits.arm_accel], float)
    full = np.column_stack([traj.q, traj.qd, traj.qdd, v, w])
    s, sd, rows, sdots = float(t[i0]), 1.0, [], []
    while True:
        rows.append(_interp(t, full, s))
        sdots.append(sd)
        if sd <= 0.0 or s >= t[-1]:
            break
        s, sd = _step(t, g, amax, s, sd, dt)
    R, sdot = np.array(rows), np.array(sdots)
    return R[:, :9], R[:, 9:18] * sdot[:, None], R[:, 27] * sdot, R[:, 28] * sdot, sdot


@pytest.fixture(scope="module")
def planned():
    problem = load_problem(DYN / "box_dropped.yaml")
    planner = Planner()
    sol = planner.plan(problem)
    assert sol.success
    robot = planner.robot_for(problem)
    return sol.trajectory, problem.options.limits.apply(robot.limits), robot, problem


def test_the_stop_equals_the_row_wise_reference_bit_for_bit(planned):
    traj, limits, _, problem = planned
    dt = float(problem.options.sample_dt)
    n = len(traj.t)
    for i0 in sorted({0, 1, n // 5, n // 3, n // 2, 2 * n // 3, n - 30, n - 2}):
        got = brake_along(traj, i0, limits, dt)
        q, qd, v, om, sdot = reference_brake(traj, i0, limits, dt)
        assert len(got["q"]) == len(q) >= 1
        for name, ref in (("q", q), ("qd", qd), ("v", v), ("omega", om), ("sdot", sdot)):
            assert np.array_equal(got[name], ref), (i0, name)


def test_a_stop_from_speed_ends_at_rest_within_the_limits(planned):
    traj, limits, _, problem = planned
    dt = float(problem.options.sample_dt)
    i0 = int(np.argmax(np.abs(traj.base_cmd.v)))  # the fastest sample of the drive
    assert abs(traj.base_cmd.v[i0]) > 0.1
    stop = brake_along(traj, i0, limits, dt)
    assert np.array_equal(stop["q"][0], traj.q[i0]) and stop["sdot"][-1] == 0.0
    assert np.abs(stop["qd"][-1]).max() == 0.0
    # the speed changes between samples stay within the acceleration limits
    assert np.abs(np.diff(stop["v"])).max() <= limits.base_accel * dt + 1e-9
    assert np.abs(np.diff(stop["omega"])).max() <= limits.base_yaw_accel * dt + 1e-9
    arm = np.abs(np.diff(stop["qd"][:, 3:], axis=0))
    assert (arm <= np.asarray(limits.arm_accel) * dt + 1e-9).all()
    # and it stops no later than the slowest speed needs at its limit, plus the bisection's slack
    need = abs(traj.base_cmd.v[i0]) / limits.base_accel
    assert (len(stop["q"]) - 1) * dt <= 1.5 * need + 0.1
    # the path speed only falls (the stop follows the old path forwards, never back)
    assert (np.diff(stop["sdot"]) <= 0.0).all() and (stop["sdot"] >= 0.0).all()
