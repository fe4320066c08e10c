"""Execution check: Kanayama tracking from quantised encoder odometry with seeded slip."""

import numpy as np
import pytest

from wbmp.planning.execute.tracking import (
    DriveParams,
    ExecutionReport,
    KanayamaGains,
    NoiseModel,
    kanayama_control,
    simulate_execution,
)
from wbmp.planning.timing.topp import time_parameterise
from wbmp.robot.diffdrive import arc_pose
from wbmp.robot.limits import RobotLimits

L = 0.28


def tool_position(q):
    """A stand-in planar-ish arm FK (m): shoulder 0.3 m ahead of the axle, 0.6–0.9 m reach."""
    x, y, th = q[:3]
    reach = 0.6 + 0.3 * np.cos(q[4])
    a = th + q[3]
    return np.array(
        [
            x + 0.3 * np.cos(th) + reach * np.cos(a),
            y + 0.3 * np.sin(th) + reach * np.sin(a),
            0.8 + 0.3 * np.sin(q[4]),
        ]
    )


def route_knots():
    """≈ 6 m of arcs (as an office route), then the arm reaches while the base waits,
    then a short reverse arc."""
    q = [np.zeros(9)]
    for k in range(1, 21):
        nxt = np.zeros(9)
        nxt[:3] = arc_pose(q[-1][:3], 0.3, 0.25 * np.sin(k / 4))
        nxt[3:] = q[-1][3:] + 0.01
        q.append(nxt)
    for _ in range(3):
        nxt = q[-1].copy()
        nxt[3:] += np.array([0.2, -0.15, 0.1, 0.0, 0.2, 0.1])
        q.append(nxt)
    for _ in range(3):
        nxt = q[-1].copy()
        nxt[:3] = arc_pose(q[-1][:3], -0.2, 0.1)
        q.append(nxt)
    return np.array(q)


@pytest.fixture(scope="module")
def timed():
    res = time_parameterise(route_knots(), RobotLimits(), L)
    assert res.ok
    return res


def test_noise_free_tracking_is_exact_up_to_quantisation(timed):
    quiet = NoiseModel(cmd_noise_std=0.0, slip_std=0.0, diff_slip_std=0.0)
    rep = simulate_execution(timed, DriveParams(), noise=quiet, tool_position=tool_position)
    assert rep.ok, rep.message
    assert rep.max_base_error_m < 2e-3  # 0.39 mm per encoder count
    assert rep.final_tool_error_m < 2e-3


@pytest.mark.parametrize("seed", range(5))
def test_default_noise_passes(timed, seed):
    rep = simulate_execution(timed, DriveParams(), seed=seed, tool_position=tool_position)
    assert isinstance(rep, ExecutionReport)
    assert rep.ok, rep.message
    assert rep.max_base_error_m <= 0.05
    assert rep.final_tool_error_m <= 0.01
    assert 0 < rep.rms_base_error_m <= rep.max_base_error_m
    # the error is (almost all) unobservable odometry drift, not controller lag
    assert rep.max_odometry_drift_m == pytest.approx(rep.max_base_error_m, abs=3e-3)
    assert rep.true_pose.shape == rep.ref_pose.shape == rep.odom_pose.shape


def test_seeded_runs_are_reproducible(timed):
    a = simulate_execution(timed, seed=3, tool_position=tool_position)
    b = simulate_execution(timed, seed=3, tool_position=tool_position)
    assert a.max_base_error_m == b.max_base_error_m


def test_large_noise_fails_loudly(timed, caplog):
    rough = NoiseModel(cmd_noise_std=0.05, slip_std=0.05, diff_slip_std=0.02, bias_std=0.02)
    with caplog.at_level("WARNING", logger="wbmp"):
        rep = simulate_execution(timed, DriveParams(), noise=rough, tool_position=tool_position)
    assert not rep.ok
    assert rep.max_base_error_m > rep.base_tolerance_m or rep.final_tool_error_m > 0.01
    assert "FAILED" in rep.message and "odometry drift" in rep.message
    assert "FAILED" in caplog.text


def test_infeasible_timing_is_reported_not_crashed():
    class Failed:
        ok, status, t, q = False, "infeasible", np.zeros(0), np.zeros((0, 9))

    rep = simulate_execution(Failed(), tool_position=tool_position)
    assert not rep.ok and "infeasible" in rep.message


def test_kanayama_reversing_is_stable():
    """Heading error shrinks when tracking a reverse motion (|v_r| in the heading term)."""
    pose = np.array([0.0, 0.0, 0.1])
    ref = np.array([0.0, 0.0, 0.0])
    dt, v_r = 0.01, -0.5
    for _ in range(300):
        v, w = kanayama_control(ref, pose, v_r, 0.0, KanayamaGains())
        pose = arc_pose(pose, v * dt, w * dt)
        ref = arc_pose(ref, v_r * dt, 0.0)
    assert abs(pose[2] - ref[2]) < 0.01
    assert np.linalg.norm(pose[:2] - ref[:2]) < 0.01


def test_with_the_robot_model_fk():
    """Same check with the real RobuTER/ULM model (pinocchio FK of ulm_tool, robot limits)."""
    from wbmp.robot import load_robot

    robot = load_robot("robuter_ulm")
    knots = route_knots()
    knots[:, 3:] += robot.q_home_arm
    res = time_parameterise(knots, robot.limits, robot.half_track)
    rep = simulate_execution(res, robot, seed=0)
    assert rep.ok, rep.message
    assert rep.final_tool_error_m <= 0.01 and rep.max_base_error_m <= 0.05
