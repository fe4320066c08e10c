"""A failed replan never ends a run while the robot is safe (docs/replanning.md).

dyn_1_001: a box is put down by the 1.1 m passage where the base must turn. With the
fixed hit rule the replan from where the robot stopped found no base route there and
the counted tries at rest (:data:`wbmp.run.recovery.TRIES`) followed; with the run's
range sensor model (docs/sensing.md) the replans pass it without stopping. Either
way: any failed replan is followed by the tries in order, the run reaches the goal,
and the stitched motion stays continuous, within the limits, and clear of the true
scene. (The closed door's bounded tries, ending ``unreachable_goal``: tests/test_run.py.)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.recovery import TRIES

BENCH = Path(__file__).resolve().parents[1] / "problems" / "bench_dynamic"


@pytest.fixture(scope="module")
def closed_passage():
    return run(BENCH / "dyn_1_001.yaml")


def test_a_failed_replan_at_a_closed_passage_is_tried_again_at_rest_safely(closed_passage):
    r = closed_passage
    stopped = [x for x in r.replans if x.action == "stopped"]
    tries = [x for x in r.replans if x.tried]
    assert len(tries) <= len(TRIES) * len(stopped)  # tries only after a stop, counted
    assert [x.tried for x in tries][: len(TRIES)] == [t.name for t in TRIES][: len(tries)]
    assert r.status == "solved" or len(tries) == len(TRIES) * len(stopped)
    assert r.min_true_clearance > 0.0  # coal against the true scene at every sample time


def test_a_passage_closed_at_a_turn_is_passed(closed_passage):
    r = closed_passage
    assert r.status == "solved", r.message
    # a replan gave the motion that passes it; a later failed one left a still valid motion
    assert any(x.status == "solved" and x.action == "taken" for x in r.replans)
    ok = ("kept_old", "stopped", "failed")
    assert all(x.status == "solved" or x.action in ok for x in r.replans)
    assert r.min_true_clearance > 0.0  # coal against the true scene at every sample time
    tr = r.trajectory
    dt = np.diff(tr.t)
    np.testing.assert_allclose(dt, dt[0], atol=1e-9)
    fd = np.diff(tr.q, axis=0)  # positions integrate the velocities across every join
    assert np.abs(fd - 0.5 * (tr.qd[1:] + tr.qd[:-1]) * dt[:, None]).max() < 5e-3
    lim = r.problem.options.limits.apply(load_robot("robuter_ulm").limits)
    assert np.abs(np.diff(tr.base_cmd.v) / dt).max() <= 1.1 * lim.base_accel
    assert np.abs(tr.base_cmd.v).max() <= 1.01 * lim.base_speed


def test_the_tries_plan_with_less_clearance_only():
    from wbmp.problem import load_problem
    from wbmp.run.recovery import CLOSE_CLEARANCE, Try

    problem = load_problem("problems/dynamic/box_dropped.yaml")
    assert problem.options.clearance > CLOSE_CLEARANCE
    for tr in TRIES:
        assert tr.problem_for(problem).options.clearance == CLOSE_CLEARANCE
        assert tr.problem_for(problem).start == problem.start
    tight = problem.with_options(clearance=0.01)  # never more than the problem's own
    assert TRIES[0].problem_for(tight).options.clearance == 0.01
    assert Try("again", clearance=None).problem_for(problem) is problem
    with pytest.raises(ValueError, match="clearance"):
        Try("again", clearance=-0.01)


def test_a_run_with_the_look_rule_first_looks_at_what_it_presumed():
    from types import SimpleNamespace

    from wbmp.run.recovery import LOOK_TRY, tries_for

    assert tries_for(SimpleNamespace(look=None)) == TRIES
    looking = tries_for(SimpleNamespace(look=object()))
    assert looking[0] is LOOK_TRY and LOOK_TRY.look and looking[1:] == TRIES


def test_every_replan_reports_the_counts_it_spent(closed_passage):
    from wbmp.planning.replan import REPLAN_ITERATIONS
    from wbmp.run.recovery import WIDE_REQUEST_EXPANSIONS

    recs = [x.to_dict() for x in closed_passage.replans]
    assert recs and all(0 < d["ipopt_iterations"] <= REPLAN_ITERATIONS for d in recs)
    assert all(0 <= d["lattice_expansions"] <= WIDE_REQUEST_EXPANSIONS for d in recs)
