"""The NumPy reachability TOPP-RA against toppra, closed-form optima and finite differences."""

import numpy as np
import pytest
import toppra.algorithm as algo
from test_timing import LIM, L, arc_knots, fd_quantities, limit_ratio, mixed_knots

from wbmp.planning.timing.constraints import (
    BaseArmAccelerationConstraint,
    BaseArmVelocityConstraint,
)
from wbmp.planning.timing.path import build_path
from wbmp.planning.timing.reach import solve_stages
from wbmp.planning.timing.stage_rows import toppra_rows
from wbmp.planning.timing.topp import default_gridpoints, make_gridpoints, time_parameterise


def _duration(ss, x):
    sd = np.sqrt(np.maximum(x, 0.0))
    return float(np.sum(2.0 * np.diff(ss) / (sd[:-1] + sd[1:])))


def _random_knots(seed):
    """Arcs of random curvature with the arm moving and reversing."""
    rng = np.random.default_rng(seed)
    q = arc_knots(K=25)
    q[:, 3:] = np.cumsum(rng.normal(0.0, 0.06, (25, 6)), axis=0)
    return q


@pytest.mark.parametrize("knots", [arc_knots(), mixed_knots(), _random_knots(1), _random_knots(2)])
def test_same_answer_as_toppra_on_the_same_constraints(knots):
    """toppra's seidel LPs and the closed-form stage LPs on identical rows: same ṡ."""
    path = build_path(knots, L)
    ss = make_gridpoints(path, default_gridpoints(path))
    cons = [BaseArmVelocityConstraint(LIM, L, 0.99), BaseArmAccelerationConstraint(LIM, 0.99)]
    inst = algo.TOPPRA(cons, path.spline, gridpoints=ss, solver_wrapper="seidel")
    _, sd_toppra, _ = inst.compute_parameterization(0.0, 0.0)
    assert sd_toppra is not None
    res = solve_stages(np.diff(ss), *toppra_rows(cons, path.spline, ss))
    assert res.ok, res.message
    scale = sd_toppra.max()
    assert np.max(np.abs(np.sqrt(res.x) - sd_toppra)) <= 1e-4 * scale
    assert _duration(ss, res.x) == pytest.approx(_duration(ss, sd_toppra**2), rel=1e-5)
    # the controllable sets contain the answer, and K_N is the rest state
    assert np.all(res.x <= res.K[:, 1] + 1e-9) and res.K[-1, 1] == 0.0


def test_trapezoid_is_the_closed_form_optimum():
    """A straight 4 m drive, |s̈| ≤ 0.5, ṡ ≤ 1: accelerate 1 m, cruise 2 m, brake 1 m: 6 s."""
    ss = np.linspace(0.0, 4.0, 41)
    n = len(ss) - 1
    ds = np.diff(ss)
    A = np.column_stack([np.zeros(n), 2 * ds, np.ones(n), -np.ones(n)])  # x_i, x_i+1, ±u
    B = np.column_stack([np.ones(n), np.ones(n), np.zeros(n), np.zeros(n)])
    G = np.column_stack([np.ones(n), np.ones(n), 0.5 * np.ones(n), 0.5 * np.ones(n)])
    res = solve_stages(ds, A, B, G)
    assert res.ok
    assert _duration(ss, res.x) == pytest.approx(6.0, abs=1e-9)
    np.testing.assert_allclose(res.x[:11], 2 * 0.5 * ss[:11], atol=1e-12)  # ṡ² = 2 a s
    # a rest-to-rest motion that must keep ṡ² ≥ 2 somewhere cannot brake in time
    G_bad = G.copy()
    A_bad = np.column_stack([A, np.zeros(n)])
    B_bad = np.column_stack([B, -np.ones(n)])
    G_bad = np.column_stack([G, np.where(np.arange(n) == 30, -2.0, 0.0)])
    bad = solve_stages(ds, A_bad, B_bad, G_bad)
    assert not bad.ok and "stage" in bad.message


@pytest.mark.parametrize("knots", [arc_knots(), mixed_knots(), _random_knots(3)])
def test_limits_hold_inside_stages_and_motion_time(knots):
    """The default (reach) backend: every limit holds at the 10 ms samples, analytically and
    by finite differences of the positions; motion time within 1 % of toppra's."""
    res = time_parameterise(knots, LIM, L)
    ref = time_parameterise(knots, LIM, L, backend="toppra")
    assert res.ok and ref.ok
    assert limit_ratio(res).max() <= 1.0 + 1e-6
    f = fd_quantities(res.t, res.q)
    assert np.max(np.abs(f["v"])) <= 1.01 * LIM.base_speed
    assert np.max(f["rim"]) <= 1.01 * LIM.wheel_rim_speed
    assert np.max(np.abs(f["alpha"])) <= 1.01 * LIM.base_yaw_accel
    assert np.all(np.abs(f["arm_a"]) <= 1.01 * np.array(LIM.arm_accel))
    assert res.duration <= 1.01 * ref.duration
    # toppra's fixed-grid answer may exceed a limit between gridpoints: reach is the
    # feasible one, so it cannot be much faster either
    assert res.duration >= 0.97 * ref.duration


def test_unknown_backend_is_an_input_error():
    from wbmp.errors import InputError

    with pytest.raises(InputError, match="backend"):
        time_parameterise(arc_knots(6), LIM, L, backend="nope")
