"""The timing stage takes over at speed: a start velocity along the path (issue 22, item 4).

A motion timed from rest is cut at a moving sample; the rest of its path, timed
from that sample's velocity, joins it with continuous position and velocity, keeps
every limit, and ends at rest. A start velocity off the path's tangent is refused.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.planning.timing.topp import time_parameterise
from wbmp.robot import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _path(robot):
    Q = np.zeros((6, 9))
    Q[:, 0] = np.linspace(0.0, 2.0, 6)
    Q[:, 3:] = robot.home((0.0, 0.0, 0.0))[3:]
    Q[:, 4] += np.linspace(0.0, 0.5, 6)  # the shoulder moves along with the drive
    return Q


def test_a_motion_timed_from_a_moving_state_joins_it_within_the_limits(robot):
    lim = robot.limits
    Q = _path(robot)
    first = time_parameterise(Q, lim, half_track=robot.half_track)
    assert first.ok
    h = len(first.t) // 3  # a moving sample
    assert abs(first.qd[h, 0]) > 0.3
    rest = np.vstack([first.q[h], Q[Q[:, 0] > first.q[h, 0] + 0.05]])
    new = time_parameterise(rest, lim, half_track=robot.half_track, qd_start=first.qd[h])
    assert new.ok, new.message
    np.testing.assert_allclose(new.q[0], first.q[h], atol=1e-9)
    np.testing.assert_allclose(new.qd[0], first.qd[h], atol=1e-9)
    assert np.abs(new.qd[-1]).max() == 0.0 and np.allclose(new.q[-1], Q[-1])
    q = np.vstack([first.q[:h], new.q])
    qd = np.vstack([first.qd[:h], new.qd])
    t = np.r_[first.t[:h], first.t[h] + new.t]
    dt = np.diff(t)
    # positions integrate the velocities across the join (trapezoid), speeds change
    # within the acceleration limits (+1 %) and stay within the speed limits
    assert np.abs(np.diff(q, axis=0) - 0.5 * (qd[1:] + qd[:-1]) * dt[:, None]).max() < 1e-3
    acc = np.abs(np.diff(qd, axis=0)) / dt[:, None]
    assert acc[:, 0].max() <= 1.01 * lim.base_accel
    assert (acc[:, 3:] <= 1.01 * np.asarray(lim.arm_accel)).all()
    assert np.abs(qd[:, 0]).max() <= 1.01 * lim.base_speed
    assert new.duration < first.duration - first.t[h]  # no stop at the join: no time lost


def test_a_start_velocity_off_the_path_is_refused(robot):
    Q = _path(robot)
    qd = np.zeros(9)
    qd[1] = 0.3  # sideways: a differential drive cannot, and the path does not go there
    res = time_parameterise(Q, robot.limits, half_track=robot.half_track, qd_start=qd)
    assert not res.ok and "tangent" in res.message
