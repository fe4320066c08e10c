"""The optimiser's linearisation: at the linearisation point the NLP's collision rows equal the
true slacks of the spheres, circles and capsule pairs they were given, and those are the most
critical ones of each slot's group (checked against the planner's numpy kinematics and
distance fields, evaluated without the parameter packing)."""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.paths import problems_dir
from wbmp.perception.build import build_world
from wbmp.planning.index import WorldIndex
from wbmp.planning.optimise.linearise import SELF_MARGIN, FieldData, pack_parameters
from wbmp.planning.optimise.nlp import compiled_nlp
from wbmp.planning.pipeline import goal_spec, start_configuration
from wbmp.problem import load_problem
from wbmp.robot import load_robot

N = 12


@pytest.fixture(scope="module")
def setup():
    robot = load_robot()
    problem = load_problem(problems_dir() / "open_room.yaml")
    world = build_world(problem, robot)
    ctx, _ = WorldIndex(world).context(robot, problem.options.clearance)
    nlp = compiled_nlp(robot, N)
    q0 = start_configuration(problem, robot)
    rng = np.random.default_rng(7)
    # a wandering path through the room, the arm moving too
    Q = q0 + np.cumsum(rng.normal(0.0, [0.15, 0.15, 0.2, *[0.15] * 6], (N, 9)), axis=0)
    Q[0] = q0
    Q[:, 3:] = np.clip(Q[:, 3:], robot.lower[3:], robot.upper[3:])
    return robot, ctx, nlp, Q, goal_spec(problem)


def _rows(nlp, Q, p):
    _, g = nlp._nlp(Q.ravel(), p)
    return np.asarray(g).ravel()


def test_rows_are_the_true_slacks_of_the_most_critical_members(setup):
    robot, ctx, nlp, Q, goal = setup
    p = pack_parameters(ctx, nlp, Q, goal, 0.0)
    g = _rows(nlp, Q, p)
    fd = FieldData.at(ctx, Q)
    sl = fd.slacks(ctx)
    # independent: sphere slacks straight from the field at the kinematics' centres
    C = ctx.kin.sphere_centres_batch(Q)
    d = ctx.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2])
    np.testing.assert_allclose(sl["spheres"][0::2], d - robot.sphere_radii - ctx.sphere_clearance)
    sf = np.array(nlp.sphere_frame)
    pt = nlp.point
    for m in range(nlp.M):
        rows = g[nlp.rows(m)]
        s = sl["spheres"][m]
        o = 0
        for f in dict.fromkeys(nlp.sphere_slots):
            n = nlp.sphere_slots.count(f)
            want = np.sort(s[sf == f])[:n]
            np.testing.assert_allclose(rows[o : o + len(want)], want, atol=1e-9)
            o += n
        want = np.sort(sl["circles"][m])[: pt.circles]
        np.testing.assert_allclose(rows[o : o + pt.circles], want, atol=1e-9)
        if m % 2 == 0:  # knots: the closest capsule pairs (exact rows), lbg = SELF_MARGIN
            o += pt.circles
            pairs = ctx.kin.self_distances(Q[m // 2])[: pt.n_pairs]
            want = np.sort(pairs)[: pt.n_self]
            np.testing.assert_allclose(rows[o : o + pt.n_self], want, atol=1e-9)
            assert np.all(sl["self"][m][: pt.n_pairs] == pairs - SELF_MARGIN)


def test_linearised_rows_follow_the_field_to_first_order(setup):
    """Moved a little, a sphere row changes like the true distance (finite difference)."""
    robot, ctx, nlp, Q, goal = setup
    p = pack_parameters(ctx, nlp, Q, goal, 0.0)
    dQ = np.zeros_like(Q)
    dQ[1:, :2] = 1e-4
    dQ[1:, 4] = 1e-4
    g0, g1 = _rows(nlp, Q, p), _rows(nlp, Q + dQ, p)
    s0 = FieldData.at(ctx, Q).slacks(ctx)["spheres"]
    s1 = FieldData.at(ctx, Q + dQ).slacks(ctx)["spheres"]
    sf = np.array(nlp.sphere_frame)
    for m in range(2, nlp.M):
        r = nlp.rows(m).start
        j = np.flatnonzero(sf == nlp.sphere_slots[0])[np.argmin(s0[m][sf == nlp.sphere_slots[0]])]
        assert abs((g1[r] - g0[r]) - (s1[m, j] - s0[m, j])) < 2e-5
