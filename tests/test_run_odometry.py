"""Poses a robot would have: the run's sensors see from the true pose, the map is built at
the odometry estimate, and the drift it reports is the execution check's odometry model's.

The independent integration is :func:`wbmp.planning.execute.tracking.simulate_execution`
(the whole motion in one go) with the same seed and noise: the run integrates the
same model piecewise, as its motion is stitched.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from wbmp.planning.execute.tracking import NoiseModel, simulate_execution
from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.odometry import RunOdometry, wrap

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"
NOISY = NoiseModel(bias_std=0.01)  # a 1 % effective-radius error per wheel: visible drift
#: no wheel noise, no slip, encoders without quantisation (2^40 counts per revolution)
IDEAL = NoiseModel(0.0, 0.0, 0.0, 0.0, counts_per_rev=2**40)


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _arc(robot, n=601, dt=0.01):
    """A base motion: 1.5 m along a bend and a turn on the spot, arm still (6 s)."""
    t = dt * np.arange(n)
    s = t / t[-1]
    q = np.repeat(robot.home(base=(1.0, 1.0, 0.0))[None], n, axis=0)
    q[:, 2] = 1.2 * s**2
    q[:, 0] = 1.0 + 1.5 * s
    q[:, 1] = 1.0 + 0.6 * s**2
    return SimpleNamespace(ok=True, t=t, q=q)


def test_piecewise_odometry_is_the_execution_checks_model(robot):
    traj = _arc(robot)
    odo = RunOdometry(robot, traj.q[0], seed=3, noise=NOISY)
    for i in (7, 80, 81, 333, 600):  # frames at uneven times, as a run's
        odo.frame(traj, i)
    rep = simulate_execution(traj, robot, noise=NOISY, seed=3)
    M = len(traj.t)
    true = np.array([odo.poses(i)[0] for i in range(M)])
    est = np.array([odo.poses(i)[1] for i in range(M)])
    np.testing.assert_allclose(true, rep.true_pose[:M], atol=1e-9)
    np.testing.assert_allclose(est, rep.odom_pose[:M], atol=1e-9)
    s = odo.summary()
    drift = rep.odom_pose[M - 1] - rep.true_pose[M - 1]
    assert s["odometry_drift_end_dx_m"] == pytest.approx(drift[0], abs=1e-9)
    assert s["odometry_drift_end_dy_m"] == pytest.approx(drift[1], abs=1e-9)
    assert s["odometry_drift_end_heading_rad"] == pytest.approx(float(wrap(drift[2])), abs=1e-9)
    assert s["odometry_drift_end_m"] > 0.005  # a 1 % wheel error over 1.5 m drifts
    frames = [
        np.linalg.norm(rep.odom_pose[i, :2] - rep.true_pose[i, :2]) for i in (7, 80, 333, 600)
    ]
    assert s["map_misregistration_max_m"] == pytest.approx(max(frames), abs=1e-9)


def test_zero_slip_drifts_by_encoder_quantisation_only(robot):
    traj = _arc(robot)
    odo = RunOdometry(robot, traj.q[0], seed=3, noise=NoiseModel(0.0, 0.0, 0.0, 0.0))
    odo.advance(traj, len(traj.t) - 1)
    s = odo.summary()
    assert s["odometry_drift_end_m"] < 5e-4 and abs(s["odometry_drift_end_heading_rad"]) < 1e-3


@pytest.fixture(scope="module")
def box_runs():
    """The dropped-box run with wheel slip, without noise, and at the commanded pose."""
    return {
        "slip": run(DYN / "box_dropped.yaml", odometry=NOISY),
        "zero": run(DYN / "box_dropped.yaml", odometry=IDEAL),
        "commanded": run(DYN / "box_dropped.yaml", odometry=None),
    }


def test_run_json_drift_matches_an_independent_integration(box_runs, robot):
    res = box_runs["slip"]
    tr = res.trajectory
    timed = SimpleNamespace(ok=True, t=tr.t, q=tr.q)
    rep = simulate_execution(timed, robot, noise=NOISY, seed=int(res.problem.options.seed))
    M = len(tr.t)
    drift = rep.odom_pose[M - 1] - rep.true_pose[M - 1]
    m = res.to_dict()["metrics"]
    assert m["odometry_drift_end_dx_m"] == pytest.approx(drift[0], abs=1e-6)
    assert m["odometry_drift_end_dy_m"] == pytest.approx(drift[1], abs=1e-6)
    assert m["odometry_drift_end_heading_rad"] == pytest.approx(float(wrap(drift[2])), abs=1e-6)
    assert m["odometry_drift_end_m"] > 0.002
    # the map's misregistration is the drift at some frame: no more than the largest drift
    all_drift = np.linalg.norm(rep.odom_pose[:M, :2] - rep.true_pose[:M, :2], axis=1)
    assert 0.0 < m["map_misregistration_max_m"] <= all_drift.max() + 1e-9
    # the executed poses in run.json are the true poses the sensors saw from
    np.testing.assert_allclose(res.executed["q"][:M, :3], rep.true_pose[:M], atol=1e-6)


def test_zero_slip_builds_the_commanded_pose_map(box_runs):
    """Without slip (and with ideal encoders) the run is the run at the commanded pose.

    The poses differ by micrometres (the controller's arcs against the reference's), which
    flips the voxels whose surface lies on a voxel face (about a hundred of the 60 000
    occupied): the maps agree to 0.2 %.
    """
    zero, cmd = box_runs["zero"], box_runs["commanded"]
    assert zero.sensing["odometry_drift_end_m"] < 1e-4
    assert zero.sensing["map_misregistration_max_m"] < 1e-4
    assert "odometry_drift_end_m" not in cmd.sensing  # no odometry: no drift figures
    assert len(zero.replans) == len(cmd.replans)
    assert zero.trajectory.q.shape == cmd.trajectory.q.shape
    a, b = zero.world.grid.occupied_mask(), cmd.world.grid.occupied_mask()
    assert a.sum() > 10000
    assert (a != b).sum() <= 2e-3 * a.sum()
