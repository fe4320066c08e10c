"""What the judge measures a motion against, built once per problem: :class:`JudgeContext`.

* the map's occupied cells (:class:`~wbmp.judge.voxels.VoxelObstacles`), built
  from the problem's map data alone (``occupancy_map``, ``map``,
  ``depth_frames``, ``point_clouds``, ``rosbag``: the problem without its obstacles), with
  ``world.unknown`` deciding unseen cells; none when the problem gives no map
  data (its primitives are then the truth, see ``JudgeOptions.map_cells``);
* the true primitives (:class:`~wbmp.judge.obstacles.PrimitiveObstacle`), each
  with the time intervals it is present in (``world.obstacles`` changed by
  ``world.events``; a moved obstacle is a new primitive from its move on);
* the robot's collision geometry (:class:`~wbmp.judge.collision.RobotGeometry`).

A context is an object its caller owns (the bench keeps one per problem file);
nothing is cached anywhere else.
"""

from __future__ import annotations

import numpy as np

from wbmp.judge.collision import RobotGeometry
from wbmp.judge.obstacles import PrimitiveObstacle
from wbmp.judge.voxels import VoxelObstacles
from wbmp.perception import build_world
from wbmp.perception.primitives import primitive_from_spec
from wbmp.perception.world_map import sdf_mask
from wbmp.robot import load_robot
from wbmp.schemas.events import event_times, obstacles_at


def has_map_data(problem) -> bool:
    """The problem gives map data besides its primitives."""
    w = problem.world
    return bool(
        w.map is not None
        or w.occupancy_map is not None
        or w.depth_frames
        or w.point_clouds
        or w.rosbag is not None
    )


def _map_cells(problem, robot, mode: str, world=None):
    """The map's occupied cells as :class:`VoxelObstacles`, or None."""

    w = problem.world
    if mode == "never" or (mode == "auto" and not has_map_data(problem)):
        return None
    if world is None or (w.obstacles and has_map_data(problem)):
        source = problem
        if has_map_data(problem) and (w.obstacles or w.events):
            source = problem.with_world(obstacles=(), events=())
        world = build_world(source, robot)
    g = world.grid
    return VoxelObstacles(sdf_mask(g, world.unknown_as), g.origin, g.resolution, "the map")


def _primitives(problem):
    """[(PrimitiveObstacle, [(t_from, t_to), ...])] over the motion's time (s)."""

    w = problem.world
    names = {}
    for i, o in enumerate(w.obstacles):
        names[o] = o.name or f"obstacle {i} ({o.type})"
    for e in w.events:
        if e.add is not None:
            names[e.add] = e.add.name or f"obstacle added at t = {e.at:g} s ({e.add.type})"
    times = [0.0, *[t for t in event_times(w.events) if t > 0.0]]
    out = {}
    for k, t0 in enumerate(times):
        t1 = times[k + 1] if k + 1 < len(times) else np.inf
        for spec in obstacles_at(w.obstacles, w.events, t0):
            if spec not in out:
                name = names.get(spec) or spec.name or f"a {spec.type}"
                if spec not in names and spec.name:
                    name = f"{spec.name} (moved)"
                out[spec] = (PrimitiveObstacle(primitive_from_spec(spec), name), [])
            out[spec][1].append((t0, t1))
    return list(out.values())


class JudgeContext:
    """Everything the judge needs about one problem, built once (see the module docstring).

    Parameters
    ----------
    problem : wbmp.problem.Problem
    robot : wbmp.robot.Robot, optional
        Loaded from ``problem.robot`` when None.
    map_cells : str
        ``JudgeOptions.map_cells``.
    world : wbmp.perception.World, optional
        A world already built for ``problem`` (saves rebuilding it from data files);
        used only when the problem has no primitives in it.
    """

    def __init__(self, problem, robot=None, map_cells: str = "auto", world=None):
        if robot is None:
            robot = load_robot(problem.robot_path)
        self.problem, self.robot, self.map_cells = problem, robot, map_cells
        self.geometry = RobotGeometry(robot)
        self.map = _map_cells(problem, robot, map_cells, world)
        self.truth = _primitives(problem)
