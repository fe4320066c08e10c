"""TOPP-RA timing of 9-DoF RobuTER/ULM paths: limits, optimality, exact base constraints."""

import numpy as np
import pytest
import toppra
import toppra.algorithm as algo

from wbmp.planning.timing.constraints import (
    BaseArmAccelerationConstraint,
    BaseArmVelocityConstraint,
)
from wbmp.planning.timing.path import build_path
from wbmp.planning.timing.reachability import solve_stages
from wbmp.planning.timing.stage_rows import toppra_rows
from wbmp.planning.timing.topp import (
    default_gridpoints,
    make_gridpoints,
    sample_trajectory,
    time_parameterise,
)
from wbmp.robot.diffdrive import arc_pose, base_commands, lateral_speed
from wbmp.robot.limits import RobotLimits

L, R = 0.28, 0.125
LIM = RobotLimits()
TOL = 1.02


def arc_knots(K=30, seg=0.3, start=(0.5, 0.5, 0.2)):
    """Exact arcs of smoothly varying curvature, arm moving along (as the optimiser returns)."""
    q = np.zeros((K, 9))
    q[0, :3] = start
    for k in range(1, K):
        q[k, :3] = arc_pose(q[k - 1, :3], seg, 0.25 * np.sin(k / 4))
        q[k, 3:] = q[k - 1, 3:] + np.array([0.05, -0.03, 0.02, 0.0, 0.04, -0.01])
    return q


def mixed_knots():
    """Straight drive, stop while the arm moves (repeated base knots), rotate in place,
    an exact duplicate knot, a reverse arc, θ crossing ±π."""
    rows = []
    pose = np.array([1.0, 1.0, 3.0])
    arm = np.zeros(6)
    for _ in range(5):  # straight
        pose = arc_pose(pose, 0.4, 0.0)
        rows.append([*pose, *arm])
    rows.append(rows[-1])  # exact duplicate
    for _ in range(4):  # base stopped, arm moving
        arm = arm + np.array([0.2, 0.1, -0.1, 0.0, 0.15, 0.3])
        rows.append([*pose, *arm])
    for _ in range(4):  # rotate in place across ±π
        pose = arc_pose(pose, 0.0, 0.3)
        rows.append([*pose[:2], np.arctan2(np.sin(pose[2]), np.cos(pose[2])), *arm])
    pose = np.array(rows[-1][:3])
    for _ in range(4):  # reverse arc
        pose = arc_pose(pose, -0.3, 0.1)
        rows.append([*pose, *arm])
    return np.array([[1.0, 1.0, 3.0, *np.zeros(6)]] + rows)


def straight_knots(theta, length=5.0, K=11):
    q = np.zeros((K, 9))
    d = np.linspace(0.0, length, K)
    q[:, 0], q[:, 1], q[:, 2] = d * np.cos(theta), d * np.sin(theta), theta
    return q


def fd_quantities(t, q):
    """Finite-difference speeds (at midpoints) and accelerations of a sampled trajectory."""
    dt = np.diff(t)
    qd = np.diff(q, axis=0) / dt[:, None]
    th = 0.5 * (q[1:, 2] + q[:-1, 2])
    v = np.cos(th) * qd[:, 0] + np.sin(th) * qd[:, 1]
    w = qd[:, 2]
    tm = 0.5 * (t[1:] + t[:-1])
    dtm = np.diff(tm)
    return {
        "v": v,
        "omega": w,
        "rim": np.abs(v) + L * np.abs(w),
        "arm_v": qd[:, 3:],
        "a": np.diff(v) / dtm,
        "alpha": np.diff(w) / dtm,
        "arm_a": np.diff(qd[:, 3:], axis=0) / dtm[:, None],
        "lat": -np.sin(th) * qd[:, 0] + np.cos(th) * qd[:, 1],
        "dt": dt,
    }


def assert_within_limits(res, lim=LIM):
    f = fd_quantities(res.t, res.q)
    assert np.max(np.abs(f["v"])) <= TOL * lim.base_speed
    assert np.max(np.abs(f["omega"])) <= TOL * lim.base_yaw_rate
    assert np.max(f["rim"]) <= TOL * lim.wheel_rim_speed
    assert np.all(np.abs(f["arm_v"]) <= TOL * np.array(lim.arm_speed))
    assert np.max(np.abs(f["a"])) <= TOL * lim.base_accel
    assert np.max(np.abs(f["alpha"])) <= TOL * lim.base_yaw_accel
    assert np.all(np.abs(f["arm_a"]) <= TOL * np.array(lim.arm_accel))
    return f


