"""Model and data apart: a frozen World, its planning index, and a run's fusion of frames."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics
from wbmp.perception.costmap import BaseCostmap, band_blocked, footprint_clearance
from wbmp.perception.incremental import MapFusion
from wbmp.perception.primitives import primitive_from_spec, primitives_from_problem
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import sdf_mask
from wbmp.planning.index import WorldIndex
from wbmp.problem import ObstacleSpec, Problem
from wbmp.robot import load_robot

START = (1.0, 2.0, 0.0)


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _room():
    return Problem.from_dict(
        {
            "start": {"base": list(START)},
            "goal": {"base": [4.0, 2.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [5, 4, 2]], "sensing": {"mode": "exact"}},
        }
    )


def test_the_world_is_a_value(robot):
    world = build_world(_room(), robot)
    with pytest.raises(dataclasses.FrozenInstanceError):
        world.primitives = []
    bare = dataclasses.replace(world, primitives=[])
    assert bare.grid is world.grid and bare.primitives == []


def test_the_index_sees_a_fused_box_only_after_map_changed(robot):
    """A box fused into the map is an obstacle to the contexts built after
    ``map_changed``; the ones built before keep the old map (their owner decides)."""
    problem = _room()
    world = build_world(problem, robot)
    index = WorldIndex(world)
    before, _ = index.context(robot, 0.05)
    pose = np.array([[2.3, 2.0, 0.0]])  # the base just in front of the box's seen face
    circles = np.asarray(robot.footprint_circles, float)
    assert footprint_clearance(before.costmap, circles, pose)[0] > 0.1
    box = ObstacleSpec(type="box", size=[0.4, 0.6, 0.3], pose=[2.8, 2.0, 0.15, 1, 0, 0, 0])
    prims = [*primitives_from_problem(problem), primitive_from_spec(box)]
    T = robot.camera_pose(robot.home(base=START))
    fusion = MapFusion(world)
    for _ in range(3):  # the mapping sensor model needs more than one hit on known free space
        region = fusion.integrate(render_depth(prims, T, KinectIntrinsics()), T)
    assert region.changed or fusion.mask.any()
    same, _ = index.context(robot, 0.05)
    assert same is before  # nothing told the index yet
    index.map_changed()
    after, _ = index.context(robot, 0.05)
    assert after is not before
    assert footprint_clearance(after.costmap, circles, pose)[0] < 0.0  # the box blocks it
    # the costmap a run keeps (the band over the changed columns) is the index's own rule
    g = world.grid
    kept = BaseCostmap.from_blocked(band_blocked(g, world.unknown_as), g.origin[:2], g.resolution)
    whole = BaseCostmap.from_mask3d(sdf_mask(g, world.unknown_as), g.origin, g.resolution)
    np.testing.assert_array_equal(kept.blocked, whole.blocked)
    np.testing.assert_array_equal(after.costmap.blocked, whole.blocked)
