"""A change that only frees space never breaks a valid motion (docs/replanning.md).

Real Kinect frames (rendered depth of real primitives) fused by the real MapFusion:
a frame that only carves space adds no obstacle voxel and cannot open the trigger;
and a run whose only event removes an obstacle keeps its first motion, unchanged.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics
from wbmp.perception.incremental import MapFusion
from wbmp.perception.primitives import primitive_from_spec, primitives_from_problem
from wbmp.perception.simulate import render_depth
from wbmp.problem import ObstacleSpec, Problem
from wbmp.robot import load_robot
from wbmp.run import run
from wbmp.run.loop import RUN_P_HIT, RUN_P_MISS
from wbmp.run.policy import TriggerGate, old_motion_holds

DYN = Path(__file__).resolve().parents[1] / "problems" / "dynamic"


def test_a_frame_that_only_frees_space_does_not_open_the_trigger():
    problem = Problem.from_dict(
        {
            "start": {"base": [1.0, 2.0, 0.0]},
            "goal": {"base": [4.0, 2.0, 0.0]},
            "world": {"bounds": [[0, 0, 0], [5, 4, 2]], "sensing": {"mode": "exact"}},
        }
    )
    world = build_world(problem)
    world.grid.use_sensor_model(RUN_P_HIT, RUN_P_MISS)  # the run's frames
    box = ObstacleSpec(type="box", size=[0.4, 0.4, 0.6], pose=[2.5, 2.0, 0.3, 1, 0, 0, 0])
    room = primitives_from_problem(problem)
    robot = load_robot(problem.robot_path)
    T = robot.camera_pose(robot.home(base=(1.0, 2.0, 0.0)))
    fusion, gate = MapFusion(world), TriggerGate()
    with_box = [*room, primitive_from_spec(box)]
    seen = fusion.integrate(render_depth(with_box, T, KinectIntrinsics()), T)
    gate.observe(seen)
    assert seen.added > 0 and gate.triggers(-0.1)  # the box appeared: news
    gate.clear()
    for _ in range(3):  # the box is taken away: frames only free its voxels
        gone = fusion.integrate(render_depth(room, T, KinectIntrinsics()), T)
        gate.observe(gone)
    assert gone.added == 0
    assert not gate.triggers(-1.0)  # whatever the check says, no obstacle came
    gate.observe(seen)
    gate.judge(-0.03)  # a graze answered by keeping the motion ...
    assert not gate.triggers(-0.035)
    gate.observe(seen)
    assert not gate.triggers(-0.035) and gate.triggers(-0.045)  # ... only deeper is news


def test_a_failed_replan_keeps_an_old_motion_that_only_grazes_far_ahead():
    assert old_motion_holds(-0.03, t_first=6.0, t_now=2.0, stop_s=0.8, graze=0.05)
    assert not old_motion_holds(-0.08, t_first=6.0, t_now=2.0, stop_s=0.8, graze=0.05)  # deep
    assert not old_motion_holds(-0.03, t_first=3.0, t_now=2.0, stop_s=0.8, graze=0.05)  # near


def test_an_obstacle_removed_never_triggers_a_replan():
    r = run(DYN / "box_removed.yaml")  # Kinect noise on, as every run
    assert r.status == "solved" and r.replans == []
    np.testing.assert_array_equal(r.trajectory.q, r.first.trajectory.q)  # the first motion
