"""One world per map source in a process: :func:`world_key` (the planner keeps the worlds and
their indexes by it: :class:`wbmp.planning.index.IndexedWorlds`).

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

from wbmp.perception.mapfile import file_sha256, source_digest, source_files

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
