"""Test-session set-up: a private cache directory for the compiled optimiser.

Every test (and every subprocess a test starts, which inherits the environment) uses one
temporary ``WBMP_CACHE_DIR`` for the session, so the suite never reads or writes the
user's cache; the optimiser is compiled into it once, by the first test that plans.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from types import SimpleNamespace

import pytest

_SESSION_CACHE = tempfile.mkdtemp(prefix="wbmp-test-cache-")
os.environ["WBMP_CACHE_DIR"] = _SESSION_CACHE


def pytest_unconfigure(config):
    shutil.rmtree(_SESSION_CACHE, ignore_errors=True)


@pytest.fixture(scope="session")
def bench_s1_000():
    """problems/bench/bench_s1_000 set up for the optimiser: ``robot``, ``problem``, its
    ``ctx`` and ``verifier``, ``goal``, start ``q0`` (9,) and a 40-knot lattice ``seed``
    (40, 9) to its first goal candidate."""
    from wbmp.perception.build import build_world
    from wbmp.planning.attempts import goal_candidates
    from wbmp.planning.goal.ik import GoalOptions
    from wbmp.planning.index import WorldIndex
    from wbmp.planning.pipeline import goal_spec, start_configuration
    from wbmp.planning.seed.plan import plan_seed
    from wbmp.problem import load_problem
    from wbmp.robot import load_robot

    robot = load_robot("robuter_ulm")
    problem = load_problem(Path(__file__).resolve().parents[1] / "problems/bench/bench_s1_000.yaml")
    ctx, verifier = WorldIndex(build_world(problem, robot)).context(
        robot, problem.options.clearance
    )
    goal, q0 = goal_spec(problem), start_configuration(problem, robot)
    cand = next(goal_candidates(ctx, q0, goal, GoalOptions()), None)
    assert cand is not None
    seed = plan_seed(ctx, q0, cand.q, 40)
    return SimpleNamespace(
        robot=robot, problem=problem, ctx=ctx, verifier=verifier, goal=goal, q0=q0, seed=seed
    )
