"""A planned motion as a ROS 2 bag (docs/design.md §4.3), written with ``rosbags`` (no ROS needed).

Topics (``humble`` message definitions, CDR):

========================== ================================== ===============================
topic                      type                               content
========================== ================================== ===============================
/wbmp/arm_trajectory       trajectory_msgs/msg/JointTrajectory one message: ``ulm_q1..ulm_q6``,
                                                              a point per sample (positions,
                                                              velocities, accelerations,
                                                              ``time_from_start`` = t)
/cmd_vel                   geometry_msgs/msg/Twist            per sample: ``linear.x`` = v m/s,
                                                              ``angular.z`` = omega rad/s
/wbmp/wheel_speeds         sensor_msgs/msg/JointState         per sample: ``wheel_left``,
                                                              ``wheel_right`` velocity, rad/s
/wbmp/planned_joint_states sensor_msgs/msg/JointState         per sample: the nine joints of
                                                              docs/design.md §2, position + velocity
/wbmp/base_path            nav_msgs/msg/Path                  one message: base poses
                                                              ``(x, y, 0)``, yaw theta, in
                                                              ``frame_id`` (default ``map``)
========================== ================================== ===============================

Stamps: sample ``i`` is stamped (header and record time) ``stamp + t[i]``, in
integer nanoseconds; the one-message topics are stamped ``stamp``. The default
``stamp = 0`` makes the bag reproducible and, in a ``JointTrajectory``, a zero
``header.stamp`` means "start on receipt" to ROS trajectory controllers; pass
the epoch time (``--bag-stamp $(date +%s)``) for wall-clock stamps.
"""

from __future__ import annotations

import math
import os
import shutil
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.solution import JOINT_NAMES
from wbmp.transforms import matrix_to_quat_wxyz, rot_z

__all__ = ["TOPICS", "write_plan_bag"]

#: topic -> message type (docs/design.md §4.3)
TOPICS = {
    "/wbmp/arm_trajectory": "trajectory_msgs/msg/JointTrajectory",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/wbmp/wheel_speeds": "sensor_msgs/msg/JointState",
    "/wbmp/planned_joint_states": "sensor_msgs/msg/JointState",
    "/wbmp/base_path": "nav_msgs/msg/Path",
}
ARM_JOINTS = JOINT_NAMES[3:]
WHEEL_JOINTS = ("wheel_left", "wheel_right")
STORAGES = ("sqlite3", "mcap")


def stamp_ns(stamp: float, name: str = "stamp") -> int:
    """A start stamp in s since the epoch as integer ns (finite, >= 0)."""
    if isinstance(stamp, bool) or not isinstance(stamp, (int, float, np.number)):
        raise InputError(f"expected seconds since the epoch, got {stamp!r}", field=name)
    if not math.isfinite(float(stamp)) or stamp < 0:
        raise InputError(f"expected a finite number of seconds >= 0, got {stamp!r}", field=name)
    return round(float(stamp) * 1e9)


def check_bag_target(path) -> Path:
    """``path`` if a bag may be written there: absent, an empty folder or an earlier bag.

    Raises
    ------
    InputError
        ``path`` is a file, or a folder holding anything but a ROS 2 bag.
    """
    path = Path(path)
    if not path.exists():
        if not path.parent.is_dir():
            raise InputError(f"folder {path.parent} does not exist", file=path, field="--bag")
        return path
    if not path.is_dir():
        raise InputError(
            "exists and is not a folder; expected a bag folder path", file=path, field="--bag"
        )
    entries = list(path.iterdir())
    bag_like = all(
        p.is_file() and (p.name == "metadata.yaml" or p.suffix in (".db3", ".mcap"))
        for p in entries
    )
    if entries and not (bag_like and (path / "metadata.yaml").is_file()):
        raise InputError(
            "is a folder holding other files than a ROS 2 bag; expected a new "
            "folder path (not overwritten)",
            file=path,
            field="--bag",
        )
    return path


def _time(ts, ns: int):
    return ts.types["builtin_interfaces/msg/Time"](
        sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000
    )


def _header(ts, ns: int, frame: str):
    return ts.types["std_msgs/msg/Header"](stamp=_time(ts, ns), frame_id=frame)


