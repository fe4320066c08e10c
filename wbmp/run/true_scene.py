"""The true scene over time and the robot's own Kinect frames of it."""

from __future__ import annotations

import numpy as np

from wbmp.perception.camera import KinectIntrinsics, KinectNoise
from wbmp.perception.primitives import primitive_from_spec
from wbmp.perception.simulate import render_depth
from wbmp.schemas.events import event_times, obstacles_at


class TrueScene:
    """Ground-truth primitives of a problem at any time (``world.obstacles`` + ``world.events``).

    The primitives of each interval between event times are built once.
    """

    def __init__(self, world_spec):
        self.spec = world_spec
        self.times = [0.0, *[t for t in event_times(world_spec.events) if t > 0.0]]
        self._cache = {}

    def epoch(self, t: float) -> int:
        """Index of the interval of constant scene holding time ``t`` s."""
        return int(np.searchsorted(self.times, t, side="right") - 1)

    def primitives(self, t: float) -> list:
        """Primitives (Box / Cylinder / Sphere) present at time ``t`` s."""
        k = max(self.epoch(t), 0)
        if k not in self._cache:
            specs = obstacles_at(self.spec.obstacles, self.spec.events, self.times[k])
            self._cache[k] = [primitive_from_spec(o) for o in specs]
        return self._cache[k]

    def specs(self, t: float) -> list:
        """ObstacleSpecs present at time ``t`` s."""
        return obstacles_at(self.spec.obstacles, self.spec.events, t)


def robot_frame(scene: TrueScene, robot, q, t: float, seed: int, noise: bool = True):
    """(depth (480, 640) m, T_world_cam (4, 4)) the robot's Kinect takes at ``q`` at time ``t``."""
    T = robot.camera_pose(q)
    intr = KinectIntrinsics.from_any(getattr(robot, "kinect", None))
    depth = render_depth(
        scene.primitives(t), T, intr, noise=KinectNoise() if noise else None, seed=seed
    )
    return depth, T