def limit_ratio(res, lim=LIM):
    """Per-sample max over all limits of |quantity| / bound, from the analytic q̇, q̈."""
    q, qd, qdd = res.q, res.qd, res.qdd
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    cmd = base_commands(q, qd, R, L)
    acc = c * qdd[:, 0] + s * qdd[:, 1] + qd[:, 2] * lateral_speed(q, qd)
    cols = [
        np.abs(cmd["v"]) / lim.base_speed,
        np.abs(cmd["omega"]) / lim.base_yaw_rate,
        np.abs(cmd["wheel_right"]) * R / lim.wheel_rim_speed,
        np.abs(cmd["wheel_left"]) * R / lim.wheel_rim_speed,
        np.abs(acc) / lim.base_accel,
        np.abs(qdd[:, 2]) / lim.base_yaw_accel,
    ]
    cols += list((np.abs(qd[:, 3:]) / np.array(lim.arm_speed)).T)
    cols += list((np.abs(qdd[:, 3:]) / np.array(lim.arm_accel)).T)
    return np.max(np.column_stack(cols), axis=1)


@pytest.fixture(scope="module")
def arc_result():
    return time_parameterise(arc_knots(), LIM, L, sample_dt=0.01)


@pytest.fixture(scope="module")
def mixed_result():
    return time_parameterise(mixed_knots(), LIM, L, sample_dt=0.01)


@pytest.mark.parametrize("which", ["arc_result", "mixed_result"])
def test_limits_start_and_sampling(which, request):
    res = request.getfixturevalue(which)
    assert res.ok and res.status == "solved", res.message
    knots = arc_knots() if which == "arc_result" else mixed_knots()
    np.testing.assert_array_equal(res.q[0], knots[0])
    assert res.t[0] == 0.0 and res.t[-1] == res.duration
    dt = np.diff(res.t)
    np.testing.assert_allclose(dt[:-1], 0.01, atol=1e-9)
    assert 0 < dt[-1] <= 0.01 + 1e-12
    np.testing.assert_array_equal(res.qd[0], 0.0)
    np.testing.assert_array_equal(res.qd[-1], 0.0)
    assert_within_limits(res)
    # end at the last knot (θ unwrapped may differ by 2π)
    end = knots[-1].copy()
    end[2] = res.q[-1, 2] + np.angle(np.exp(1j * (end[2] - res.q[-1, 2])))
    np.testing.assert_allclose(res.q[-1], end, atol=1e-9)


def test_repeated_knots_parameterisation():
    knots = mixed_knots()
    path = build_path(knots, L)
    assert len(path.knots) == len(knots) - 1  # the exact duplicate is gone
    assert np.all(np.diff(path.s_dense) > 0)
    assert np.all(np.diff(path.s_knots) >= 0)
    # chord-like parameter, not linspace: arm-only and rotate-only segments differ from drives
    seg = np.diff(np.unique(path.s_knots))
    assert seg.max() / seg.min() > 1.5


@pytest.mark.parametrize(
    "which, level, share", [("arc_result", 0.95, 0.9), ("mixed_result", 0.9, 0.8)]
)
def test_time_optimal(which, level, share, request):
    res = request.getfixturevalue(which)
    fine = time_parameterise(
        arc_knots() if which == "arc_result" else mixed_knots(),
        LIM,
        L,
        gridpoints=4 * res.gridpoints,
    )
    assert abs(res.duration - fine.duration) <= 0.05 * fine.duration
    # some limit is (nearly) active almost everywhere; the mixed path has full stops between
    # its motions (drive → arm only → turn → reverse) where the discretised optimum dips
    active = limit_ratio(res) >= level
    assert active.mean() >= share, active.mean()


def test_wheel_speeds_match_motion(arc_result):
    res = arc_result
    cmd = base_commands(res.q, res.qd, R, L)
    f = fd_quantities(res.t, res.q)
    wr = (f["v"] + L * f["omega"]) / R
    wl = (f["v"] - L * f["omega"]) / R
    scale = np.max(np.abs(cmd["wheel_right"]))
    mid = lambda a: 0.5 * (a[1:] + a[:-1])  # noqa: E731
    assert np.max(np.abs(mid(cmd["wheel_right"]) - wr)) <= 0.02 * scale
    assert np.max(np.abs(mid(cmd["wheel_left"]) - wl)) <= 0.02 * scale
    # wheel speeds in rad/s, within the rim limit
    assert np.max(np.abs(cmd["wheel_right"])) <= TOL * LIM.wheel_rim_speed / R


def test_lateral_slip_small_on_arc_paths(arc_result):
    # constant-curvature arc (R = 2 m, 90°) with arm motion, and the varying-curvature path
    K = 12
    q = np.zeros((K, 9))
    for k in range(1, K):
        q[k, :3] = arc_pose(q[k - 1, :3], 2.0 * (np.pi / 2) / (K - 1), (np.pi / 2) / (K - 1))
        q[k, 3:] = q[k - 1, 3:] + 0.05
    for res in (time_parameterise(q, LIM, L), arc_result):
        assert res.ok
        slip = np.sum(np.abs(lateral_speed(res.q, res.qd))[:-1] * np.diff(res.t))
        assert slip <= 0.01, slip
        assert res.lateral_slip_m == pytest.approx(slip, abs=1e-3)
        assert res.message == ""
        assert res.max_lateral_speed <= 0.01


