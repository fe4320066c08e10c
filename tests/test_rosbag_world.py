"""``world.rosbag`` (docs/design.md §3.3): a room mapped from a ROS bag equals it mapped from files.

Real frames only: the 5 slambook2 Kinect frames (problems/data/kinect_room) and the 5
Redwood frames (tests/data/redwood), with their real camera poses published as tf; the
bags are written here by ``rosbags``' own writer (tests/bag_writer.py) or, for the two
shared ones, by someone else (problems/data/kinect_room/kinect_room_32fc1.bag,
tests/data/rosbags/kinect_room_32fc1_ros2/).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest
import yaml
from bag_writer import DEPTH_TOPIC, INFO_TOPIC, Image, Transform, write_bag

from wbmp.errors import InputError
from wbmp.perception.build import build_world
from wbmp.perception.io import read_image, read_pose_list, read_redwood_log
from wbmp.perception.rosbag import iter_bag_frames
from wbmp.problem import load_problem
from wbmp.transforms import make_transform, matrix_to_pose_wxyz, rot_y, rot_z

ROOT = Path(__file__).resolve().parents[1]
ROOM = ROOT / "problems" / "data" / "kinect_room"
TABLE = ROOT / "problems" / "kinect_room_table.yaml"
SHARED = {
    "ros1": ROOM / "kinect_room_32fc1.bag",
    "ros2_sqlite3": ROOT / "tests" / "data" / "rosbags" / "kinect_room_32fc1_ros2",
}
SLAMBOOK_K = (518.0, 519.0, 325.5, 253.5)
SEC = 10**9
T0 = 1_700_000_000 * SEC  # first image stamp, ns
# optical frame (z forward, x right, y down) in camera_link (x forward, z up): REP 103
LINK_OPTICAL = make_transform(np.array([[0.0, 0, 1], [-1, 0, 0], [0, -1, 0]]))


def room_frames():
    """Depth (uint16 mm) and level camera-to-world poses (4, 4) of the 5 kinect_room frames."""
    poses, _ = read_pose_list(ROOM / "poses_level.txt")
    return [read_image(ROOM / "depth" / f"{i}.pgm") for i in range(1, 6)], poses


def problem_file(tmp_path, world, name="p"):
    """kinect_room_table with its world sources replaced by ``world`` (absolute paths)."""
    d = yaml.safe_load(TABLE.read_text())
    d["world"] = {k: v for k, v in d["world"].items() if k != "depth_frames"} | world
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def frames_world(tmp_path, depth_files, poses, intrinsics, bounds=None, res=None):
    frames = [
        {
            "depth": str(f),
            "depth_scale": 1000,
            "pose": matrix_to_pose_wxyz(T).tolist(),
            "intrinsics": intrinsics,
        }
        for f, T in zip(depth_files, poses, strict=True)
    ]
    extra = {} if bounds is None else {"bounds": bounds, "resolution": res}
    return build_world(load_problem(problem_file(tmp_path, {"depth_frames": frames} | extra, "f")))


def bag_world(tmp_path, rosbag, bounds=None, res=None):
    extra = {} if bounds is None else {"bounds": bounds, "resolution": res}
    return build_world(load_problem(problem_file(tmp_path, {"rosbag": rosbag} | extra, "b")))


def assert_same_map(a, b):
    assert a.grid.shape == b.grid.shape
    assert a.grid.counts() == b.grid.counts()
    np.testing.assert_array_equal(a.grid.logodds, b.grid.logodds)
    assert a.grid.counts()["occupied"] > 500  # a real room, not an empty grid


@pytest.fixture(scope="module")
def table_world():
    return build_world(load_problem(TABLE))


@pytest.mark.parametrize("kind", sorted(SHARED))
def test_a_bag_written_by_another_tool_maps_the_bundled_room(kind, table_world, tmp_path):
    """32FC1 with NaN, CameraInfo, one dynamic tf link 30 ms around each image."""
    rosbag = {
        "path": str(SHARED[kind]),
        "depth_topic": "/camera/depth_registered/image",
        "camera_info_topic": "/camera/depth_registered/camera_info",
        "world_frame": "world",
    }
    assert_same_map(bag_world(tmp_path, rosbag), table_world)


def chain_bag(tmp_path, kind, depths, poses):
    """16UC1 frames; map -> odom -> base_link (/tf) -> camera_link -> optical (/tf_static).

    Each odom -> base_link transform is published 40 ms before and after its image,
    turned by -/+ 0.1 rad about z and shifted by -/+ 5 cm: only an interpolation at
    the image's stamp (linear position, slerp rotation) gives back the true pose.
    """
    T_map_odom = make_transform(rot_z(0.3), [0.4, -0.2, 0.0])
    T_base_link = make_transform(rot_y(0.35), [0.5, 0.0, 0.9])  # camera mount, pitched down
    T_base_opt = T_base_link @ LINK_OPTICAL
    images, tfs = [], []
    for i, (depth, T) in enumerate(zip(depths, poses, strict=True)):
        t = T0 + i * SEC
        images.append(Image(t, "camera_depth_optical_frame", depth, "16UC1"))
        T_odom_base = np.linalg.inv(T_map_odom) @ T @ np.linalg.inv(T_base_opt)
        for sign in (-1, 1):
            delta = make_transform(rot_z(sign * 0.1), [sign * 0.05, 0.0, 0.0])
            tfs.append(Transform(t + sign * 40_000_000, "odom", "base_link", T_odom_base @ delta))
    tfs += [
        Transform(T0 - SEC, "map", "odom", T_map_odom),
        Transform(T0 + 9 * SEC, "map", "odom", T_map_odom),
    ]
    tfs += [
        Transform(T0 - SEC, "base_link", "camera_link", T_base_link, "/tf_static"),
        Transform(
            T0 - SEC, "camera_link", "camera_depth_optical_frame", LINK_OPTICAL, "/tf_static"
        ),
    ]
    name = "chain.bag" if kind == "ros1" else f"chain_{kind}"
    return write_bag(tmp_path / name, kind, images, tfs, K=SLAMBOOK_K)


@pytest.mark.parametrize("kind", ["ros1", "mcap"])
def test_a_16uc1_bag_with_a_long_tf_chain_maps_the_room_of_the_frame_files(kind, tmp_path):
    depths, poses = room_frames()
    bag = chain_bag(tmp_path, kind, depths, poses)
    rosbag = {
        "path": str(bag),
        "depth_topic": DEPTH_TOPIC,
        "camera_info_topic": INFO_TOPIC,
        "world_frame": "map",
    }
    spec = load_problem(problem_file(tmp_path, {"rosbag": rosbag})).world.rosbag
    frames = list(iter_bag_frames(spec))
    assert [f.stamp_ns for f in frames] == [T0 + i * SEC for i in range(5)]
    for f, T, depth in zip(frames, poses, depths, strict=True):
        np.testing.assert_allclose(f.pose, T, atol=1e-12)
        np.testing.assert_array_equal(f.depth, depth / 1000.0)
        assert (f.intrinsics.fx, f.intrinsics.fy, f.intrinsics.cx, f.intrinsics.cy) == SLAMBOOK_K
    files = [ROOM / "depth" / f"{i}.pgm" for i in range(1, 6)]
    intr = dict(zip(("fx", "fy", "cx", "cy"), SLAMBOOK_K, strict=True))
    ref = frames_world(tmp_path, files, [f.pose for f in frames], intr)
    assert_same_map(bag_world(tmp_path, rosbag), ref)


def test_redwood_frames_in_a_ros2_sqlite3_bag_with_the_kinect_model(tmp_path):
    """Redwood PNGs (mm) with their trajectory.log poses on one tf link odom -> optical frame;
    no CameraInfo: the Kinect v1 model, which is the data set's own intrinsics."""
    red = ROOT / "tests" / "data" / "redwood"
    files = sorted((red / "depth").glob("*.png"))
    poses, _ = read_redwood_log(red / "trajectory.log")
    images, tfs = [], []
    for i, (f, T) in enumerate(zip(files, poses, strict=True)):
        t = T0 + i * SEC // 2
        images.append(Image(t, "kinect_depth_optical_frame", read_image(f), "16UC1"))
        tfs += [Transform(t + d, "odom", "kinect_depth_optical_frame", T) for d in (-1, 1)]
    bag = write_bag(tmp_path / "redwood", "sqlite3", images, tfs)
    centres = poses[:, :3, 3]
    bounds = [np.floor(centres.min(0) - 3.5).tolist(), np.ceil(centres.max(0) + 3.5).tolist()]
    rosbag = {"path": str(bag), "depth_topic": DEPTH_TOPIC}  # world_frame: odom (default)
    got = bag_world(tmp_path, rosbag, bounds, 0.1)
    ref = frames_world(tmp_path, files, poses, "kinect_v1", bounds, 0.1)
    assert_same_map(got, ref)


