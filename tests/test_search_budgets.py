"""No tails: one planning request's searches share counted budgets (docs/search-budgets.md).

Facts checked with real components: a base route blocked at a gap the 2-D route passes but
the footprint does not (0.76 m; the base needs 0.78 m with its clearance) runs several
lattice searches, and a request budget caps their sum exactly, after which a search fails
at once; a passable route is the same route with or without a budget; the optimiser books
its IPOPT iterations in the request's budget and starts no round once it is spent; the
goal search's ``skip`` yields the goal configurations after the first ones, unchanged, and
it starts no IK attempt once its QP steps are spent.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.perception.build import build_world
from wbmp.perception.costmap import BaseCostmap
from wbmp.planning.attempts import goal_candidates
from wbmp.planning.core.budget import CountBudget
from wbmp.planning.core.context import PlanningContext
from wbmp.planning.goal.ik import GoalOptions
from wbmp.planning.index import WorldIndex
from wbmp.planning.optimise.trajopt import TrajectoryOptimiser, TrajoptOptions
from wbmp.planning.pipeline import goal_spec, start_configuration
from wbmp.planning.seed.base_route import base_route
from wbmp.planning.seed.lattice import LatticeSearch, SeedOptions
from wbmp.planning.seed.plan import plan_seed
from wbmp.problem import load_problem
from wbmp.robot import load_robot

ROOT = Path(__file__).resolve().parents[1]
#: across the wall of :func:`gap_context`, facing the opening
START, GOAL = np.array([0.0, -1.5, np.pi / 2]), np.array([0.0, 1.5, np.pi / 2])
RES, CLEARANCE = 0.05, 0.05


def gap_context(robot, gap=1.1):
    """6 x 6 m map: a wall along y = 0 (0.1 m thick) with a ``gap`` m opening at x = 0."""
    n = int(6.0 / RES)
    xs = -3.0 + (np.arange(n) + 0.5) * RES
    blocked = np.zeros((n, n), bool)
    blocked[np.ix_(np.abs(xs) > gap / 2, np.abs(xs) < 0.05)] = True
    cm = BaseCostmap.from_blocked(blocked, np.array([-3.0, -3.0]), RES)
    return PlanningContext.build(robot, None, None, None, None, RES, CLEARANCE, costmap=cm)


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def test_a_request_budget_caps_every_search_of_a_blocked_route(robot):
    ctx = gap_context(robot, gap=0.76)
    assert ctx.route(ctx.footprint_centre(START), ctx.footprint_centre(GOAL)) is not None
    counted = CountBudget()  # unbounded: it only counts
    assert base_route(ctx, START, GOAL, SeedOptions(), budget=counted) is None
    assert counted.spent > 4000  # repairs, the whole route, then finer headings
    capped = CountBudget(1500)
    assert base_route(ctx, START, GOAL, SeedOptions(), budget=capped) is None
    assert capped.spent == 1500 and capped.exhausted
    assert "within the request's 1500 lattice expansions" in capped.reason()
    # once spent, a search fails at once (no pops), however large its own bound
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    assert search.search(START, GOAL, 10_000, budget=capped) is None
    assert search.pops == 0 and capped.spent == 1500


def test_a_budget_above_what_a_route_needs_changes_nothing(robot):
    ctx = gap_context(robot)  # 1.1 m: the base turns into the opening
    start, goal = np.array([-1.6, -1.3, 0.0]), np.array([0.8, 1.4, 0.0])
    free = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE).search(start, goal, 1500)
    budget = CountBudget(5000)
    search = LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE)
    route = search.search(start, goal, 1500, budget=budget)
    assert free is not None and route is not None
    np.testing.assert_array_equal(route, free)
    assert 0 < budget.spent == search.pops < 1500
    assert search.free(route[1:])  # every pose keeps the footprint's clearance
    # a budget smaller than the search needs: no route, and exactly the budget spent
    short = CountBudget(budget.spent - 1)
    assert (
        LatticeSearch(ctx, SeedOptions(), clearance=CLEARANCE).search(
            start, goal, 1500, budget=short
        )
        is None
    )
    assert short.exhausted


@pytest.fixture(scope="module")
def bench_case(robot):
    """Context, start, goal and first goal candidates of problems/bench/bench_s1_000."""
    problem = load_problem(ROOT / "problems" / "bench" / "bench_s1_000.yaml")
    ctx, _ = WorldIndex(build_world(problem, robot)).context(robot, problem.options.clearance)
    goal, q0 = goal_spec(problem), start_configuration(problem, robot)
    first = list(goal_candidates(ctx, q0, goal, GoalOptions(max_candidates=4)))
    return ctx, q0, goal, first


def test_the_optimiser_books_its_iterations_and_stops_when_the_budget_is_spent(bench_case):
    ctx, q0, goal, first = bench_case
    seed = plan_seed(ctx, q0, first[0].q, 40)
    opt = TrajectoryOptimiser(ctx, 40, TrajoptOptions())
    counted = CountBudget(unit="IPOPT iterations")
    res = opt.solve(seed, goal, budget=counted)
    assert res.ok and counted.spent == res.iterations > 0
    spent = CountBudget(counted.spent, "IPOPT iterations")
    spent.spend(counted.spent)
    out = opt.solve(seed, goal, budget=spent)
    assert not out.ok and out.status == "iteration_budget_spent"
    assert out.iterations == 0 and spent.spent == counted.spent
    np.testing.assert_array_equal(out.Q, seed)


def test_skipped_goal_configurations_are_the_first_ones(bench_case):
    ctx, q0, goal, first = bench_case
    assert len(first) == 4, "the open bench room has four distinct goal configurations"
    later = list(goal_candidates(ctx, q0, goal, GoalOptions(max_candidates=2, skip=2)))
    assert len(later) == 2
    for a, b in zip(later, first[2:], strict=True):
        np.testing.assert_allclose(a.q, b.q)


def test_the_goal_search_stops_once_its_qp_steps_are_spent(bench_case):
    ctx, q0, goal, first = bench_case
    # the first IK attempt finds the best-ranked goal in a few steps; none starts after it
    few = list(goal_candidates(ctx, q0, goal, GoalOptions(max_candidates=4, max_ik_steps=1)))
    assert len(few) == 1
    np.testing.assert_allclose(few[0].q, first[0].q)
    with pytest.raises(ValueError):
        GoalOptions(max_ik_steps=0)


def test_a_round_takes_no_more_iterations_than_the_request_has_left(bench_case):
    from wbmp.planning.optimise.trajopt import ROUND_ITER_STEP, round_iterations

    assert round_iterations(None, None) is None and round_iterations(80, None) == 80
    assert round_iterations(None, CountBudget(1000, "IPOPT iterations")) is None
    assert round_iterations(None, CountBudget(130, "IPOPT iterations")) == 125
    assert round_iterations(None, CountBudget(7, "IPOPT iterations")) == ROUND_ITER_STEP
    # a request with a few iterations left: the optimiser stops within a step of them
    ctx, q0, goal, first = bench_case
    seed = plan_seed(ctx, q0, first[0].q, 40)
    opt = TrajectoryOptimiser(ctx, 40, TrajoptOptions())
    few = CountBudget(8, "IPOPT iterations")
    out = opt.solve(seed, goal, budget=few)
    assert few.spent == out.iterations <= ROUND_ITER_STEP


def test_a_plan_reports_the_counts_it_spent():
    """The counts of a request are in the solution, within its budgets, and the same on a
    second plan of the same problem (counts, not clocks)."""
    from wbmp.planning.pipeline import PLAN_EXPANSIONS, PLAN_ITERATIONS
    from wbmp.planning.planner import Planner

    planner = Planner()
    problem = load_problem(ROOT / "problems" / "narrow_door.yaml")
    a, b = planner.plan(problem), planner.plan(problem)
    assert a.success and b.success
    pops, its = a.metrics.extra["lattice_expansions"], a.metrics.extra["ipopt_iterations"]
    assert 0 <= pops <= PLAN_EXPANSIONS  # 0 when the grid route needed no lattice search
    assert 0 < its <= PLAN_ITERATIONS
    assert (pops, its) == (
        b.metrics.extra["lattice_expansions"],
        b.metrics.extra["ipopt_iterations"],
    )


def test_a_failed_warm_seed_leaves_the_request_the_rest_of_its_iterations(robot):
    """A warm seed that cannot become a motion (the start held still, the target over 3 m
    away: three trust-region rounds cannot reach it) spends at most its share of the replan's
    IPOPT iterations, booked in the request's budget, where the same optimisation with the
    whole budget spends more."""
    import dataclasses

    from wbmp.planning.attempts import StageClock
    from wbmp.planning.optimise.trajopt import ROUND_ITER_STEP
    from wbmp.planning.pipeline import IPOPT_UNIT, make_attempt, optimise, warm_seed
    from wbmp.planning.planner import PlannerOptions
    from wbmp.planning.replan import WARM_ROUNDS, WARM_SEED_ITERATIONS, WarmStart

    problem = load_problem(ROOT / "problems" / "bench" / "bench_s1_000.yaml")
    index = WorldIndex(build_world(problem, robot))
    att = make_attempt(problem, robot, index, PlannerOptions(), StageClock())
    target = np.asarray(att.goal.position)
    cm = att.ctx.costmap
    xs, ys = cm.cell_centres()
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    far = (np.hypot(X - target[0], Y - target[1]) > 3.0) & (cm.dist > 0.8)
    assert far.any(), "the room has open floor 3 m from the target"
    i, j = np.unravel_index(np.argmax(np.where(far, cm.dist, -1.0)), cm.shape)
    q0 = att.q_start.copy()
    q0[:2] = X[i, j], Y[i, j]
    att = dataclasses.replace(att, q_start=q0)
    still = np.repeat(q0[None], 20, axis=0)
    trajopt = dataclasses.replace(att.options.trajopt, max_rounds=WARM_ROUNDS)
    whole = dataclasses.replace(
        att,
        options=dataclasses.replace(att.options, trajopt=trajopt),
        iterations=CountBudget(200, IPOPT_UNIT),
    )
    assert not getattr(optimise(whole, still), "success", False)
    assert whole.iterations.spent > WARM_SEED_ITERATIONS
    mine = dataclasses.replace(att, iterations=CountBudget(200, IPOPT_UNIT))
    out = warm_seed(mine, WarmStart(goal=still[-1], seed=lambda ctx, budget: still))
    assert not getattr(out, "success", False)
    assert 0 < mine.iterations.spent < WARM_SEED_ITERATIONS + ROUND_ITER_STEP
