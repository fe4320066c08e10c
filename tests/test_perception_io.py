"""Readers: depth PNG/PGM/npy, pose lists, Redwood logs, PLY and PCD (issue 3, item 2)."""

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from wbmp.errors import InputError
from wbmp.perception.io import (
    read_depth,
    read_open3d_intrinsics,
    read_pgm,
    read_point_cloud,
    read_pose_list,
    read_redwood_log,
    write_pgm,
    write_pose_list,
)
from wbmp.transforms import quat_wxyz_to_matrix

DATA = Path(__file__).parent / "data"
ROOM = Path(__file__).parents[1] / "problems" / "data" / "kinect_room"


def test_tum_png_depth_is_value_over_5000():
    raw = np.array(Image.open(DATA / "tum" / "TUM_depth.png"))
    d = read_depth(DATA / "tum" / "TUM_depth.png", depth_scale=5000)
    assert d.shape == (480, 640) and raw.dtype == np.uint16
    assert np.array_equal(d, raw / 5000.0)
    valid = d[d > 0]
    assert 0.3 < np.median(valid) < 5.0  # an office desk seen by a Kinect


def test_slambook_pgm_is_big_endian_millimetres():
    path = ROOM / "depth" / "1.pgm"
    blob = path.read_bytes()
    assert blob[:17].split() == [b"P5", b"640", b"480", b"65535"]
    manual = np.frombuffer(blob[-640 * 480 * 2 :], dtype=">u2").reshape(480, 640)
    d = read_depth(path)
    assert np.array_equal(d, manual / 1000.0)
    assert 1.0 < np.median(d[d > 0]) < 5.0


def test_pgm_and_npy_round_trip(tmp_path):
    img = np.arange(12, dtype=np.uint16).reshape(3, 4) * 5000
    write_pgm(tmp_path / "a.pgm", img)
    assert np.array_equal(read_pgm(tmp_path / "a.pgm"), img)
    np.save(tmp_path / "d.npy", np.array([[1.5, np.nan], [0.0, 2.0]]))
    assert np.array_equal(read_depth(tmp_path / "d.npy"), [[1.5, 0.0], [0.0, 2.0]])
    with pytest.raises(InputError):
        read_depth(tmp_path / "missing.png")


def test_pose_lists_tum_and_slambook(tmp_path):
    poses, stamps = read_pose_list(ROOM / "pose.txt")
    assert poses.shape == (5, 4, 4) and stamps is None
    # first line: -0.228993 0.00645704 0.0287837 -0.0004327 -0.113131 -0.0326832 0.993042
    q_wxyz = [0.993042, -0.0004327, -0.113131, -0.0326832]
    assert np.allclose(poses[0][:3, :3], quat_wxyz_to_matrix(q_wxyz))
    assert np.allclose(poses[0][:3, 3], [-0.228993, 0.00645704, 0.0287837])
    (tmp_path / "gt.txt").write_text("# timestamp tx ty tz qx qy qz qw\n1.5 1 2 3 0 0 0 1\n")
    p2, s2 = read_pose_list(tmp_path / "gt.txt")
    assert s2.tolist() == [1.5] and np.allclose(
        p2[0], np.r_[np.c_[np.eye(3), [1, 2, 3]], [[0, 0, 0, 1]]]
    )
    write_pose_list(tmp_path / "out.txt", poses)
    assert np.allclose(read_pose_list(tmp_path / "out.txt")[0], poses, atol=1e-7)


def test_redwood_log_and_intrinsics():
    poses, meta = read_redwood_log(DATA / "redwood" / "trajectory.log")
    assert poses.shape == (5, 4, 4) and meta[1].tolist() == [1, 1, 2]
    R = poses[:, :3, :3]
    assert np.allclose(R @ R.transpose(0, 2, 1), np.eye(3), atol=1e-9)
    intr = read_open3d_intrinsics(DATA / "redwood" / "camera_primesense.json")
    assert (intr.fx, intr.fy, intr.cx, intr.cy) == (525.0, 525.0, 319.5, 239.5)


def test_real_binary_compressed_pcd():
    pts = read_point_cloud(DATA / "pcd" / "pcl_office1.pcd")
    head = (DATA / "pcd" / "pcl_office1.pcd").read_bytes()[:400]
    assert b"DATA binary_compressed" in head and b"POINTS 307200" in head
    assert 200_000 < len(pts) < 307_200 and np.isfinite(pts).all()  # NaN (no return) dropped
    assert 1.0 < np.median(pts[:, 2]) < 6.0  # depth along the optical axis of an office scan


@pytest.mark.parametrize("encoding", ["ascii", "binary"])  # binary_compressed: the real file
def test_pcd_encodings(tmp_path, encoding):
    from pypcd4 import Encoding, PointCloud

    rng = np.random.default_rng(1)
    xyz = rng.normal(size=(500, 3)).astype(np.float32)
    PointCloud.from_xyz_points(xyz).save(tmp_path / "c.pcd", encoding=Encoding(encoding))
    assert f"DATA {encoding}".encode() in (tmp_path / "c.pcd").read_bytes()[:300]
    assert np.allclose(read_point_cloud(tmp_path / "c.pcd"), xyz, atol=1e-6)


@pytest.mark.parametrize("text", [True, False])
def test_ply_ascii_and_binary(tmp_path, text):
    from plyfile import PlyData, PlyElement

    rng = np.random.default_rng(2)
    xyz = rng.normal(size=(300, 3))
    v = np.zeros(300, dtype=[("x", "f8"), ("y", "f8"), ("z", "f8")])
    v["x"], v["y"], v["z"] = xyz.T
    PlyData([PlyElement.describe(v, "vertex")], text=text).write(str(tmp_path / "c.ply"))
    assert np.allclose(read_point_cloud(tmp_path / "c.ply"), xyz)
