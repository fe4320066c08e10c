"""Forward kinematics of the RobuTER/ULM: URDF (pinocchio) vs the thesis' MDH table,
and the CasADi kinematics vs pinocchio (values and Jacobians).

The MDH table, eq. 2.21, eq. 2.11 and the arm mount are written out here from the
thesis (Table 2.1, II.2.2, II.3.1.3, eq. 2.55), not imported from the package.
"""

import casadi as ca
import numpy as np
import pytest

from wbmp.robot import load_robot

# Table 2.1: (alpha_{i-1} deg, d_i mm, theta_i = joint index or None, a_{i-1} mm)
TABLE_2_1 = [
    (0, 290.0, 0, 0.0),
    (90, 108.49, 1, 0.0),
    (-90, 113.0, None, 402.0),
    (90, 0.0, 2, 0.0),
    (90, 389.0, 3, 0.0),
    (-90, 0.0, 4, 0.0),
    (90, 220.0, 5, 0.0),
]
# Table 2.1 joint limits, degrees
LIMITS_DEG = [(-95, 96), (-24, 88), (-2, 160), (-50, 107), (-73, 40), (-91, 91)]
MOUNT = (0.30, 0.0, 0.44)  # base_link -> ulm_base, m (docs/design.md §2)


def mdh(alpha, d, theta, a):
    """Eq. 2.21 (alpha, theta in rad; d, a in m)."""
    ca_, sa = np.cos(alpha), np.sin(alpha)
    ct, st = np.cos(theta), np.sin(theta)
    return np.array(
        [
            [ct, -st, 0, a],
            [ca_ * st, ca_ * ct, -sa, -d * sa],
            [sa * st, sa * ct, ca_, d * ca_],
            [0, 0, 0, 1],
        ]
    )


def arm_fk(arm):
    """^M_E T (eq. 2.29): product of the seven MDH matrices, m."""
    T = np.eye(4)
    for alpha, d, j, a in TABLE_2_1:
        th = 0.0 if j is None else arm[j]
        T = T @ mdh(np.radians(alpha), d / 1000, th, a / 1000)
    return T


def world_tool(q):
    """A_E T = A_B T · B_M T · M_E T (eq. 2.55), with A_B T from eq. 2.11 (z_B = 0)."""
    x, y, th = q[:3]
    A_B = np.array(
        [
            [np.cos(th), -np.sin(th), 0, x],
            [np.sin(th), np.cos(th), 0, y],
            [0, 0, 1, 0],
            [0, 0, 0, 1],
        ]
    )
    B_M = np.eye(4)
    B_M[:3, 3] = MOUNT
    return A_B @ B_M @ arm_fk(q[3:])


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def random_qs(n, seed, margin=0.0):
    rng = np.random.default_rng(seed)
    lo = np.radians([v[0] for v in LIMITS_DEG]) - margin
    hi = np.radians([v[1] for v in LIMITS_DEG]) + margin
    base = np.column_stack(
        [rng.uniform(-5, 5, n), rng.uniform(-5, 5, n), rng.uniform(-np.pi, np.pi, n)]
    )
    return np.hstack([base, rng.uniform(lo, hi, (n, 6))])


def test_joint_order_and_limits_match_table_2_1(robot):
    assert robot.nq == 9 and robot.model.nv == 9
    assert robot.joint_names == (
        "base_x",
        "base_y",
        "base_theta",
        *(f"ulm_q{i}" for i in range(1, 7)),
    )
    lo = np.radians([v[0] for v in LIMITS_DEG])
    hi = np.radians([v[1] for v in LIMITS_DEG])
    np.testing.assert_allclose(robot.lower[3:], lo, atol=1e-12)
    np.testing.assert_allclose(robot.upper[3:], hi, atol=1e-12)
    np.testing.assert_allclose(robot.model.lowerPositionLimit[3:], lo, atol=1e-9)
    np.testing.assert_allclose(robot.model.upperPositionLimit[3:], hi, atol=1e-9)
    assert np.all(np.isinf(robot.lower[:3])) and np.all(np.isinf(robot.upper[:3]))


