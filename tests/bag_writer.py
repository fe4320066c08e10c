"""Test helper: write ROS 1 / ROS 2 bags of depth images and tf with ``rosbags``' own writer.

The bags are what a ROS depth driver and a robot's tf publishers record:
``sensor_msgs/Image`` (any encoding, so that malformed ones can be made too),
``sensor_msgs/CameraInfo`` and ``tf2_msgs/TFMessage`` on ``/tf`` and ``/tf_static``.
Nothing here comes from wbmp except the quaternion conversion of the poses.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from wbmp.transforms import matrix_to_quat_wxyz

IMAGE, INFO, TF = "sensor_msgs/msg/Image", "sensor_msgs/msg/CameraInfo", "tf2_msgs/msg/TFMessage"
DEPTH_TOPIC, INFO_TOPIC = "/camera/depth/image_raw", "/camera/depth/camera_info"


@dataclass
class Image:
    """A depth image: stamp ns, frame, pixels ((H, W) uint16 / float32, or (H, W, 3) uint8)."""

    stamp: int
    frame: str
    pixels: np.ndarray
    encoding: str = "16UC1"


@dataclass
class Transform:
    """``T_parent_child`` (4, 4) at ``stamp`` ns on ``topic`` (/tf or /tf_static)."""

    stamp: int
    parent: str
    child: str
    T: np.ndarray
    topic: str = "/tf"


def _typestore(ros1: bool):
    if not ros1:
        return get_typestore(Stores.ROS2_HUMBLE)
    ts = get_typestore(Stores.ROS1_NOETIC)
    ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF))
    return ts


def _header(ts, ros1, stamp, frame):
    t = ts.types["builtin_interfaces/msg/Time"](sec=stamp // 10**9, nanosec=stamp % 10**9)
    if ros1:
        return ts.types["std_msgs/msg/Header"](seq=0, stamp=t, frame_id=frame)
    return ts.types["std_msgs/msg/Header"](stamp=t, frame_id=frame)


def _image(ts, ros1, im: Image):
    px = np.ascontiguousarray(im.pixels)
    h, w = px.shape[:2]
    return ts.types[IMAGE](
        header=_header(ts, ros1, im.stamp, im.frame),
        height=h,
        width=w,
        encoding=im.encoding,
        is_bigendian=0,
        step=px.nbytes // h,
        data=np.frombuffer(px.tobytes(), np.uint8),
    )


def _info(ts, ros1, stamp, frame, K, shape):
    fx, fy, cx, cy = K
    k = np.array([fx, 0, cx, 0, fy, cy, 0, 0, 1], float)
    p = np.array([fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0], float)
    roi = ts.types["sensor_msgs/msg/RegionOfInterest"](
        x_offset=0, y_offset=0, height=0, width=0, do_rectify=False
    )
    arrays = {"D": np.zeros(5), "K": k, "R": np.eye(3).ravel(), "P": p}
    if not ros1:
        arrays = {name.lower(): a for name, a in arrays.items()}
    return ts.types[INFO](
        header=_header(ts, ros1, stamp, frame),
        height=shape[0],
        width=shape[1],
        distortion_model="plumb_bob",
        binning_x=0,
        binning_y=0,
        roi=roi,
        **arrays,
    )


def _tf(ts, ros1, tr: Transform):
    w, x, y, z = matrix_to_quat_wxyz(tr.T[:3, :3])
    p = tr.T[:3, 3]
    stamped = ts.types["geometry_msgs/msg/TransformStamped"](
        header=_header(ts, ros1, tr.stamp, tr.parent),
        child_frame_id=tr.child,
        transform=ts.types["geometry_msgs/msg/Transform"](
            translation=ts.types["geometry_msgs/msg/Vector3"](x=p[0], y=p[1], z=p[2]),
            rotation=ts.types["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w),
        ),
    )
    return ts.types[TF](transforms=[stamped])


def write_bag(path, kind, images, transforms, K=None, depth_topic=DEPTH_TOPIC):
    """Write a bag; returns its path.

    Parameters
    ----------
    path : Path
        ``x.bag`` for ``kind="ros1"``; a new folder for ``"sqlite3"`` / ``"mcap"``.
    kind : str
        ``"ros1"``, ``"sqlite3"`` or ``"mcap"``.
    images : list of Image
    transforms : list of Transform
    K : (fx, fy, cx, cy) or None
        Publish a CameraInfo with each image on :data:`INFO_TOPIC`.
    """
    ros1 = kind == "ros1"
    ts = _typestore(ros1)
    records = [(im.stamp, depth_topic, IMAGE, _image(ts, ros1, im)) for im in images]
    if K is not None:
        records += [
            (im.stamp, INFO_TOPIC, INFO, _info(ts, ros1, im.stamp, im.frame, K, im.pixels.shape))
            for im in images
        ]
    records += [(max(tr.stamp, 1), tr.topic, TF, _tf(ts, ros1, tr)) for tr in transforms]
    records.sort(key=lambda r: r[0])
    if ros1:
        from rosbags.rosbag1 import Writer

        writer, serialize = Writer(Path(path)), ts.serialize_ros1
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer

        plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
        writer = Writer(Path(path), version=9, storage_plugin=plugin)
        serialize = ts.serialize_cdr
    with writer:
        conns = {}
        for _, topic, msgtype, _ in records:
            if topic not in conns:
                conns[topic] = writer.add_connection(topic, msgtype, typestore=ts)
        for stamp, topic, msgtype, msg in records:
            writer.write(conns[topic], stamp, serialize(msg, msgtype))
    return Path(path)
