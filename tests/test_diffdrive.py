"""Differential-drive kinematics and encoder odometry (thesis eq. 2.7–2.10, Table 3.4)."""

import numpy as np
import pytest

from wbmp.robot import diffdrive as dd

R, L = 0.125, 0.28


def test_wheel_twist_round_trip():
    rng = np.random.default_rng(0)
    wr, wl = rng.uniform(-9.6, 9.6, (2, 100))
    v, om = dd.wheels_to_twist(wr, wl, R, L)
    wr2, wl2 = dd.twist_to_wheels(v, om, R, L)
    np.testing.assert_allclose(wr2, wr, atol=1e-12)
    np.testing.assert_allclose(wl2, wl, atol=1e-12)
    # eq. 2.7: V = r(φr+φl)/2, ω = r(φr−φl)/(2l); right faster turns left
    v, om = dd.wheels_to_twist(2.0, 1.0, R, L)
    assert v == pytest.approx(R * 1.5)
    assert om == pytest.approx(R * 1.0 / (2 * L))
    assert om > 0


def test_base_commands_match_twist():
    th = np.array([0.0, 0.7, -2.0])
    v = np.array([0.5, -0.3, 1.0])
    om = np.array([0.2, 0.0, -1.0])
    q = np.zeros((3, 9))
    q[:, 2] = th
    qd = np.zeros((3, 9))
    qd[:, 0] = v * np.cos(th)
    qd[:, 1] = v * np.sin(th)
    qd[:, 2] = om
    cmd = dd.base_commands(q, qd, R, L)
    np.testing.assert_allclose(cmd["v"], v, atol=1e-12)
    np.testing.assert_allclose(cmd["omega"], om, atol=1e-12)
    np.testing.assert_allclose(cmd["wheel_right"], (v + L * om) / R)
    np.testing.assert_allclose(cmd["wheel_left"], (v - L * om) / R)
    np.testing.assert_allclose(dd.lateral_speed(q, qd), 0.0, atol=1e-12)


def test_counts_per_rev_assumption():
    assert dd.COUNTS_PER_REV == 2000  # 500 lines (Table 3.4) × 4 quadrature
    assert dd.ticks_to_distance(2000, R) == pytest.approx(2 * np.pi * R)


def _exact_arc(pose0, v, om, t):
    """Closed-form pose on a constant (v, ω) motion, written independently of the module."""
    x0, y0, th0 = pose0
    if abs(om) < 1e-12:
        return np.array([x0 + v * t * np.cos(th0), y0 + v * t * np.sin(th0), th0])
    rad = v / om
    th = th0 + om * t
    return np.array(
        [x0 + rad * (np.sin(th) - np.sin(th0)), y0 - rad * (np.cos(th) - np.cos(th0)), th]
    )


@pytest.mark.parametrize(
    "v, om, duration",
    [(0.8, 0.0, 5.0), (0.6, 0.4, 6.0), (-0.5, 0.3, 4.0), (0.0, 0.8, 3.0)],
    ids=["straight", "arc", "reverse_arc", "turn_in_place"],
)
def test_odometry_from_synthetic_ticks(v, om, duration):
    dt = 0.01
    n = int(round(duration / dt))
    pose0 = np.array([1.0, -2.0, 0.3])
    tr, tl = dd.ticks_for_twist(np.full(n, v), np.full(n, om), dt, R, L)
    poses = dd.integrate_ticks(pose0, tr, tl, R, L)
    exact = _exact_arc(pose0, v, om, duration)
    assert np.linalg.norm(poses[-1, :2] - exact[:2]) < 1e-3
    assert abs(poses[-1, 2] - exact[2]) < 1e-3
    # intermediate samples too
    mid = _exact_arc(pose0, v, om, duration / 2)
    assert np.linalg.norm(poses[n // 2, :2] - mid[:2]) < 1e-3


def test_arc_pose_matches_closed_form():
    pose0 = np.array([0.2, 0.1, -0.4])
    for v, om in [(0.7, 0.5), (0.7, 0.0), (-0.4, -0.9)]:
        t = 2.0
        np.testing.assert_allclose(
            dd.arc_pose(pose0, v * t, om * t), _exact_arc(pose0, v, om, t), atol=1e-12
        )
