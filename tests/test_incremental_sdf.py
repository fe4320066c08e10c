"""The incremental SDF update equals a full rebuild (clipped to the truncation)."""

from __future__ import annotations

import numpy as np

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics, KinectNoise
from wbmp.perception.incremental import MapFusion, update_sdf
from wbmp.perception.primitives import primitive_from_spec, primitives_from_problem
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import sdf_mask
from wbmp.problem import ObstacleSpec, Problem


def _full(mask, res, trunc):
    return np.clip(SignedDistanceField.from_occupancy(mask, np.zeros(3), res).values, -trunc, trunc)


def test_update_equals_rebuild_on_random_changes():
    rng = np.random.default_rng(3)
    shape, res, trunc = (60, 50, 24), 0.05, 0.3
    mask = np.zeros(shape, bool)
    mask[10:20, 10:30, :12] = True
    mask[40:45, 5:45, :] = True
    values = _full(mask, res, trunc)
    for _ in range(4):
        new = mask.copy()
        lo = rng.integers(0, [50, 40, 16])
        new[lo[0] : lo[0] + 8, lo[1] : lo[1] + 6, lo[2] : lo[2] + 5] ^= True  # add or carve
        idx = tuple(rng.integers(0, s, 15) for s in shape)
        new[idx] ^= True  # scattered single-voxel noise
        flip, boxes = update_sdf(values, mask, new, res, trunc)
        assert flip.sum() > 0 and boxes
        np.testing.assert_array_equal(values, _full(new, res, trunc))
        mask = new


def test_world_integrate_depth_sees_a_new_box_and_matches_rebuild():
    problem = Problem.from_dict(
        {
            "start": {"base": [1.0, 2.0, 0.0]},
            "goal": {"base": [4.0, 2.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [5, 4, 2]], "sensing": {"mode": "exact"}},
        }
    )
    world = build_world(problem)
    box = ObstacleSpec(type="box", size=[0.4, 0.4, 0.6], pose=[2.5, 2.0, 0.3, 1, 0, 0, 0])
    prims = [*primitives_from_problem(problem), primitive_from_spec(box)]
    from wbmp.robot import load_robot

    robot = load_robot(problem.robot_path)
    T = robot.camera_pose(robot.home(base=(1.0, 2.0, 0.0)))
    before = world.sdf.query(np.array([[2.32, 2.0, 0.3]]))[0]
    fusion = MapFusion(world)
    for k in range(3):
        depth = render_depth(prims, T, KinectIntrinsics(), noise=KinectNoise(), seed=k)
        changed = fusion.integrate(depth, T)
    assert changed.lo is not None or changed.flipped == 0
    after = world.sdf.query(np.array([[2.32, 2.0, 0.3]]))[0]
    assert before > 0.25 and after < 0.03  # the box's seen face is now an obstacle surface
    ref = _full(sdf_mask(world.grid, "free"), world.resolution, 0.3)
    np.testing.assert_array_equal(world.sdf.values, ref)


def test_shadow_marks_the_unseen_back_of_a_new_box_until_seen_free():
    problem = Problem.from_dict(
        {
            "start": {"base": [1.0, 2.0, 0.0]},
            "goal": {"base": [4.0, 2.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [5, 4, 2]], "sensing": {"mode": "exact"}},
        }
    )
    from wbmp.robot import load_robot

    robot = load_robot(problem.robot_path)
    box = ObstacleSpec(type="box", size=[0.4, 0.4, 0.6], pose=[2.5, 2.0, 0.3, 1, 0, 0, 0])
    prims = [*primitives_from_problem(problem), primitive_from_spec(box)]
    T = robot.camera_pose(robot.home(base=(1.0, 2.0, 0.0)))
    depth = render_depth(prims, T, KinectIntrinsics())
    inside = np.array([[2.55, 2.0, 0.3]])  # 0.25 m behind the seen face, never observed
    worlds = {}
    for shadow in (0.0, 0.4):
        world = build_world(problem)
        MapFusion(world).integrate(depth, T, shadow=shadow)
        worlds[shadow] = world
    assert worlds[0.0].sdf.query(inside)[0] > 0.1  # without: the back of the box is free
    assert worlds[0.4].sdf.query(inside)[0] < 0.0  # with: it counts as an obstacle
    ref = _full(sdf_mask(worlds[0.4].grid, "free"), worlds[0.4].resolution, 0.3)
    np.testing.assert_array_equal(worlds[0.4].sdf.values, ref)
