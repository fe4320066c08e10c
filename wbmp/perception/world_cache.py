"""One world per map source in a process: :func:`world_key` and :class:`WorldCache`.

Many problems in one house imply the same world. :func:`world_key` hashes
everything :func:`wbmp.perception.build_world` reads — the ``world:`` spec with
every data file replaced by the SHA-256 of its content (ROS map YAML and image,
depth frames, clouds, a prebuilt ``world.map``), and, when Kinect frames are
simulated, the robot model and the seed — so two problems with equal keys get
the same :class:`~wbmp.perception.World` object, and with it the planner's
per-world index (costmap, verifier mesh) built once. A file edited between two
problems changes the key: the world is rebuilt, never served stale.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections import OrderedDict

from wbmp.perception.build import build_world
from wbmp.perception.mapfile import file_sha256, source_digest, source_files

log = logging.getLogger("wbmp")

#: world fields that name files (replaced by content hashes in the key)
_PATH_FIELDS = ("occupancy_map", "map")


def world_key(problem) -> str:
    """Hex digest identifying the world ``problem`` implies (see the module docstring)."""
    w = problem.world
    d = w.to_dict()
    for name in _PATH_FIELDS:
        d.pop(name, None)
    for item in d.get("depth_frames") or ():
        item.pop("depth", None)
    for item in d.get("point_clouds") or ():
        item.pop("file", None)
    if d.get("rosbag"):
        d["rosbag"].pop("path", None)
    d["_sources"] = [source_digest(f) for f in source_files(w)]
    if w.obstacles and w.sensing.mode == "kinect" and getattr(w, "map", None) is None:
        d["_robot"] = file_sha256(problem.robot_path)
        d["_seed"] = int(problem.options.seed)
        if not w.sensing.views:  # the one simulated view is taken at the start base
            d["_start_base"] = [float(v) for v in problem.start.base]
    text = json.dumps(d, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


class WorldCache:
    """The last ``maxsize`` worlds built in this process, keyed by :func:`world_key`.

    Parameters
    ----------
    maxsize : int
        Worlds kept (a 25 × 25 m house at 5 cm with its index is ~0.3 GB).
    """

    def __init__(self, maxsize: int = 2):
        if int(maxsize) < 1:
            raise ValueError(f"WorldCache: maxsize must be >= 1, got {maxsize}")
        self.maxsize = int(maxsize)
        self._worlds: OrderedDict = OrderedDict()
        self.hits = 0
        self.builds = 0

    def get(self, problem, robot=None, progress=None):
        """``(world, built)``: the world of ``problem``, built only when not cached."""
        key = world_key(problem)
        if key in self._worlds:
            self._worlds.move_to_end(key)
            self.hits += 1
            log.info("%s: world reused (built once for this map source)", problem.name)
            return self._worlds[key], False
        t = time.perf_counter()
        world = build_world(problem, robot, progress=progress)
        self.builds += 1
        log.info("%s: world built in %.2f s", problem.name, time.perf_counter() - t)
        self._worlds[key] = world
        while len(self._worlds) > self.maxsize:
            self._worlds.popitem(last=False)
        return world, True

    def __len__(self) -> int:
        return len(self._worlds)
