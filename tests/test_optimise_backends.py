"""The optimiser's round solvers (``TrajoptOptions.backend``): FATROP on the stage form.

Facts checked on a real bench problem (problems/bench/bench_s1_000.yaml, its map built
from the problem): the FATROP backend's motion keeps every robot sphere clear of the map
in the SDF at the knots and midpoints, the exact (coal) geometry clear at the knots, the
differential drive without sideways slip, the joint limits, and the tool at the target;
it is the same motion twice; it is the same motion as IPOPT's to within the problem's
flat directions (same cost to 1 %); an unknown backend is refused.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.planning.optimise.linearise import eval_points
from wbmp.planning.optimise.trajopt import TrajectoryOptimiser, TrajoptOptions

ROOT = Path(__file__).resolve().parents[1]
N = 40
#: the cost weights of the NLP (``NlpWeights``): base xy, heading, arm
W = np.array([1.0, 1.0, 0.2] + [0.05] * 6)


@pytest.fixture(scope="module")
def case(bench_s1_000):
    """Context, exact verifier, seed (N, 9) and goal of bench_s1_000."""
    b = bench_s1_000
    return b.ctx, b.verifier, b.seed, b.goal


@pytest.fixture(scope="module")
def fatrop_result(case):
    ctx, _, seed, goal = case
    return TrajectoryOptimiser(ctx, N, TrajoptOptions(backend="fatrop")).solve(seed, goal)


def _cost(Q) -> float:
    """The NLP's first-round cost: smoothness (10 × second differences) plus steps."""
    d, d2 = np.diff(Q, axis=0), np.diff(Q, 2, axis=0)
    return float(10.0 * (W * d2**2).sum() + (W * d**2).sum())


def test_fatrop_motion_clears_the_map_drives_without_slip_and_reaches(case, fatrop_result):
    ctx, verifier, seed, goal = case
    res = fatrop_result
    assert res.ok, res.status
    Q, robot = res.Q, ctx.robot
    np.testing.assert_allclose(Q[0], seed[0], atol=1e-9)  # the start is held
    # every sphere clear of the map by the clearance (SDF) at knots and midpoints
    P = eval_points(Q)
    C = ctx.kin.sphere_centres_batch(P)
    d = ctx.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - np.asarray(robot.sphere_radii)
    assert d.min() >= ctx.clearance - 2e-3
    # the exact robot geometry touches neither the map nor itself at any knot
    for q in Q:
        dm, _, ds = verifier.clearances(q)
        assert dm > 0.0 and ds > 0.0
    # the base moves along its heading (midpoint form, exact for arcs)
    dQ = np.diff(Q, axis=0)
    thm = 0.5 * (Q[1:, 2] + Q[:-1, 2])
    assert np.abs(-np.sin(thm) * dQ[:, 0] + np.cos(thm) * dQ[:, 1]).max() <= 1e-4
    assert all(robot.within_limits(q) for q in Q)
    tool = np.asarray(ctx.kin.tool_pose(Q[-1]))[:3, 3]
    assert np.linalg.norm(tool - goal.position) <= 1e-4
    assert np.abs(dQ[:, :2]).sum() > 1.0  # it did drive (the target is metres away)


def test_fatrop_gives_the_same_motion_twice(case, fatrop_result):
    """... also after another solve in between (CasADi's FATROP keeps state across calls)."""
    ctx, _, seed, goal = case
    opt = TrajectoryOptimiser(ctx, N, TrajoptOptions(backend="fatrop"))
    other = seed.copy()
    other[1:, 3:] = other[-1, 3:]  # the arm unfolded from the start: another problem
    opt.solve(other, goal)
    again = opt.solve(seed, goal)
    assert again.ok and again.iterations == fatrop_result.iterations
    np.testing.assert_allclose(again.Q, fatrop_result.Q, atol=1e-9)


def test_fatrop_and_ipopt_reach_the_same_cost(case, fatrop_result):
    ctx, _, seed, goal = case
    ipopt = TrajectoryOptimiser(ctx, N, TrajoptOptions(backend="ipopt")).solve(seed, goal)
    assert ipopt.ok
    a, b = _cost(fatrop_result.Q), _cost(ipopt.Q)
    assert abs(a - b) <= 0.01 * b
    # the base path is the same to a centimetre; the arm may differ along flat directions
    np.testing.assert_allclose(fatrop_result.Q[:, :2], ipopt.Q[:, :2], atol=0.01)


def test_an_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        TrajoptOptions(backend="osqp")
