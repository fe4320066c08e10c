"""A replan's start problem from the robot's measured state (`start_problem`)."""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.errors import InputError
from wbmp.problem import load_problem
from wbmp.run.replan import START_LIMIT_TOL, start_problem
from wbmp.schemas.checks import arm_joint_limits


def test_an_arm_at_its_limit_by_round_off_starts_a_replan_a_real_excess_does_not():
    problem = load_problem("problems/open_room.yaml")
    lo, hi = arm_joint_limits(problem.robot_path)
    q = np.r_[1.0, 1.0, 0.3, 0.5 * (lo + hi)]
    q[3] = lo[0] - 1.7e-8  # as the timed path's interpolation left it in a Kinect-room run
    q[8] = hi[5] + 0.5 * START_LIMIT_TOL
    sub = start_problem(problem, q)
    arm = np.asarray(sub.start.arm, float)
    assert arm[0] == lo[0] and arm[5] == hi[5]  # clamped onto the limits
    np.testing.assert_array_equal(arm[1:5], q[4:8])  # the other joints as measured
    np.testing.assert_array_equal(np.asarray(sub.start.base, float), q[:3])
    q[3] = lo[0] - 1e-3  # a real excess is the start problem's error, named
    with pytest.raises(InputError, match=r"start\.arm\[0\]"):
        start_problem(problem, q)