def one_link_bag(tmp_path, kind="ros1", tf_until=None, name="room.bag"):
    """The 5 room frames (16UC1), one dynamic link world -> optical 10 ms around each image."""
    depths, poses = room_frames()
    images = [Image(T0 + i * SEC, "kinect_depth_optical_frame", d) for i, d in enumerate(depths)]
    tfs = [
        Transform(T0 + i * SEC + s * 10_000_000, "world", "kinect_depth_optical_frame", T)
        for i, T in enumerate(poses[:tf_until])
        for s in (-1, 1)
    ]
    return write_bag(tmp_path / name, kind, images, tfs, K=SLAMBOOK_K), poses


def frames_of(tmp_path, bag, **fields):
    rosbag = {"path": str(bag), "depth_topic": DEPTH_TOPIC, "world_frame": "world"} | fields
    spec = load_problem(problem_file(tmp_path, {"rosbag": rosbag})).world.rosbag
    return list(iter_bag_frames(spec))


def test_every_kth_image_and_the_time_window(tmp_path):
    bag, poses = one_link_bag(tmp_path)
    # the bag's first message is the first tf, 10 ms before the first image
    every2 = frames_of(tmp_path, bag, every=2)
    assert [(f.stamp_ns - T0) // SEC for f in every2] == [0, 2, 4]
    window = frames_of(tmp_path, bag, start=0.5, end=2.5)
    assert [(f.stamp_ns - T0) // SEC for f in window] == [1, 2]
    for f, i in zip(window, (1, 2), strict=True):
        np.testing.assert_allclose(f.pose, poses[i], atol=1e-12)
    both = frames_of(tmp_path, bag, start=0.5, every=3)
    assert [(f.stamp_ns - T0) // SEC for f in both] == [1, 4]


def test_an_image_with_no_pose_is_skipped_and_counted(tmp_path, caplog):
    bag, poses = one_link_bag(tmp_path, tf_until=4)  # tf stops before the last image
    with caplog.at_level(logging.WARNING, logger="wbmp"):
        frames = frames_of(tmp_path, bag)
    assert len(frames) == 4
    assert "1 of 5 depth images skipped" in caplog.text
    assert "outside the samples" in caplog.text  # tf2 does not extrapolate


def test_a_storage_file_stands_for_its_ros2_bag_folder(tmp_path):
    from wbmp.schemas.rosbag import RosbagSpec

    folder = SHARED["ros2_sqlite3"]
    db3 = next(folder.glob("*.db3"))
    spec = RosbagSpec(db3, "/camera/depth_registered/image", world_frame="world")
    assert spec.path == folder and spec.files() == [folder / "metadata.yaml", db3]


def test_a_map_built_from_a_bag_goes_stale_when_the_bag_changes(tmp_path, capsys):
    from wbmp.cli import main
    from wbmp.perception.mapfile import load_map

    bag, _ = one_link_bag(tmp_path)
    rosbag = {"path": str(bag), "depth_topic": DEPTH_TOPIC, "world_frame": "world"}
    out = tmp_path / "room.npz"
    assert (
        main(["map", "build", str(problem_file(tmp_path, {"rosbag": rosbag})), "-o", str(out)]) == 0
    )
    assert load_map(out).grid.counts()["occupied"] > 1000
    bag.unlink()
    one_link_bag(tmp_path, tf_until=3)  # the same path, another recording
    with pytest.raises(InputError, match="stale map"):
        load_map(out)


@pytest.mark.parametrize("encoding", ["16UC1", "mono16", "32FC1"])
def test_big_endian_padded_rows_and_float_metres_decode_to_the_same_depth(encoding):
    from rosbags.typesys import Stores, get_typestore

    from wbmp.perception.rosbag import decode_depth

    mm = (read_image(ROOT / "tests" / "data" / "tum" / "TUM_depth.png") // 5).astype(np.uint16)
    want = mm / 1000.0
    if encoding == "32FC1":
        px = np.where(mm > 0, mm / 1000.0, np.nan).astype(">f4")
        want = np.where(mm > 0, px.astype(float), 0.0)
    else:
        px = mm.astype(">u2")
    h, w = px.shape
    rows = np.zeros((h, px.itemsize * w + 8), np.uint8)  # 8 bytes of padding per row
    rows[:, : px.itemsize * w] = np.frombuffer(px.tobytes(), np.uint8).reshape(h, -1)
    ts = get_typestore(Stores.ROS2_HUMBLE)
    t = ts.types["builtin_interfaces/msg/Time"](sec=0, nanosec=0)
    msg = ts.types["sensor_msgs/msg/Image"](
        header=ts.types["std_msgs/msg/Header"](stamp=t, frame_id="cam"),
        height=h,
        width=w,
        encoding=encoding,
        is_bigendian=1,
        step=rows.shape[1],
        data=rows.ravel(),
    )
    depth = decode_depth(msg, "image 0", "x.bag")
    np.testing.assert_array_equal(depth, want)
    assert (depth == 0).sum() == (mm == 0).sum() > 0
