"""A replan's optimiser settings: the final approach's clearance, the stall rule, the arm
tucked in a replan's seed, and the clearance a noisy target leaves.

Facts checked: the violation accounting excuses a shortfall of the arm's clearance at the
final approach and nowhere else (true slacks from the planner's fields); the optimiser
with ``end_clearance`` brings the tool to a target whose surroundings leave less than the
clearance, and keeps that clearance elsewhere (SDF queried at the knots); the seed's arm is
tucked while the base drives.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from wbmp.perception.build import build_world
from wbmp.planning.attempts import goal_candidates
from wbmp.planning.goal.ik import GoalOptions
from wbmp.planning.index import WorldIndex
from wbmp.planning.optimise.trajopt import (
    END_KNOTS,
    TrajectoryOptimiser,
    TrajoptOptions,
    _violation,
)
from wbmp.planning.pipeline import goal_spec, start_configuration
from wbmp.planning.seed.plan import TUCK_FRACTION, build_seed, plan_seed
from wbmp.problem import Problem, load_problem
from wbmp.robot import load_robot

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def test_options_validate():
    with pytest.raises(ValueError, match="stall_ratio"):
        TrajoptOptions(stall_ratio=1.5)
    with pytest.raises(ValueError, match="max_iter"):
        TrajoptOptions(max_iter=0)


def test_end_allowance_excuses_the_final_approach_only(robot):
    problem = load_problem(ROOT / "problems" / "open_room.yaml")
    world = build_world(problem, robot)
    ctx, _ = WorldIndex(world).context(robot, 0.05)
    opt = TrajectoryOptimiser(ctx, 12)
    nlp = opt.nlp
    end = opt._end_allowance(0.02)
    assert end[-1] == pytest.approx(0.03) and end[nlp.M - 2 * END_KNOTS + 1] == pytest.approx(0.03)
    assert not end[: nlp.M - 2 * END_KNOTS + 1].any()
    relax = np.zeros(nlp.n_slots)  # no start relaxation
    ok = {"spheres": np.full((nlp.M, 4), 0.1), "circles": np.full((nlp.M, 2), 0.1)}
    # a sphere 2.5 cm short of the clearance at the last knot: excused (3 cm allowed)
    s = {k: v.copy() for k, v in ok.items()}
    s["spheres"][-1, 2] = -0.025
    assert _violation(s, relax, nlp, end) == 0.0
    # the same shortfall in the middle of the motion, or of a footprint circle: not excused
    s = {k: v.copy() for k, v in ok.items()}
    s["spheres"][nlp.M // 2, 2] = -0.025
    assert _violation(s, relax, nlp, end) == pytest.approx(0.025)
    s = {k: v.copy() for k, v in ok.items()}
    s["circles"][-1, 1] = -0.025
    assert _violation(s, relax, nlp, end) == pytest.approx(0.025)


def _board_under_target(robot):
    """open_room with a board under the target (voxelised top at 0.85 m, the target at
    0.92 m): the tool sphere (radius 4.8 cm, centred on the tool point) keeps about 2 cm,
    so every configuration reaching the target keeps less than the 5 cm clearance."""
    spec = load_problem(ROOT / "problems" / "open_room.yaml").to_dict()
    p = np.asarray(spec["goal"]["end_effector"]["position"], float)
    p[2] = 0.92
    spec["goal"]["end_effector"]["position"] = p.tolist()
    board = {"type": "box", "size": [0.6, 0.6, 0.04], "pose": [p[0], p[1], 0.807, 1, 0, 0, 0]}
    spec["world"]["obstacles"] = [*spec["world"]["obstacles"], board]
    return Problem.from_dict(spec)


def test_end_clearance_reaches_a_target_the_clearance_forbids(robot):
    problem = _board_under_target(robot)
    world = build_world(problem, robot)
    ctx, _ = WorldIndex(world).context(robot, 0.05)
    goal = goal_spec(problem)
    q0 = start_configuration(problem, robot)
    loose, _ = WorldIndex(world).context(robot, 0.01)
    q_goal = next(goal_candidates(loose, q0, goal, GoalOptions()), None)
    assert q_goal is not None
    seed = plan_seed(loose, q0, q_goal.q, 24)
    radii = np.asarray(robot.sphere_radii, float)

    def clearances(Q):
        C = ctx.kin.sphere_centres_batch(Q)
        return (ctx.sdf.query(C.reshape(-1, 3)).reshape(C.shape[:2]) - radii).min(axis=1)

    full = TrajectoryOptimiser(ctx, 24).solve(seed, goal, time_limit=5.0)
    assert not full.ok  # 5 cm everywhere cannot reach the target 2.5 cm above the board
    res = TrajectoryOptimiser(ctx, 24).solve(seed, goal, time_limit=5.0, end_clearance=0.005)
    assert res.ok
    tool = np.asarray(ctx.kin.tool_pose(res.Q[-1]))[:3, 3]
    assert np.linalg.norm(tool - goal.position) < 1e-3
    d = clearances(res.Q)
    assert d[-1] < 0.05 - 1e-3 and d[-END_KNOTS:].min() >= 0.005 - 2e-3
    assert d[1:-END_KNOTS].min() >= 0.05 - 2e-3


def test_seed_tucks_an_unfolded_arm_while_driving(robot):
    tuck = robot.home(np.zeros(3))[3:]
    n = 21
    base = np.column_stack([np.linspace(0, 3, n), np.zeros(n), np.zeros(n)])
    q_start = np.r_[0.0, 0.0, 0.0, tuck + np.array([0.8, -0.7, -0.4, 0.0, 0.3, 0.0])]
    q_goal = np.r_[3.0, 0.0, 0.0, tuck + np.array([-0.5, -1.2, -0.9, 0.6, 0.2, 0.0])]
    Q = build_seed(base, q_start, q_goal, 0.4, tuck=tuck)
    kt = int(np.ceil(TUCK_FRACTION * (n - 1)))
    k0 = int(np.floor(0.6 * (n - 1)))
    np.testing.assert_allclose(Q[0], q_start)
    np.testing.assert_allclose(Q[-1, 3:], q_goal[3:])
    np.testing.assert_allclose(Q[kt : k0 + 1, 3:], np.tile(tuck, (k0 + 1 - kt, 1)), atol=1e-12)
    # a start arm already tucked is held, as before
    q_start[3:] = tuck + 0.1
    Q = build_seed(base, q_start, q_goal, 0.4, tuck=tuck)
    np.testing.assert_allclose(Q[1 : k0 + 1, 3:], np.tile(q_start[3:], (k0, 1)))


def test_prefix_knots_of_lattice_arcs_time_without_sideways_slip(robot):
    """A base-only drive as the lattice makes them (turns in place, a reversing arc, two
    forward arcs, a straight; the pattern of dyn_1_014's replan): its knots lie on the
    route, arcs are cut every PREFIX_ARC_SPACING, and the timed path keeps the slip bound."""
    from wbmp.planning.attempts import MAX_LATERAL_SLIP
    from wbmp.planning.seed.plan import PREFIX_ARC_SPACING, _prefix_knots
    from wbmp.planning.seed.primitives import arc_poses
    from wbmp.planning.timing.robust import time_parameterise_robust

    pose = np.array([5.295, 1.901, -2.52])
    parts = [pose[None]]
    moves = ((0, 0.164, 10), (-0.25, -np.pi / 8, 25), (0, -1.178, 20))
    moves += ((0.25, -np.pi / 8, 25), (0.25, -np.pi / 8, 25), (1.0, 0.0, 100))
    for length, dth, n in moves:
        parts.append(arc_poses(parts[-1][-1], length, dth, n))
    route = np.vstack(parts)
    Q = _prefix_knots(route, np.r_[pose, robot.home(np.zeros(3))[3:]])
    step = np.diff(Q[:, :3], axis=0)
    length = np.hypot(step[:, 0], step[:, 1])
    arcs = (np.abs(step[:, 2]) > 1e-9) & (length > 1e-9)
    assert arcs.sum() >= 3 * int(np.ceil(0.25 / PREFIX_ARC_SPACING))
    assert length[arcs].max() <= PREFIX_ARC_SPACING + 1e-9
    d = np.min(np.linalg.norm(route[None, :, :2] - Q[:, None, :2], axis=2), axis=1)
    assert d.max() < 0.01  # every knot on the route
    problem = load_problem(ROOT / "problems" / "open_room.yaml")
    limits = problem.options.limits.apply(robot.limits)
    timed = time_parameterise_robust(Q, limits, robot, 0.01)
    assert timed.ok and timed.lateral_slip_m <= MAX_LATERAL_SLIP


def test_a_graze_far_ahead_is_looked_at_again_not_replanned():
    """dyn_1_020: Kinect noise near the target grazes the end of the motion 4 s ahead at
    t = 0.2 s; the robot drives on and replans only after the box is put down (0.65 s)."""
    from wbmp.run import run

    r = run(ROOT / "problems" / "bench_dynamic" / "dyn_1_020.yaml")
    assert r.success, r.message
    assert r.replans and all(
        x.t - x.solution.metrics.extra["drive_on_s"] >= 0.65 for x in r.replans
    )
    assert r.min_true_clearance > 0.0
