"""Everything a broken or unexpected bag can do is bad input: one line on stderr, exit 2.

The bags carry the real TUM frame (tests/data/tum, m = value / 5000, published as
16UC1 millimetres) and are written by ``rosbags``' writer (tests/bag_writer.py),
then broken the way files break: truncated, overwritten, the wrong topic or
encoding, no tf for the camera.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from bag_writer import DEPTH_TOPIC, Image, Transform, write_bag

from wbmp.cli import main
from wbmp.perception.io import read_image

ROOT = Path(__file__).resolve().parents[1]
T0 = 1_700_000_000 * 10**9
CAM = "kinect_depth_optical_frame"
VIEW = np.array([[1.0, 0, 0, 0.5], [0, 1, 0, 0.5], [0, 0, 1, 1.0], [0, 0, 0, 1]])


def tum_mm():
    return (read_image(ROOT / "tests" / "data" / "tum" / "TUM_depth.png") // 5).astype(np.uint16)


def good_bag(path, kind="ros1", encoding="16UC1", pixels=None, frame=CAM, n=2):
    px = tum_mm() if pixels is None else pixels
    images = [Image(T0 + i * 10**9, frame, px, encoding) for i in range(n)]
    tfs = [Transform(im.stamp + s, "odom", CAM, VIEW) for im in images for s in (-1000, 1000)]
    return write_bag(path, kind, images, tfs)


def problem(tmp_path, bag, **fields):
    d = {
        "robot": "robuter_ulm",
        "start": {"base": [0.5, 0.5, 0.0], "arm": "home"},
        "goal": {"end_effector": {"position": [2.0, 1.0, 0.8]}},
        "world": {
            "bounds": [[-1, -1, 0], [5, 4, 2]],
            "resolution": 0.1,
            "rosbag": {"path": str(bag), "depth_topic": DEPTH_TOPIC} | fields,
        },
    }
    path = tmp_path / "bag_problem.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


def one_line(capsys, argv):
    rc = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2, err
    assert len(err) == 1 and err[0].startswith("wbmp: error: "), err
    return err[0]


def map_build(capsys, tmp_path, path):
    return one_line(capsys, ["map", "build", str(path), "-o", str(tmp_path / "m.npz")])


def storage_file(bag: Path) -> Path:
    return next(p for p in bag.iterdir() if p.suffix in (".db3", ".mcap"))


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_a_truncated_bag(kind, tmp_path, capsys):
    bag = good_bag(tmp_path / ("t.bag" if kind == "ros1" else "t"), kind)
    f = bag if kind == "ros1" else storage_file(bag)
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
    line = map_build(capsys, tmp_path, problem(tmp_path, bag))
    assert str(bag) in line and "cannot open the bag" in line


def test_a_bag_overwritten_in_the_middle(tmp_path, capsys):
    bag = good_bag(tmp_path / "c.bag")
    data = bytearray(bag.read_bytes())
    mid = len(data) // 2
    data[mid - 200_000 : mid + 200_000] = b"\xff" * 400_000
    bag.write_bytes(bytes(data))
    line = map_build(capsys, tmp_path, problem(tmp_path, bag))
    assert str(bag) in line and "the bag" in line


def test_a_missing_topic_lists_the_topics_the_bag_has(tmp_path, capsys):
    bag = good_bag(tmp_path / "m.bag")
    path = problem(tmp_path, bag)
    assert main(["map", "build", str(path), "-o", str(tmp_path / "m.npz")]) == 0  # intact bag maps
    d = yaml.safe_load(path.read_text())
    d["world"]["rosbag"]["depth_topic"] = "/camera/depth_registered/image_raw"
    path.write_text(yaml.safe_dump(d))
    line = map_build(capsys, tmp_path, path)
    assert "world.rosbag.depth_topic" in line
    assert "no topic /camera/depth_registered/image_raw" in line
    assert (
        f"{DEPTH_TOPIC} (sensor_msgs/msg/Image)" in line and "/tf (tf2_msgs/msg/TFMessage)" in line
    )


def test_a_missing_camera_info_topic(tmp_path, capsys):
    bag = good_bag(tmp_path / "m", "sqlite3")
    path = problem(tmp_path, bag, camera_info_topic="/camera/depth/camera_info")
    line = map_build(capsys, tmp_path, path)
    assert "world.rosbag.camera_info_topic" in line and "no topic /camera/depth/camera_info" in line


def test_an_unknown_encoding(tmp_path, capsys):
    rgb = np.repeat((tum_mm() // 40).clip(0, 255).astype(np.uint8)[:, :, None], 3, axis=2)
    bag = good_bag(tmp_path / "e.bag", encoding="8UC3", pixels=rgb)
    line = map_build(capsys, tmp_path, problem(tmp_path, bag))
    assert "encoding '8UC3'" in line and "16UC1" in line and "32FC1" in line


def test_no_image_with_a_pose(tmp_path, capsys):
    bag = good_bag(tmp_path / "p.bag", frame="camera_rgb_optical_frame")  # tf has another frame
    line = map_build(capsys, tmp_path, problem(tmp_path, bag))
    assert "no usable depth image" in line and "none of the 2 images" in line
    assert "camera_rgb_optical_frame" in line and CAM in line  # what was asked, what tf has


def test_no_image_in_the_time_window(tmp_path, capsys):
    bag = good_bag(tmp_path / "w.bag")
    line = map_build(capsys, tmp_path, problem(tmp_path, bag, start=5.0))
    assert "no usable depth image" in line and "between 5 s and the end" in line


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda d: d / "absent.bag", "bag not found"),
        (lambda d: d, "without metadata.yaml"),
        (lambda d: (d / "x.txt").write_text("x") and d / "x.txt", "neither a ROS 1 .bag"),
        (lambda d: good_bag(d / "ros2.bag", "sqlite3"), "rename the ROS 2 bag folder"),
    ],
    ids=["missing", "folder_without_metadata", "not_a_bag", "ros2_folder_named_bag"],
)
def test_a_wrong_path(make, words, tmp_path, capsys):
    target = tmp_path / "data"
    target.mkdir()
    line = one_line(capsys, ["check", str(problem(tmp_path, make(target)))])
    assert "world.rosbag.path" in line and words in line


@pytest.mark.parametrize(
    "fields, words",
    [({"every": 0}, "world.rosbag.every"), ({"start": 2.0, "end": 1.0}, "world.rosbag.end")],
)
def test_bad_fields(fields, words, tmp_path, capsys):
    bag = good_bag(tmp_path / "f.bag", n=1)
    assert words in one_line(capsys, ["check", str(problem(tmp_path, bag, **fields))])


def test_wbmp_solve_says_the_same_in_one_line(tmp_path, capsys):
    bag = good_bag(tmp_path / "s.bag", frame="camera_rgb_optical_frame")
    line = one_line(capsys, ["solve", "--quiet", str(problem(tmp_path, bag))])
    assert "no usable depth image" in line


def test_an_uncalibrated_camera_info(tmp_path, capsys):
    images = [Image(T0, CAM, tum_mm())]
    tfs = [Transform(T0 + s, "odom", CAM, VIEW) for s in (-1000, 1000)]
    bag = write_bag(tmp_path / "k.bag", "ros1", images, tfs, K=(0.0, 0.0, 0.0, 0.0))
    path = problem(tmp_path, bag, camera_info_topic="/camera/depth/camera_info")
    line = map_build(capsys, tmp_path, path)
    assert "CameraInfo on /camera/depth/camera_info" in line and "calibrated" in line
