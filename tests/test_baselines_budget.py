"""Baselines at full strength: wbmp's number of variants, the time left split between tries."""

from __future__ import annotations

import time

import pytest

from wbmp.bench.baselines.common import VARIANTS, Setup
from wbmp.perception import build_world
from wbmp.problem import Problem
from wbmp.robot import load_robot


def test_every_baseline_gets_wbmp_variants_and_an_even_share_of_the_time():
    pytest.importorskip("ompl")
    from wbmp.bench.baselines.ompl_planner import OmplPlanner, OmplReedsSheppPlanner

    robot = load_robot()
    problem = Problem.from_dict(
        {
            "name": "budget",
            "start": {"base": [1.0, 1.0, 0.0], "arm": "home"},
            "goal": {"end_effector": {"position": [3.0, 1.0, 0.8]}},
            "world": {"bounds": [[0, 0, 0], [4, 2, 2]], "sensing": {"mode": "exact"}},
            "options": {"time_limit": 4.0},
        }
    )
    su = Setup(problem, robot, build_world(problem, robot))
    assert VARIANTS == 2  # wbmp's: two arm-unfolding fractions per goal candidate
    assert OmplPlanner(robot).attempts == OmplReedsSheppPlanner(robot).attempts == VARIANTS
    t0 = time.perf_counter()
    first, second = su.share(0), su.share(1)
    left = su.remaining()
    elapsed = time.perf_counter() - t0
    assert first == pytest.approx(left / 2, abs=elapsed + 1e-3)  # half for the first try
    assert second == pytest.approx(left, abs=elapsed + 1e-3)  # all that is left for the last
    assert 0 < first < second <= problem.options.time_limit
