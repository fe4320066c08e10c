"""``world.unknown: observe``: a view of the target region before the arm unfolds."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from wbmp.errors import InputError
from wbmp.perception import build_world
from wbmp.perception.simulate import render_depth
from wbmp.perception.visibility import in_frustum, observed_from
from wbmp.planning.index import WorldIndex
from wbmp.planning.seed.observe import choose_view
from wbmp.planning.seed.plan import build_seed
from wbmp.problem import Problem
from wbmp.robot import load_robot

WALLS = [
    {"type": "box", "size": [5.0, 0.1, 2.0], "pose": [2.5, 0.05, 1.0, 1, 0, 0, 0]},
    {"type": "box", "size": [5.0, 0.1, 2.0], "pose": [2.5, 2.95, 1.0, 1, 0, 0, 0]},
    {"type": "box", "size": [0.1, 3.0, 2.0], "pose": [0.05, 1.5, 1.0, 1, 0, 0, 0]},
    {"type": "box", "size": [0.1, 3.0, 2.0], "pose": [4.95, 1.5, 1.0, 1, 0, 0, 0]},
]
#: the arm reaching to the base's left (q1 = +90°), shoulder and elbow opened
ARM_LEFT = [1.57, 0.6, 1.2, 0.0, 0.3, 0.0]


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _problem(unknown="observe", **world):
    """A 5 x 3 m room mapped by one Kinect frame from the start, facing +x."""
    data = {
        "start": {"base": [3.4, 1.0, 0.0]},
        "goal": {"end_effector": {"position": [2.5, 1.9, 0.6]}},
        "world": {
            "bounds": [[0, 0, 0], [5, 3, 2]],
            "obstacles": WALLS,
            "sensing": {"mode": "kinect", "views": [[3.4, 1.0, 0.0]]},
            "unknown": unknown,
            **world,
        },
    }
    return Problem.from_dict(data)


def _fused(grid, robot, prims, qs):
    """A copy of ``grid`` with the frames a Kinect renders of ``prims`` at ``qs`` fused."""
    g = copy.deepcopy(grid)
    for q in qs:
        T = robot.camera_pose(q)
        g.integrate_depth(render_depth(prims, T, robot.kinect), robot.kinect, T)
    return g


def _observed(grid, flat):
    """Bool: the voxels ``flat`` hold evidence (seen free, or a return in them)."""
    lo = grid.logodds.reshape(-1)[flat]
    return (lo < grid.l_free) | (lo > grid.l_occ)


def test_a_bad_unknown_names_the_field_and_the_three_choices():
    with pytest.raises(InputError) as err:
        _problem(unknown="peek")
    msg = str(err.value)
    assert "world.unknown" in msg
    for word in ("free", "occupied", "observe"):
        assert word in msg


def test_observe_plans_through_unseen_space_as_free(robot):
    """The map of ``observe`` counts unseen voxels as free, as ``free`` does."""
    a = build_world(_problem("observe"), robot)
    b = build_world(_problem("free"), robot)
    assert a.unknown_as == b.unknown_as == "free"
    assert np.array_equal(
        a.sdf.query(a.grid.flat_centres(np.arange(0, a.grid.logodds.size, 97))),
        b.sdf.query(b.grid.flat_centres(np.arange(0, b.grid.logodds.size, 97))),
    )


def test_the_view_turns_the_camera_onto_a_region_the_drive_never_sees(robot):
    """A drive in reverse along -x, the arm unfolding to the left at its end: the
    drive's camera (facing +x, away from where it goes) never shows the target region,
    so the view turns the base at a pose of the drive; a frame rendered from the view
    pose of the true room observes most of the region (the fusion, not the prediction,
    decides), the drive's frames little."""
    problem = _problem()
    world = build_world(problem, robot)
    grid = world.grid
    _, verifier = WorldIndex(world).context(robot, 0.05)
    q0 = robot.home([3.4, 1.0, 0.0])
    q_goal = np.r_[2.2, 1.0, 0.0, ARM_LEFT]
    knots = np.column_stack([np.linspace(3.4, 2.2, 40), np.ones(40), np.zeros(40)])
    seed = build_seed(knots, q0, q_goal, 0.4)
    view = choose_view(grid, robot, verifier, 0.05, None, seed, q_goal)
    assert view.added, view.reason
    assert abs(view.turn_rad) > 0.3  # the drive alone does not show it: a turn
    assert len(view.region) > 50
    # the view pose is on the drive, before the arm unfolds, the arm tucked
    assert np.allclose(view.q_view[3:], q0[3:])
    assert 2.2 - 1e-9 <= view.q_view[0] <= 3.4 and view.q_view[1] == pytest.approx(1.0)
    c = grid.flat_centres(view.region)
    T = robot.camera_pose(view.q_view)
    assert in_frustum(T, robot.kinect, c, near=0.0).mean() > 0.9
    drive = seed[: int(np.argmax(np.abs(seed[:, 3:] - q0[3:]).max(1) > 1e-9))]
    before = _observed(_fused(grid, robot, world.primitives, drive[::4]), view.region).mean()
    after = _observed(_fused(grid, robot, world.primitives, [view.q_view]), view.region).mean()
    assert before < 0.3
    assert after > 0.8, after
    # the estimate the view was chosen on does not promise more than the frame shows
    assert 0.5 < view.covered <= after + 0.05