def _box_duration_and_speed(knots, box):
    """TOPP-RA with a per-axis box |ẋ|, |ẏ| ≤ box instead of the exact forward-speed rows."""
    path = build_path(knots, L)
    vlim = np.array([box, box, LIM.base_yaw_rate, *LIM.arm_speed])
    cons = [
        toppra.constraint.JointVelocityConstraint(vlim),
        BaseArmAccelerationConstraint(LIM, margin=0.99),
    ]
    ss = np.linspace(0, path.s_end, 300)
    _, sd, _ = algo.TOPPRA(
        cons, path.spline, gridpoints=ss, solver_wrapper="seidel"
    ).compute_parameterization(0.0, 0.0)
    t, q, qd, _ = sample_trajectory(path, ss, sd, 0.01)
    return t[-1], np.max(np.abs(base_commands(q, qd, R, L)["v"]))


def test_exact_forward_speed_vs_axis_box():
    diag = straight_knots(np.pi / 4)
    exact = time_parameterise(diag, LIM, L)
    assert exact.ok
    v_exact = np.max(np.abs(base_commands(exact.q, exact.qd, R, L)["v"]))
    assert 0.97 <= v_exact <= 1.0 + 1e-9
    # box |ẋ|,|ẏ| ≤ 1 on a 45° drive: forward speed reaches √2 (unsafe)
    _, v_box = _box_duration_and_speed(diag, 1.0)
    assert v_box >= 1.35
    # the box that is safe for every heading (1/√2) is ≥ 30 % slower on an axis-aligned drive
    axis = straight_knots(0.0)
    t_exact = time_parameterise(axis, LIM, L).duration
    t_box, v_box = _box_duration_and_speed(axis, 1.0 / np.sqrt(2))
    assert v_box <= 0.71
    assert t_box >= 1.3 * t_exact, (t_box, t_exact)


class _MustKeepMoving(toppra.constraint.linear_constraint.LinearConstraint):
    """A contradictory requirement (ṡ² ≥ 1 everywhere) for a rest-to-rest motion."""

    def __init__(self):
        super().__init__()
        self.dof = 9

    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        xb = np.column_stack([np.ones(len(gridpoints)), np.full(len(gridpoints), 1e6)])
        return None, None, None, None, None, None, xb


def test_infeasible_is_a_status_not_none():
    res = time_parameterise(arc_knots(6), LIM, L, extra_constraints=[_MustKeepMoving()])
    assert not res.ok and res.status == "infeasible"
    assert res.message
    assert res.q.shape == (0, 9) and res.t.shape == (0,)
    assert res.s_knots.shape == (6,)


def test_zero_motion_and_sideways_paths():
    still = time_parameterise(np.zeros((3, 9)), LIM, L)
    assert still.ok and still.duration == 0.0 and still.q.shape == (1, 9)
    # a knot pair that slides sideways (an optimiser failure) is timed but flagged
    side = np.zeros((2, 9))
    side[1, 1] = 1.0
    res = time_parameterise(side, LIM, L)
    assert res.ok and "not non-holonomic" in res.message
    assert res.max_lateral_speed <= TOL * LIM.base_speed
    assert res.lateral_slip_m == pytest.approx(1.0, abs=0.02)


# --- the NumPy reachability backend against toppra, closed-form optima and FD ---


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


def test_hermite_eval_all_matches_scipy():
    path = build_path(mixed_knots(), L)
    s = np.concatenate([np.linspace(0.0, path.s_end, 2001), path.s_dense])
    for order, got in enumerate(path.spline.eval_all(s)):
        np.testing.assert_allclose(got, path.spline(s, order), rtol=0, atol=1e-12)


def test_sharp_last_turn_keeps_the_slip_bound():
    """Exact arcs ending in a sharp turn in a short segment (as an optimiser returns near a
    goal): the wider heading bump there keeps the sideways slip under the 1 cm bound."""
    q = np.zeros((12, 9))
    for k in range(1, 12):
        last = k == 11
        q[k, :3] = arc_pose(q[k - 1, :3], 0.15 if last else 0.2, -0.5 if last else 0.02)
    res = time_parameterise(q, LIM, L)
    assert res.ok and res.lateral_slip_m <= 0.005, res.lateral_slip_m
    slip = np.sum(np.abs(lateral_speed(res.q, res.qd))[:-1] * np.diff(res.t))
    assert slip == pytest.approx(res.lateral_slip_m, abs=1e-3)