def _arm_trajectory(ts, traj, t0: int, offsets):
    Point = ts.types["trajectory_msgs/msg/JointTrajectoryPoint"]
    Duration = ts.types["builtin_interfaces/msg/Duration"]
    empty = np.zeros(0)
    points = [
        Point(
            positions=traj.q[i, 3:].copy(),
            velocities=traj.qd[i, 3:].copy(),
            accelerations=traj.qdd[i, 3:].copy(),
            effort=empty,
            time_from_start=Duration(sec=int(d // 1_000_000_000), nanosec=int(d % 1_000_000_000)),
        )
        for i, d in enumerate(offsets)
    ]
    return ts.types["trajectory_msgs/msg/JointTrajectory"](
        header=_header(ts, t0, ""), joint_names=list(ARM_JOINTS), points=points
    )


def _base_path(ts, traj, t0: int, offsets, frame: str):
    Pose, PoseStamped = (
        ts.types["geometry_msgs/msg/Pose"],
        ts.types["geometry_msgs/msg/PoseStamped"],
    )
    Point, Quat = ts.types["geometry_msgs/msg/Point"], ts.types["geometry_msgs/msg/Quaternion"]
    poses = []
    for i, d in enumerate(offsets):
        x, y, theta = traj.q[i, :3]
        w, qx, qy, qz = matrix_to_quat_wxyz(rot_z(theta))
        pose = Pose(
            position=Point(x=float(x), y=float(y), z=0.0), orientation=Quat(x=qx, y=qy, z=qz, w=w)
        )
        poses.append(PoseStamped(header=_header(ts, t0 + d, frame), pose=pose))
    return ts.types["nav_msgs/msg/Path"](header=_header(ts, t0, frame), poses=poses)


def _joint_state(ts, ns, names, position, velocity):
    return ts.types["sensor_msgs/msg/JointState"](
        header=_header(ts, ns, ""),
        name=list(names),
        position=np.asarray(position, float).copy(),
        velocity=np.asarray(velocity, float).copy(),
        effort=np.zeros(0),
    )


def _twist(ts, v, omega):
    V3 = ts.types["geometry_msgs/msg/Vector3"]
    return ts.types["geometry_msgs/msg/Twist"](
        linear=V3(x=float(v), y=0.0, z=0.0), angular=V3(x=0.0, y=0.0, z=float(omega))
    )


def _messages(ts, traj, t0: int, frame: str):
    """``(topic, record time ns, message)`` in time order."""
    offsets = [round(float(t) * 1e9) for t in traj.t]
    yield "/wbmp/arm_trajectory", t0, _arm_trajectory(ts, traj, t0, offsets)
    yield "/wbmp/base_path", t0, _base_path(ts, traj, t0, offsets, frame)
    cmd = traj.base_cmd
    for i, d in enumerate(offsets):
        ns = t0 + d
        yield "/cmd_vel", ns, _twist(ts, cmd.v[i], cmd.omega[i])
        yield (
            "/wbmp/wheel_speeds",
            ns,
            _joint_state(
                ts, ns, WHEEL_JOINTS, np.zeros(0), [cmd.wheel_left[i], cmd.wheel_right[i]]
            ),
        )
        yield (
            "/wbmp/planned_joint_states",
            ns,
            _joint_state(ts, ns, JOINT_NAMES, traj.q[i], traj.qd[i]),
        )


def write_plan_bag(
    trajectory, path, stamp: float = 0.0, frame_id: str = "map", storage: str = "sqlite3"
) -> Path:
    """Write ``trajectory`` as a ROS 2 bag folder at ``path`` (see the module docstring).

    Parameters
    ----------
    trajectory : wbmp.solution.Trajectory
        ``t`` (M,) s, ``q``, ``qd``, ``qdd`` (M, 9), ``base_cmd`` (M,) each; M >= 1.
    path : path-like
        The bag folder; must not exist, or be empty, or hold an earlier bag
        (which is replaced).
    stamp : float
        s since the epoch of t = 0 (default 0).
    frame_id : str
        Frame of ``/wbmp/base_path`` (the map frame, default ``map``).
    storage : str
        ``sqlite3`` (default, ``.db3``) or ``mcap``.

    Returns
    -------
    Path
        The bag folder.
    """
    # lazy: rosbags loads only for bags
    from rosbags.rosbag2 import StoragePlugin, Writer

    # lazy: rosbags loads only for bags
    from rosbags.typesys import Stores, get_typestore

    if len(trajectory) == 0:
        raise InputError("the motion has no samples; nothing to write", field="--bag")
    if storage not in STORAGES:
        raise InputError(f"expected one of {STORAGES}, got {storage!r}", field="--bag-storage")
    t0 = stamp_ns(stamp, "--bag-stamp")
    path = check_bag_target(path).absolute()
    ts = get_typestore(Stores.ROS2_HUMBLE)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")  # written here, then moved
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
    try:
        with Writer(tmp / path.name, version=Writer.VERSION_LATEST, storage_plugin=plugin) as w:
            conns = {t: w.add_connection(t, m, typestore=ts) for t, m in TOPICS.items()}
            for topic, ns, msg in _messages(ts, trajectory, t0, str(frame_id)):
                w.write(conns[topic], ns, ts.serialize_cdr(msg, TOPICS[topic]))
        if path.exists():
            shutil.rmtree(path)
        os.replace(tmp / path.name, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path
