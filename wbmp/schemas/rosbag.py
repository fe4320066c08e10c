"""``world.rosbag`` of the problem schema (docs/design.md §3.3): a ROS recording of depth images.

Only the fields are checked here (the path exists and is a bag, topics are
names, numbers are in range); what the bag holds is checked when it is read
(:mod:`wbmp.perception.rosbag`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from wbmp.errors import InputError, describe
from wbmp.schemas.checks import Spec, existing_path, integer, number
from wbmp.schemas.checks import setattr_frozen as _set

#: ROS 2 storage files a bag folder may hold next to its metadata.yaml.
ROS2_STORAGE = (".db3", ".mcap")


def bag_path(value, name="path") -> Path:
    """The absolute path of a bag: a ROS 1 ``.bag`` file or a ROS 2 bag folder.

    A ``.db3`` / ``.mcap`` file inside a ROS 2 bag folder stands for its folder.
    """
    path, is_dir = existing_path(value, name, "bag")
    if not is_dir and path.suffix.lower() in ROS2_STORAGE:
        path = path.parent
        is_dir = True
    if is_dir:
        if path.suffix.lower() == ".bag":  # rosbags tells ROS 1 from ROS 2 by this suffix
            raise InputError(
                f"{path} is a folder named like a ROS 1 .bag file; rename the ROS 2 bag folder "
                "(without the .bag suffix)",
                field=name,
            )
        if not (path / "metadata.yaml").is_file():
            raise InputError(
                f"{path} is a folder without metadata.yaml; expected a ROS 2 bag folder "
                "or a ROS 1 .bag file",
                field=name,
            )
        return path
    if path.suffix.lower() != ".bag":
        raise InputError(
            f"{path.name!r} is neither a ROS 1 .bag file nor a ROS 2 bag folder "
            "(with metadata.yaml and a .db3 or .mcap file)",
            field=name,
        )
    return path


def topic_name(value, name) -> str:
    """A ROS topic name with its leading ``/`` (``camera/depth`` -> ``/camera/depth``)."""
    if not isinstance(value, str) or not value.strip() or any(c.isspace() for c in value):
        raise InputError(
            f"expected a topic name such as /camera/depth/image_raw, got {describe(value)}",
            field=name,
        )
    return "/" + value.strip().lstrip("/")


@dataclass(frozen=True, eq=False)
class RosbagSpec(Spec):
    """Depth images and camera poses from a ROS bag (docs/design.md §3.3).

    Attributes
    ----------
    path : Path
        ROS 1 ``.bag`` file or ROS 2 bag folder (``metadata.yaml`` with a
        ``.db3`` or ``.mcap`` file).
    depth_topic : str
        ``sensor_msgs/Image`` topic, 16UC1 (mm) or 32FC1 (m).
    camera_info_topic : str or None
        ``sensor_msgs/CameraInfo`` topic whose K gives the intrinsics; None: the
        Kinect v1 model (docs/design.md §2).
    world_frame : str
        tf frame the map is built in (default ``odom``, REP 105).
    every : int
        Use every k-th image of the time window (>= 1).
    start, end : float or None
        Time window in s from the bag's first message (by record time);
        ``end`` None: to the end of the bag.
    """

    path: object
    depth_topic: str
    camera_info_topic: str | None = None
    world_frame: str = "odom"
    every: int = 1
    start: float = 0.0
    end: float | None = None

    def __post_init__(self):
        _set(self, "path", bag_path(self.path, "path"))
        _set(self, "depth_topic", topic_name(self.depth_topic, "depth_topic"))
        if self.camera_info_topic is not None:
            _set(self, "camera_info_topic", topic_name(self.camera_info_topic, "camera_info_topic"))
        frame = self.world_frame
        if not isinstance(frame, str) or not frame.strip("/ ") or any(c.isspace() for c in frame):
            raise InputError(
                f"expected a tf frame name, got {describe(frame)}", field="world_frame"
            )
        _set(self, "world_frame", frame.strip().lstrip("/"))
        _set(self, "every", integer(self.every, "every", minimum=1))
        _set(self, "start", number(self.start, "start", minimum=0.0))
        if self.end is not None:
            end = number(self.end, "end", minimum=0.0)
            if end <= self.start:
                raise InputError(
                    f"expected end > start ({self.start:g} s), got {end:g}", field="end"
                )
            _set(self, "end", end)

    def files(self) -> list[Path]:
        """The files the bag consists of (the ``.bag``, or metadata.yaml and storage files)."""
        if self.path.is_dir():
            inner = sorted(p for p in self.path.iterdir() if p.suffix.lower() in ROS2_STORAGE)
            return [self.path / "metadata.yaml", *inner]
        return [self.path]
