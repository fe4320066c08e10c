"""Depth frames from a ROS recording (``world.rosbag``, docs/design.md §3.3).

A ROS 1 ``.bag`` or a ROS 2 bag (sqlite3 or mcap) is read with ``rosbags``
(pure Python, no ROS installation): ``sensor_msgs/Image`` depth images
(``16UC1`` / ``mono16`` in mm, ``32FC1`` in m, NaN or 0 = no reading), the K
matrix of ``sensor_msgs/CameraInfo`` (else the Kinect v1 model), and the camera
pose at each image's ``header.stamp`` from ``/tf`` and ``/tf_static``
(:class:`~wbmp.perception.tf_buffer.TfBuffer`): ``T_world_frame`` of the image's
``header.frame_id``, an optical frame (REP 103: z forward, x right, y down) —
the same pose convention as ``world.depth_frames``.

Two passes: the small messages (tf, camera info) first, then one image at a
time, so that a long recording is never held in memory. Images without a pose
are skipped and counted in one warning; a bag with no usable image, a missing
topic, an unknown encoding or a corrupt file is bad input
(:class:`~wbmp.errors.InputError`, one line naming the bag).
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.camera import KinectIntrinsics
from wbmp.perception.tf_buffer import TfBuffer
from wbmp.transforms import xyzw_to_wxyz

log = logging.getLogger("wbmp")

__all__ = ["BagFrame", "iter_bag_frames", "read_tf"]

#: encoding -> (numpy dtype, stored units per metre; as ``depth_scale`` of depth_frames)
ENCODINGS = {"16UC1": ("u2", 1000.0), "mono16": ("u2", 1000.0), "32FC1": ("f4", 1.0)}
TF_TOPICS = ("/tf", "/tf_static")
_IMAGE, _INFO = "sensor_msgs/msg/Image", "sensor_msgs/msg/CameraInfo"


@dataclass(frozen=True)
class BagFrame:
    """One depth image of a bag with its camera.

    Attributes
    ----------
    depth : ndarray, shape (H, W)
        Depth in m, 0 where there is no reading.
    intrinsics : KinectIntrinsics
    pose : ndarray, shape (4, 4)
        Optical-frame pose in ``world_frame``.
    stamp_ns : int
        The image's ``header.stamp`` in ns.
    """

    depth: np.ndarray
    intrinsics: KinectIntrinsics
    pose: np.ndarray
    stamp_ns: int


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or "no details"
    return f"{type(exc).__name__}: {text[:300]}"


@contextmanager
def _open(path: Path):
    """An open ``AnyReader``; any failure of the bag becomes an InputError naming it."""
    # lazy: rosbags loads only for bags
    from rosbags.highlevel import AnyReader

    # lazy: rosbags loads only for bags
    from rosbags.typesys import Stores, get_typestore

    try:
        reader = AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_HUMBLE))
        reader.open()
    except Exception as exc:  # a broken bag can fail in any of the storage back-ends
        raise InputError(f"cannot open the bag ({_one_line(exc)})", file=path) from exc
    try:
        yield reader
    except InputError:
        raise
    except Exception as exc:
        raise InputError(f"cannot read the bag ({_one_line(exc)})", file=path) from exc
    finally:
        try:
            reader.close()
        except Exception:  # closing a half-read corrupt file may fail too; nothing to keep
            pass


def _topics_text(reader) -> str:
    seen = {}
    for c in reader.connections:
        seen.setdefault(c.topic, c.msgtype)
    return ", ".join(f"{t} ({m})" for t, m in sorted(seen.items())) or "no topics"


def _connections(reader, topic, msgtype, field):
    conns = [c for c in reader.connections if c.topic == topic]
    if not conns:
        raise InputError(
            f"no topic {topic} in the bag; it has {_topics_text(reader)}",
            file=reader.paths[0],
            field=f"world.rosbag.{field}",
        )
    wrong = [c.msgtype for c in conns if c.msgtype != msgtype]
    if wrong:
        raise InputError(
            f"topic {topic} carries {wrong[0]}, expected {msgtype}",
            file=reader.paths[0],
            field=f"world.rosbag.{field}",
        )
    return conns


def _stamp_ns(header) -> int:
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def read_tf(reader) -> TfBuffer:
    """Every transform of ``/tf`` and ``/tf_static`` in an open reader, as a TfBuffer."""
    tf = TfBuffer()
    conns = [c for c in reader.connections if c.topic in TF_TOPICS]
    for conn, _t, raw in reader.messages(connections=conns):
        msg = reader.deserialize(raw, conn.msgtype)
        static = conn.topic == "/tf_static"
        for tr in getattr(msg, "transforms", ()):
            r, p = tr.transform.rotation, tr.transform.translation
            quat = xyzw_to_wxyz([r.x, r.y, r.z, r.w])
            stamp = _stamp_ns(tr.header)
            tf.add(tr.header.frame_id, tr.child_frame_id, stamp, [p.x, p.y, p.z], quat, static)
    return tf


def _camera_infos(reader, topic) -> tuple[np.ndarray, list]:
    """Stamps (K,) ns and ``(fx, fy, cx, cy)`` of every CameraInfo on ``topic``."""
    conns = _connections(reader, topic, _INFO, "camera_info_topic")
    stamps, ks = [], []
    for conn, _t, raw in reader.messages(connections=conns):
        msg = reader.deserialize(raw, conn.msgtype)
        K = np.asarray(getattr(msg, "k", None) if hasattr(msg, "k") else msg.K, float)
        if K.size != 9 or not np.all(np.isfinite(K)) or K[0] <= 0 or K[4] <= 0:
            raise InputError(
                f"CameraInfo on {topic} has K = {K.tolist()}; expected a calibrated camera "
                "(fx, fy > 0)",
                file=reader.paths[0],
            )
        stamps.append(_stamp_ns(msg.header))
        ks.append((K[0], K[4], K[2], K[5]))
    if not ks:
        raise InputError(f"topic {topic} has no message", file=reader.paths[0])
    order = np.argsort(stamps, kind="stable")
    return np.asarray(stamps, np.int64)[order], [ks[i] for i in order]


def decode_depth(msg, where: str, path) -> np.ndarray:
    """Depth (H, W) in m of a ``sensor_msgs/Image``; 0 where there is no reading."""
    enc = str(msg.encoding)
    if enc not in ENCODINGS:
        raise InputError(
            f"{where} has encoding {enc!r}; expected 16UC1 (mm), mono16 (mm) or 32FC1 (m)",
            file=path,
        )
    kind, scale = ENCODINGS[enc]
    dtype = np.dtype(kind).newbyteorder(">" if msg.is_bigendian else "<")
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    data = np.asarray(msg.data, np.uint8)
    if h <= 0 or w <= 0 or step < w * dtype.itemsize or data.size < h * step:
        raise InputError(
            f"{where}: {data.size} bytes for {w} x {h} {enc} with step {step}", file=path
        )
    rows = data[: h * step].reshape(h, step)[:, : w * dtype.itemsize]
    raw = np.ascontiguousarray(rows).view(dtype).reshape(h, w).astype(float)
    depth = raw / scale
    return np.where(np.isfinite(depth) & (depth > 0), depth, 0.0)


def _window(reader, spec) -> tuple[int, int]:
    t0 = int(reader.start_time)
    lo = t0 + round(spec.start * 1e9)
    hi = reader.end_time if spec.end is None else t0 + round(spec.end * 1e9)
    return lo, int(hi)


def iter_bag_frames(spec) -> Iterator[BagFrame]:
    """The usable depth frames of a ``world.rosbag`` spec, one at a time.

    Parameters
    ----------
    spec : wbmp.schemas.rosbag.RosbagSpec

    Yields
    ------
    BagFrame
        Every ``spec.every``-th image recorded inside the time window whose pose
        could be looked up, in record order.

    Raises
    ------
    InputError
        Missing topic, unknown encoding, corrupt file, or no usable image.
    """
    path = spec.path
    with _open(path) as reader:
        conns = _connections(reader, spec.depth_topic, _IMAGE, "depth_topic")
        tf = read_tf(reader)
        infos = (
            None
            if spec.camera_info_topic is None
            else _camera_infos(reader, spec.camera_info_topic)
        )
        lo, hi = _window(reader, spec)
        seen = used = 0
        skipped: list[str] = []
        for k, (conn, t, raw) in enumerate(reader.messages(connections=conns)):
            if not lo <= t <= hi:
                continue
            seen += 1
            if (seen - 1) % spec.every:
                continue
            msg = reader.deserialize(raw, conn.msgtype)
            stamp = _stamp_ns(msg.header)
            where = f"image {k} on {spec.depth_topic}"
            depth = decode_depth(msg, where, path)
            T, why = tf.lookup(spec.world_frame, msg.header.frame_id, stamp)
            if T is None:
                skipped.append(f"{where} ({msg.header.frame_id!r} at {stamp * 1e-9:.3f} s): {why}")
                continue
            used += 1
            yield BagFrame(depth, _intrinsics(infos, stamp, depth.shape), T, stamp)
    _report(spec, seen, used, skipped, tf)


def _intrinsics(infos, stamp, shape) -> KinectIntrinsics:
    """The CameraInfo nearest in time to ``stamp`` (else Kinect v1), for an image of ``shape``."""
    h, w = shape
    if infos is None:
        return KinectIntrinsics(width=w, height=h)
    stamps, ks = infos
    i = int(np.argmin(np.abs(stamps - stamp)))
    fx, fy, cx, cy = ks[i]
    return KinectIntrinsics(width=w, height=h, fx=fx, fy=fy, cx=cx, cy=cy)


def _report(spec, seen, used, skipped, tf) -> None:
    if used == 0:
        if seen == 0:
            what = f"no image on {spec.depth_topic} between {spec.start:g} s and " + (
                "the end" if spec.end is None else f"{spec.end:g} s"
            )
        else:
            first = skipped[0] if skipped else ""
            frames = ", ".join(tf.frames) or "none (no /tf or /tf_static)"
            what = (
                f"none of the {len(skipped)} images taken on {spec.depth_topic} has a pose in "
                f"{spec.world_frame!r} (first: {first}; tf frames: {frames})"
            )
        raise InputError(f"no usable depth image: {what}", file=spec.path, field="world.rosbag")
    if skipped:
        log.warning(
            "%s: %d of %d depth images skipped (no pose in %r), e.g. %s",
            spec.path,
            len(skipped),
            len(skipped) + used,
            spec.world_frame,
            skipped[0],
        )
    if tf.conflicts:
        log.warning("%s: %d transforms ignored (a frame with two parents)", spec.path, tf.conflicts)
