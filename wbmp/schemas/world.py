"""The ``world:`` part of the problem schema (docs/design.md §3): bounds, obstacles, data files.

Re-exported by :mod:`wbmp.problem`; see there for the loader.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.mapfile import read_meta
from wbmp.perception.world_map import UNKNOWN_MODES
from wbmp.schemas import checks as io
from wbmp.schemas.checks import Spec, choice, existing_file, number, pose7, vector
from wbmp.schemas.checks import setattr_frozen as _set
from wbmp.schemas.events import check_event_names, parse_events
from wbmp.schemas.obstacle import ObstacleSpec
from wbmp.schemas.rosbag import RosbagSpec

IDENTITY_POSE = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True, eq=False)
class CameraIntrinsics(Spec):
    """Pinhole intrinsics of a depth camera in pixels."""

    fx: float
    fy: float
    cx: float
    cy: float

    def __post_init__(self):
        for name in ("fx", "fy"):
            _set(self, name, number(getattr(self, name), name, positive=True))
        for name in ("cx", "cy"):
            _set(self, name, number(getattr(self, name), name, minimum=0.0))


#: Kinect v1 depth intrinsics (Table 3.1).
KINECT_V1 = CameraIntrinsics(525.0, 525.0, 319.5, 239.5)


def _intrinsics(value) -> CameraIntrinsics:
    if isinstance(value, CameraIntrinsics):
        return value
    if value == "kinect_v1":
        return KINECT_V1
    if isinstance(value, Mapping):
        return CameraIntrinsics.from_dict(value, "intrinsics")
    raise InputError(
        f"expected 'kinect_v1' or a mapping {{fx, fy, cx, cy}}, got {io.describe(value)}",
        field="intrinsics",
    )


@dataclass(frozen=True, eq=False)
class DepthFrameSpec(Spec):
    """A recorded depth image with its camera pose in world.

    Attributes
    ----------
    depth : Path
        16-bit depth image (PNG/PGM); must exist.
    pose : ndarray, shape (7,)
        Optical-frame pose in world (x right, y down, z forward).
    depth_scale : float
        Raw units per metre (5000 for TUM-style PNG, 1000 for millimetres).
    intrinsics : CameraIntrinsics
        ``"kinect_v1"`` or a mapping ``{fx, fy, cx, cy}`` in pixels.
    """

    depth: object
    pose: object
    depth_scale: float = 5000.0
    intrinsics: object = "kinect_v1"

    def __post_init__(self):
        _set(self, "depth", existing_file(self.depth, "depth"))
        _set(self, "pose", pose7(self.pose, "pose"))
        _set(self, "depth_scale", number(self.depth_scale, "depth_scale", positive=True))
        _set(self, "intrinsics", _intrinsics(self.intrinsics))


@dataclass(frozen=True, eq=False)
class PointCloudSpec(Spec):
    """A point cloud file (.ply, .pcd, .npy) in its sensor frame, with the sensor pose in world."""

    file: object
    pose: object = IDENTITY_POSE

    def __post_init__(self):
        path = existing_file(self.file, "file")
        if path.suffix.lower() not in (".ply", ".pcd", ".npy"):
            raise InputError(f"expected a .ply, .pcd or .npy file, got {path.name!r}", field="file")
        _set(self, "file", path)
        _set(self, "pose", pose7(self.pose, "pose"))


@dataclass(frozen=True, eq=False)
class SensingSpec(Spec):
    """How the planner learns the primitives.

    Attributes
    ----------
    mode : str
        ``"kinect"`` (simulate Kinect frames from ``views``) or ``"exact"`` (voxelise).
    views : tuple of ndarray (3,)
        Base poses ``[x, y, theta]`` where frames are taken; empty: the planner chooses
        (the start pose at least).
    rate : float
        Hz of the robot's own Kinect frames during ``wbmp run`` (docs/design.md §3.2).
    """

    mode: str = "kinect"
    views: tuple = ()
    rate: float = 5.0

    def __post_init__(self):
        choice(self.mode, "mode", ("kinect", "exact"))
        _set(self, "rate", number(self.rate, "rate", positive=True))
        views = io.sequence(self.views, "views")
        _set(self, "views", tuple(vector(v, 3, f"views[{i}]") for i, v in enumerate(views)))


@dataclass(frozen=True, eq=False)
class WorldSpec(Spec):
    """The planning volume and every source of obstacles.

    Attributes
    ----------
    bounds : tuple of two ndarray (3,)
        ``(lo, hi)`` corners of the planning volume in m, ``hi > lo``; may be left
        out with ``map`` (taken from the file, which it must equal when given).
    resolution : float
        Voxel edge in m (default 0.05; with ``map``, the file's).
    obstacles : tuple of ObstacleSpec
    occupancy_map : Path or None
        ROS map_server YAML, extruded to ``wall_height`` m.
    wall_height : float
    depth_frames : tuple of DepthFrameSpec
    point_clouds : tuple of PointCloudSpec
    sensing : SensingSpec
    unknown : str
        ``"free"``, ``"occupied"`` or ``"observe"``: how unseen voxels count
        (``observe``: as free, but the arm's final approach only in observed space,
        docs/observe.md).
    events : tuple of EventSpec
        Scene changes during ``wbmp run`` (docs/design.md §3.2); ignored by ``wbmp solve``.
    map : Path or None
        A prebuilt map file (``wbmp map build``, docs/design.md §3.1) used instead of
        ``occupancy_map`` / ``depth_frames`` / ``point_clouds`` / sensed obstacles;
        ``obstacles`` then only serve as ground truth.
    rosbag : RosbagSpec or None
        Depth images and camera poses from a ROS recording (docs/design.md §3.3),
        fused like ``depth_frames``.
    """

    bounds: object = None
    resolution: float = None
    obstacles: tuple = ()
    occupancy_map: object = None
    wall_height: float = 2.0
    depth_frames: tuple = ()
    point_clouds: tuple = ()
    sensing: object = field(default_factory=SensingSpec)
    unknown: str = "free"
    events: tuple = ()
    map: object = None
    rosbag: object = None

    MAX_VOXELS = 200_000_000

    def __post_init__(self):
        if self.map is not None:
            self._take_from_map()
        if self.bounds is None:
            raise InputError("missing field (or give a prebuilt `map`)", field="bounds")
        self._check_bounds()
        res = 0.05 if self.resolution is None else self.resolution
        res = number(res, "resolution", positive=True)
        _set(self, "resolution", res)
        cells = float(np.prod(np.ceil((self.bounds[1] - self.bounds[0]) / res)))
        if cells > self.MAX_VOXELS:
            raise InputError(
                f"{res} m gives {cells:.3g} voxels; expected at most "
                f"{self.MAX_VOXELS:.0e} (use a coarser resolution)",
                field="resolution",
            )
        _set(self, "obstacles", io.specs(self.obstacles, "obstacles", ObstacleSpec))
        _set(self, "depth_frames", io.specs(self.depth_frames, "depth_frames", DepthFrameSpec))
        _set(self, "point_clouds", io.specs(self.point_clouds, "point_clouds", PointCloudSpec))
        if self.rosbag is not None:
            _set(self, "rosbag", io.spec(self.rosbag, "rosbag", RosbagSpec))
        if self.occupancy_map is not None:
            _set(self, "occupancy_map", existing_file(self.occupancy_map, "occupancy_map"))
        _set(self, "wall_height", number(self.wall_height, "wall_height", positive=True))
        _set(self, "sensing", io.spec(self.sensing, "sensing", SensingSpec))
        choice(self.unknown, "unknown", UNKNOWN_MODES)
        _set(self, "events", parse_events(self.events, "events"))
        check_event_names(self.obstacles, self.events)

    def _take_from_map(self):
        """Bounds and resolution from the ``map`` file; other map sources are refused."""

        path = existing_file(self.map, "map")
        _set(self, "map", path)
        for name in ("occupancy_map", "depth_frames", "point_clouds", "rosbag"):
            if getattr(self, name):
                raise InputError(f"a prebuilt map replaces {name}; give one of them", field=name)
        meta = read_meta(path)
        lo, hi = (np.asarray(b, float) for b in meta["bounds"])
        if self.bounds is None:
            _set(self, "bounds", (lo, hi))
        else:
            self._check_bounds()
            if not (np.allclose(self.bounds[0], lo) and np.allclose(self.bounds[1], hi)):
                raise InputError(
                    f"bounds {np.asarray(self.bounds[0]).tolist()} .. "
                    f"{np.asarray(self.bounds[1]).tolist()} differ from the map file's "
                    f"{lo.tolist()} .. {hi.tolist()} ({path})",
                    field="bounds",
                )
        if self.resolution is None:
            _set(self, "resolution", float(meta["resolution"]))
        elif not np.isclose(number(self.resolution, "resolution"), meta["resolution"]):
            raise InputError(
                f"resolution {self.resolution} differs from the map file's "
                f"{meta['resolution']} ({path})",
                field="resolution",
            )

    def _check_bounds(self):
        rows = io.sequence(self.bounds, "bounds", length=2, what="[[x, y, z], [x, y, z]]")
        lo, hi = (vector(r, 3, f"bounds[{i}]") for i, r in enumerate(rows))
        if np.any(hi <= lo):
            raise InputError(
                f"expected upper corner > lower corner on every axis, got "
                f"{lo.tolist()} .. {hi.tolist()}",
                field="bounds",
            )
        _set(self, "bounds", (lo, hi))

    def contains(self, point, planar: bool = False) -> bool:
        """True when ``point`` (3,) — or its x, y when ``planar`` — lies inside ``bounds``."""
        n = 2 if planar else 3
        p = np.asarray(point, dtype=float)[:n]
        return bool(np.all(p >= self.bounds[0][:n]) and np.all(p <= self.bounds[1][:n]))