def test_the_prediction_observes_what_a_rendered_frame_carves(robot):
    """Of the unseen voxels in front of a camera, those :func:`observed_from` predicts a
    frame observes (known surfaces only) are carved by a rendered frame of the room."""
    world = build_world(_problem(), robot)
    grid = world.grid
    q = robot.home([2.0, 1.0, 2.5])
    lo = grid.logodds.reshape(-1)
    flat = np.flatnonzero((lo >= grid.l_free) & (lo <= grid.l_occ))
    c = grid.flat_centres(flat)
    T = robot.camera_pose(q)
    near = np.linalg.norm(c - T[:3, 3], axis=1) < 4.2
    flat, c = flat[near], c[near]
    pred = observed_from(grid, robot.kinect, [T], c, unknown_returns=False)
    carved = _observed(_fused(grid, robot, world.primitives, [q]), flat)
    assert pred.sum() > 200
    assert (pred & carved).sum() / pred.sum() > 0.9


def _approach_region(grid, robot, Q):
    """Flat indices of the unseen voxels at most the camera's height the arm sweeps from
    the start of the final approach (its report's definition) to the end."""
    from wbmp.perception.unseen import arm_spheres, arm_voxels
    from wbmp.planning.verify.observe_report import approach_start

    k = approach_start(Q)
    mask = arm_spheres(robot)
    flat = np.unique(
        np.concatenate([arm_voxels(grid, robot, Q[r], mask) for r in range(k, len(Q), 4)])
    )
    lo = grid.logodds.reshape(-1)[flat]
    flat = flat[(lo >= grid.l_free) & (lo <= grid.l_occ)]
    return k, flat[grid.flat_centres(flat)[:, 2] <= robot.camera_pose(Q[0])[2, 3]]


def test_solve_with_observe_looks_at_the_target_before_the_arm_unfolds(robot):
    """problems/observe_low_table.yaml: with ``free`` the arm unfolds at once into space
    no frame has seen; with ``observe`` the base first turns so that the target lies in
    the camera's frustum, the arm unfolds after that view, and frames rendered of the true
    room from the poses before the final approach observe much more of the space it sweeps."""
    from wbmp.planning.planner import Planner

    path = Path(__file__).resolve().parents[1] / "problems" / "observe_low_table.yaml"
    planner = Planner(robot)
    sols = {}
    for mode in ("free", "observe"):
        text = path.read_text().replace("unknown: observe", f"unknown: {mode}")
        sols[mode] = planner.plan(Problem.from_dict(yaml.safe_load(text), source=path))
    obs, free = sols["observe"], sols["free"]
    assert obs.success and free.success
    m = obs.metrics.extra
    assert m["observed_view_added"] and abs(m["observed_view_turn_rad"]) > 0.3
    assert m["observed_view_t_s"] < m["approach_start_t_s"]
    target = np.asarray(obs.problem_spec.goal.end_effector.position, float)[None]
    tr = obs.trajectory
    j = int(np.argmin(np.abs(tr.t - m["observed_view_t_s"])))
    assert in_frustum(robot.camera_pose(tr.q[j]), robot.kinect, target, near=0.0)[0]
    k_free, _ = _approach_region(free.world.grid, robot, free.trajectory.q)
    assert not any(
        in_frustum(robot.camera_pose(q), robot.kinect, target, near=0.0)[0]
        for q in free.trajectory.q[: k_free + 1]
    )
    cover = {}
    for mode, sol in sols.items():
        grid, Q = sol.world.grid, sol.trajectory.q
        k, flat = _approach_region(grid, robot, Q)
        fused = _fused(grid, robot, sol.world.primitives, Q[: k + 1 : 10])
        cover[mode] = _observed(fused, flat).mean()
    assert cover["free"] < 0.1
    assert cover["observe"] > cover["free"] + 0.3, cover
