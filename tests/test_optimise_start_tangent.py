"""The optimiser's start tangent (issue 22, item 4): a new path leaves a moving state along
its velocity, so that the timing stage can start at that speed.

Facts checked on a real bench problem (problems/bench/bench_s1_000.yaml, its map built
from the problem, real IPOPT, TOPP-RA and coal): from a moving sample of the planned
motion (the base turning) and from a state driving straight ahead, the optimised knots'
first two segments are parallel to the start velocity (in the differential drive's arc
coordinates; for the straight state ``q1 - q0`` itself) within 1e-3 rad; the knots
time from that velocity (TOPP-RA's first sample is the state's velocity), pass the
exact verification, keep every speed and acceleration limit, and the tool reaches the
target. Without a start velocity the optimiser solves the same problem as before (the
same knots as with a zero velocity).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.planning.optimise import start_tangent
from wbmp.planning.optimise.trajopt import TrajectoryOptimiser
from wbmp.planning.seed.repair import resample
from wbmp.planning.timing.robust import time_parameterise_robust

ROOT = Path(__file__).resolve().parents[1]
N = 40


@pytest.fixture(scope="module")
def case(bench_s1_000):
    """Context, verifier, limits, goal, the start, a lattice seed and a planned motion."""
    b = bench_s1_000
    ctx, verifier, goal, seed = b.ctx, b.verifier, b.goal, b.seed
    limits = b.problem.options.limits.apply(b.robot.limits)
    res = TrajectoryOptimiser(ctx, N).solve(seed, goal)
    assert res.ok
    timed = time_parameterise_robust(res.Q, limits, b.robot, 0.01)
    assert timed.ok
    return ctx, verifier, limits, goal, seed, res.Q, timed


def _angle(a, b) -> float:
    c = float(a @ b) / (np.linalg.norm(a) * np.linalg.norm(b))
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def _timed_and_checked(case, Q, qd0):
    """Time knots Q from qd0 and check the motion: start state, limits, verification, goal."""
    ctx, verifier, limits, goal, *_ = case
    robot = ctx.robot
    timed = time_parameterise_robust(Q, limits, robot, 0.01, qd_start=qd0)
    assert timed.ok, timed.message
    np.testing.assert_allclose(timed.q[0], Q[0], atol=1e-9)
    # the motion starts at the state's velocity (no jump: well within a_max x dt = 5 mm/s)
    assert np.abs(timed.qd[0] - qd0).max() < 1e-3
    assert np.abs(timed.qd[-1]).max() == 0.0
    dt = np.diff(timed.t)[:, None]
    acc = np.abs(np.diff(timed.qd, axis=0)) / dt
    assert (acc[:, 3:] <= 1.01 * np.asarray(limits.arm_accel)).all()
    assert (np.abs(timed.qd[:, 3:]) <= 1.01 * np.asarray(limits.arm_speed)).all()
    v = np.cos(timed.q[:, 2]) * timed.qd[:, 0] + np.sin(timed.q[:, 2]) * timed.qd[:, 1]
    assert np.abs(v).max() <= 1.01 * limits.base_speed
    assert np.abs(np.diff(v)).max() / 0.01 <= 1.01 * limits.base_accel
    assert verifier.verify(timed.q, max_step=0.02).ok
    tool = ctx.kin.tool_pose(timed.q[-1])[:3, 3]
    assert np.linalg.norm(tool - goal.position) < 1e-3


def test_from_a_turning_moving_state_the_path_leaves_along_its_velocity(case):
    ctx, _, _, goal, _, _, timed = case
    h = int(0.35 * len(timed.t))  # a moving sample: driving, turning, the arm unfolding
    qh, qdh = timed.q[h], timed.qd[h]
    assert abs(qdh[2]) > 0.1 and np.linalg.norm(qdh[:2]) > 0.1
    seed = resample(np.vstack([qh, timed.q[h + 1 :]]), N)
    res = TrajectoryOptimiser(ctx, N, start_velocity=qdh).solve(seed, goal)
    assert res.ok, res.status
    np.testing.assert_allclose(res.Q[0], qh, atol=1e-9)
    w = start_tangent.direction(qh, qdh)
    for k in range(start_tangent.SEGMENTS):
        assert _angle(start_tangent.arc_vector(res.Q[k], res.Q[k + 1]), w) < 1e-3
    _timed_and_checked(case, res.Q, qdh)


def test_from_a_state_driving_straight_q1_minus_q0_is_parallel_to_its_velocity(case):
    ctx, _, _, goal, seed, _, _ = case
    q0 = seed[0]
    qd0 = np.zeros(9)
    qd0[:2] = 0.3 * np.array([np.cos(q0[2]), np.sin(q0[2])])  # 0.3 m/s straight ahead
    res = TrajectoryOptimiser(ctx, N, start_velocity=qd0).solve(seed, goal)
    assert res.ok, res.status
    assert _angle(res.Q[1] - res.Q[0], qd0) < 1e-3
    assert _angle(res.Q[2] - res.Q[1], qd0) < 1e-3
    _timed_and_checked(case, res.Q, qd0)


def test_without_a_start_velocity_the_problem_is_unchanged(case):
    ctx, _, _, goal, seed, Q, _ = case
    for qd0 in (None, np.zeros(9)):
        opt = TrajectoryOptimiser(ctx, N, start_velocity=qd0)
        assert not opt.nlp.start_tangent
        np.testing.assert_array_equal(opt.solve(seed, goal).Q, Q)
