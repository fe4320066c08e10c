"""A run takes over at speed (issue 22, item 4; docs/take-over.md).

On the bundled problems/bench_dynamic/dyn_1_025.yaml a box appears on the route while
the robot drives, and the first replan's handover drives on (real Kinect frames,
fusion, IPOPT, TOPP-RA, coal). With ``take_over=True`` the new motion starts from the
moving state at the handover: the commanded motion does not stop there (its speed
stays above zero across the join), its velocity changes across the join within the
acceleration limits times the sample period, and the run reaches the goal with no
contact, as the judge (``wbmp verify``) finds. Without it the same replan stops.

A replan itself (on the static problems/bench/bench_s1_000.yaml, from a moving sample of
its motion): at speed, the new motion starts at that sample's position and velocity;
when the plan at speed fails (a start velocity with a sideways part no differential
drive has, which the timing refuses), it stops along the old path and plans from rest.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wbmp.judge import judge
from wbmp.planning.planner import Planner
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.replan import replan

ROOT = Path(__file__).resolve().parents[1]
PROBLEM = ROOT / "problems" / "bench_dynamic" / "dyn_1_025.yaml"


@pytest.fixture(scope="module")
def taken():
    return run(PROBLEM, take_over=True)


def _speed(traj) -> np.ndarray:
    """Forward speed of the base (m/s) at each sample."""
    th = traj.q[:, 2]
    return np.cos(th) * traj.qd[:, 0] + np.sin(th) * traj.qd[:, 1]


def test_the_new_motion_takes_over_at_speed_without_a_stop(taken):
    r = taken
    assert r.status == "solved", r.message
    first = r.replans[0]
    assert first.action == "took_over_at_speed"
    assert first.to_dict()["take_over"] == "at_speed"
    assert first.to_dict()["brake_time_s"] == 0.0
    tr = r.trajectory
    dt = float(tr.t[1] - tr.t[0])
    h = int(round(first.t / dt))
    assert abs(tr.t[h] - first.t) < 1e-9
    # moving across the join: no sample within 0.3 s of it at rest
    window = slice(h - 30, h + 31)
    assert np.abs(_speed(tr)[window]).min() > 0.05
    assert np.linalg.norm(tr.qd[window], axis=1).min() > 0.05
    # the velocity changes across the join within a_max x dt (+1 %)
    problem = r.problem
    limits = problem.options.limits.apply(load_robot(problem.robot_path).limits)
    jump = np.abs(tr.qd[h] - tr.qd[h - 1])
    assert jump[3:].max() <= 1.01 * max(limits.arm_accel) * dt
    v = _speed(tr)
    assert abs(v[h] - v[h - 1]) <= 1.01 * limits.base_accel * dt
    assert abs(tr.qd[h, 2] - tr.qd[h - 1, 2]) <= 1.01 * limits.base_yaw_accel * dt
    # the position follows the velocity across the join (trapezoid)
    step = tr.q[h] - tr.q[h - 1] - 0.5 * (tr.qd[h] + tr.qd[h - 1]) * dt
    assert np.abs(step).max() < 1e-3


def test_the_run_reaches_the_goal_with_no_contact(taken):
    verdict = judge(taken.problem, json.loads(taken.to_json()))
    assert verdict.ok, verdict.lines()
    assert verdict.safe


def test_without_take_over_the_same_replan_stops():
    r = run(PROBLEM)
    first = r.replans[0]
    assert first.action == "taken" and first.to_dict()["brake_time_s"] > 0.0
    tr = r.trajectory
    h = int(round(first.t / float(tr.t[1] - tr.t[0])))
    stop = h + int(round(first.to_dict()["brake_time_s"] / 0.01))
    assert np.linalg.norm(tr.qd[stop]) < 1e-9  # at rest where the stop ends


@pytest.fixture(scope="module")
def planned():
    """A planner and its motion on a static bench problem (nothing changes in its map)."""
    planner = Planner()
    sol = planner.plan(load_problem(ROOT / "problems" / "bench" / "bench_s1_000.yaml"))
    assert sol.success
    return planner, sol


def test_a_replan_at_speed_starts_at_the_moving_state(planned):
    planner, sol = planned
    tr = sol.trajectory
    h = int(0.35 * len(tr.t))
    assert np.linalg.norm(tr.qd[h]) > 0.1
    new = replan(planner, sol, sol.world, float(tr.t[h]), tr.q[h], tr.qd[h], take_over=True)
    assert new.success, new.message
    assert new.metrics.extra["take_over"] == "at_speed"
    from wbmp.planning.replan import REPLAN_ITERATIONS

    assert 0 < new.metrics.extra["ipopt_iterations"] <= REPLAN_ITERATIONS  # counted, reported
    np.testing.assert_allclose(new.trajectory.q[0], tr.q[h], atol=1e-9)
    assert np.abs(new.trajectory.qd[0] - tr.qd[h]).max() < 1e-3  # no jump, no stop
    assert np.linalg.norm(new.trajectory.qd[:30], axis=1).min() > 0.05
    assert np.abs(new.trajectory.qd[-1]).max() == 0.0


def test_a_failed_plan_at_speed_falls_back_to_the_stop(planned):
    planner, sol = planned
    tr = sol.trajectory
    h = int(0.35 * len(tr.t))
    qd = tr.qd[h].copy()
    th = tr.q[h, 2]
    qd[:2] += 0.2 * np.array([-np.sin(th), np.cos(th)])  # sideways: no diff-drive path leaves so
    new = replan(planner, sol, sol.world, float(tr.t[h]), tr.q[h], qd, take_over=True)
    assert new.metrics.extra["take_over"] == "stopped"
    assert "tangent" in new.metrics.extra["take_over_failed"]
    assert new.success, new.message  # from rest, after the stop along the old path
    assert new.metrics.extra["brake_time_s"] > 0.0
    k = int(round(new.metrics.extra["brake_time_s"] / 0.01))
    assert np.linalg.norm(new.trajectory.qd[k]) < 1e-9


def test_a_start_velocity_change_is_judged_against_the_acceleration_limits():
    from wbmp.planning.timing.topp import START_JUMP_FRACTION, start_jump_excess

    limits = load_robot("robuter_ulm").limits
    dt, f = 0.01, START_JUMP_FRACTION
    assert start_jump_excess(np.zeros(9), limits, dt) == 0.0
    base = np.r_[0.6, 0.8, 0.0, np.zeros(6)] * limits.base_accel * f * dt  # |Δv| = one allowance
    assert start_jump_excess(base, limits, dt) == pytest.approx(1.0)
    arm = np.zeros(9)
    arm[5] = -2.0 * limits.arm_accel[2] * f * dt  # twice the allowance of joint 3
    assert start_jump_excess(arm, limits, dt) == pytest.approx(2.0)
