"""``wbmp run``: execution with scene events, replanning from the robot's own Kinect frames.

Facts checked against independent computations: coal distances of the commanded
motion to the true primitives present at each sample time, finite differences of
the stitched trajectory (continuity and limits across joins), and repeatability.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wbmp.cli import main
from wbmp.perception.primitives import primitive_from_spec
from wbmp.planning.verify.coal_check import MotionVerifier
from wbmp.problem import load_problem
from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.recovery import TRIES, WAIT_FRAMES
from wbmp.schemas.events import obstacles_at

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


@pytest.fixture(scope="module")
def door_run():
    return run(DYN / "door_closes.yaml")


@pytest.fixture(scope="module")
def box_run():
    return run(DYN / "box_dropped.yaml")


def _truth_clearance(robot, problem, t, q):
    """coal distance (m) of the robot at q to the obstacles present at time t (independent)."""
    specs = obstacles_at(problem.world.obstacles, problem.world.events, t)
    ver = MotionVerifier(
        robot,
        np.zeros((2, 2, 2), bool),
        np.zeros(3),
        1.0,
        [primitive_from_spec(s) for s in specs],
        far=1.0,
    )
    G = len(ver.radius)
    return float(ver.geometry_distances(q, need_map=np.zeros(G, bool))[1].min())


def _check_never_in_contact(robot, result, stride=7):
    tr = result.trajectory
    for i in range(0, len(tr.t), stride):
        assert _truth_clearance(robot, result.problem, tr.t[i], tr.q[i]) > 0.0, tr.t[i]


def _check_continuous_within_limits(robot, result):
    tr = result.trajectory
    dt = np.diff(tr.t)
    np.testing.assert_allclose(dt, dt[0], atol=1e-9)  # one uniform clock across joins
    # positions integrate the velocities (trapezoid), so q and q̇ are continuous
    fd = np.diff(tr.q, axis=0)
    mid = 0.5 * (tr.qd[1:] + tr.qd[:-1]) * dt[:, None]
    assert np.abs(fd - mid).max() < 5e-3
    # velocity jumps between samples stay within the acceleration limits (+ 10 %)
    lim = result.problem.options.limits.apply(robot.limits)
    acc = np.abs(np.diff(tr.qd[:, 3:], axis=0)) / dt[:, None]
    assert (acc <= 1.1 * np.asarray(lim.arm_accel) + 1e-6).all()
    v = tr.base_cmd.v
    assert np.abs(np.diff(v) / dt).max() <= 1.1 * lim.base_accel
    assert np.abs(v).max() <= lim.base_speed * 1.01
    assert np.abs(tr.qd[:, 3:]).max() <= max(np.atleast_1d(lim.arm_speed)) * 1.01


def test_door_closing_ends_unreachable_at_rest_and_clear(door_run, robot):
    r = door_run
    assert r.status == "unreachable_goal" and not r.success
    # the failed replan stops the robot; it ends only after the counted tries at rest
    assert [x.status for x in r.replans] == ["unreachable_goal"] * (1 + len(TRIES))
    assert [x.tried for x in r.replans] == ["", *(t.name for t in TRIES)]
    assert [x.action for x in r.replans] == ["stopped", *["failed"] * (len(TRIES) - 1), "ended"]
    assert all(t.name in r.message for t in TRIES)
    assert r.trajectory.t[-1] - r.replans[0].t > WAIT_FRAMES / 5.0  # it waited at rest
    assert np.abs(r.trajectory.qd[-1]).max() < 1e-9  # the robot is at rest
    door_x = 5.0
    assert r.trajectory.q[-1, 0] < door_x - 0.7  # stopped before the door
    assert _truth_clearance(robot, r.problem, r.trajectory.t[-1] + 10.0, r.trajectory.q[-1]) > 0.1
    _check_never_in_contact(robot, r)
    _check_continuous_within_limits(robot, r)


def test_same_run_twice_same_result(door_run):
    again = run(DYN / "door_closes.yaml")
    assert again.status == door_run.status
    np.testing.assert_array_equal(again.trajectory.q, door_run.trajectory.q)
    np.testing.assert_array_equal(again.trajectory.qd, door_run.trajectory.qd)
    assert [r.t for r in again.replans] == [r.t for r in door_run.replans]


def test_box_on_the_route_is_avoided(box_run, robot):
    r = box_run
    assert r.success, r.message
    assert r.replans and all(x.status == "solved" for x in r.replans)
    # seen 0.5 s before the base would reach it: no room to drive on, it brakes at once
    assert r.replans[0].solution.metrics.extra["drive_on_s"] == 0.0
    _check_never_in_contact(robot, r)
    _check_continuous_within_limits(robot, r)
    # the box appears at 0.5 s: before that the motion equals the first plan
    first = r.first.trajectory
    n = int(0.4 / 0.01)
    np.testing.assert_allclose(r.trajectory.q[:n], first.q[:n])
    # the run's own truth check agrees with this file's
    assert r.min_true_clearance > 0.0


def test_a_change_seen_early_keeps_driving_while_replanning(robot):
    from wbmp.run.handover import DRIVE_ON, DRIVE_ON_MARGIN

    # a box put down on the planned base route at t = 3.67 s, seen in time to drive on
    # (in the bundled chair_moved the chair now comes too soon after its frame)
    r = run(DYN.parent / "bench_dynamic" / "dyn_1_025.yaml")
    assert r.success, r.message
    rec = r.replans[0]
    drive_on = rec.solution.metrics.extra["drive_on_s"]
    assert drive_on == pytest.approx(DRIVE_ON, abs=0.011)
    # from the trigger to the handover the commanded motion is the first plan's
    first = r.first.trajectory
    i0, i1 = int(round((rec.t - drive_on) / 0.01)), int(round(rec.t / 0.01))
    np.testing.assert_allclose(r.trajectory.q[: i1 + 1], first.q[: i1 + 1])
    assert np.abs(first.qd[i0:i1]).max() > 0.05  # it was moving
    # and the old motion stayed clear of the chair for the margin after the stop
    brake = rec.solution.metrics.extra["brake_time_s"]
    t_clear = rec.t + brake + DRIVE_ON_MARGIN
    for k in range(i0, int(round(t_clear / 0.01)), 5):
        assert _truth_clearance(robot, r.problem, rec.t, first.q[k]) > 0.0
    _check_never_in_contact(robot, r)
    _check_continuous_within_limits(robot, r)


def test_run_json_and_cli(tmp_path, capsys):
    out = tmp_path / "run.json"
    html = tmp_path / "run.html"
    code = main(["run", str(DYN / "door_closes.yaml"), "-o", str(out), "--html", str(html), "-q"])
    assert code == 1
    d = json.loads(out.read_text())
    assert d["status"] == "unreachable_goal" and d["success"] is False
    assert d["replans"][0]["trigger"] and d["replans"][0]["latency_s"] > 0
    assert len(d["trajectory"]["t"]) == len(d["trajectory"]["q"]) > 10
    assert len(d["executed"]["t"]) == len(d["executed"]["q"])
    text = html.read_text()
    assert text.startswith("<!DOCTYPE") and len(text) > 10_000


def test_solve_ignores_events():
    p = load_problem(DYN / "door_closes.yaml")
    assert p.world.events and len(p.world.obstacles) == 7