def test_pinocchio_tool_fk_equals_mdh_product(robot):
    # 1000 configurations inside the limits plus a margin (FK is defined beyond them).
    # Required: 1e-9. The URDF is written with 15 significant digits, so the match is
    # at round-off level (~1e-14); 1e-12 guards against a lossy URDF writer.
    for q in random_qs(1000, seed=1, margin=0.3):
        np.testing.assert_allclose(robot.tool_pose(q), world_tool(q), rtol=0, atol=1e-12)


def test_intermediate_frames_are_the_mdh_frames(robot):
    """Every arm link frame is the partial MDH product (the capsules hang on these)."""
    names = ["ulm_link1", "ulm_link2", "ulm_row3", "ulm_link3", "ulm_link4", "ulm_link5"]
    for q in random_qs(50, seed=2):
        A_M = world_tool(np.r_[q[:3], np.zeros(6)]) @ np.linalg.inv(arm_fk(np.zeros(6)))
        T = A_M.copy()
        for (alpha, d, j, a), name in zip(TABLE_2_1, names, strict=False):
            T = T @ mdh(np.radians(alpha), d / 1000, 0.0 if j is None else q[3 + j], a / 1000)
            np.testing.assert_allclose(robot.fk(q, name), T, atol=1e-9)
        np.testing.assert_allclose(robot.fk(q, "ulm_base"), A_M, atol=1e-9)


def test_zero_configuration_tool_position(robot):
    """At q = 0: x = x_M + a3, y = -d2, z = z_M + d1 + d3 - d4 - deff (by hand from eq. 2.21)."""
    T = robot.tool_pose(np.zeros(9))
    expected = np.array([0.30 + 0.402, -0.10849, 0.44 + 0.290 + 0.113 - 0.389 - 0.220])
    np.testing.assert_allclose(T[:3, 3], expected, atol=1e-12)


def test_casadi_fk_equals_pinocchio(robot):
    kin = robot.casadi
    for q in random_qs(200, seed=3, margin=0.2):
        np.testing.assert_allclose(
            np.array(kin.tool_pose(q)), robot.tool_pose(q), rtol=0, atol=1e-9
        )
        np.testing.assert_allclose(
            np.array(kin.sphere_centres(q)), robot.sphere_centres(q), rtol=0, atol=1e-9
        )
        np.testing.assert_allclose(
            np.array(kin.frame_pose[robot.kinect_frame](q)), robot.camera_pose(q), atol=1e-9
        )
        Tb = robot.fk(q, "base_link")
        local = (robot.sphere_centres(q) - Tb[:3, 3]) @ Tb[:3, :3]
        np.testing.assert_allclose(np.array(kin.base_sphere_local(q)), local, atol=1e-9)


def _fd(f, q, h=1e-6):
    cols = []
    for i in range(q.size):
        e = np.zeros_like(q)
        e[i] = h
        cols.append((f(q + e) - f(q - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def test_casadi_jacobians_equal_finite_differences_of_pinocchio(robot):
    kin = robot.casadi
    qs = ca.SX.sym("q", 9)
    T = kin.tool_pose(qs)
    C = kin.sphere_centres(qs)
    jac_T = ca.Function("jT", [qs], [ca.jacobian(ca.vec(T[:3, :]), qs)])
    jac_C = ca.Function("jC", [qs], [ca.jacobian(ca.vec(C), qs)])
    for q in random_qs(20, seed=4):
        fd_T = _fd(lambda x: robot.tool_pose(x)[:3, :].flatten(order="F"), q)
        np.testing.assert_allclose(np.array(jac_T(q)), fd_T, atol=1e-7)
        fd_C = _fd(lambda x: robot.sphere_centres(x).flatten(order="F"), q)
        np.testing.assert_allclose(np.array(jac_C(q)), fd_C, atol=1e-7)
        # and the linear rows of pinocchio's analytical Jacobian agree too
        np.testing.assert_allclose(np.array(jac_T(q))[9:12], robot.tool_jacobian(q)[:3], atol=1e-9)
