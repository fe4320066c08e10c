"""Occupancy grid: ray casting, clearing, real posed frames, sonar, voxelisation (items 4, 6)."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from wbmp.perception.align import fit_plane_ransac, level_frame_from_frames
from wbmp.perception.camera import SLAMBOOK_INTRINSICS, KinectIntrinsics, backproject
from wbmp.perception.io import read_depth, read_open3d_intrinsics, read_pose_list, read_redwood_log
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import Box, Sphere
from wbmp.perception.simulate import render_depth
from wbmp.perception.sonar import integrate_sonar, simulate_sonar, sonar_points
from wbmp.perception.world_map import voxelise
from wbmp.transforms import make_transform, planar_pose_matrix

DATA = Path(__file__).parent / "data"
ROOM = Path(__file__).parents[1] / "problems" / "data" / "kinect_room"
README_FLOOR_N = np.array([0.084, 0.951, 0.297])
R_LOOK_X = np.column_stack([[0, -1, 0], [0, 0, -1], [1, 0, 0]]).astype(float)


def angle_deg(a, b):
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    return np.degrees(np.arccos(min(1.0, abs(float(a @ b)))))


def fuse(depths, poses, intr, res=0.05):
    cloud = np.vstack([backproject(d, intr, T) for d, T in zip(depths, poses, strict=True)])
    lo = np.minimum(cloud.min(0), poses[:, :3, 3].min(0)) - 0.1
    hi = np.maximum(cloud.max(0), poses[:, :3, 3].max(0)) + 0.1
    grid = OccupancyGrid.from_bounds([lo, hi], res)
    for d, T in zip(depths, poses, strict=True):
        grid.integrate_depth(d, intr, T)
    return grid


def free_along_rays(grid, T, depth, intr, n=200):
    """Fraction of free voxels on ``n`` random valid rays, 0.3 m to 0.2 m before the return."""
    rng = np.random.default_rng(0)
    v, u = np.nonzero((depth >= intr.min_range) & (depth <= intr.max_range))
    pick = rng.choice(len(u), n, replace=False)
    pts = []
    for k in pick:
        ray = np.array([(u[k] - intr.cx) / intr.fx, (v[k] - intr.cy) / intr.fy, 1.0])
        z = np.arange(0.3, depth[v[k], u[k]] - 0.2, grid.resolution)
        pts.append(np.outer(z, T[:3, :3] @ ray) + T[:3, 3])
    flat, ok = grid.flat_index(np.vstack(pts))
    assert ok.all()
    return np.mean(grid.state().reshape(-1)[flat] == 0)


@pytest.fixture(scope="module")
def room():
    poses, _ = read_pose_list(ROOM / "pose.txt")
    depths = [read_depth(ROOM / "depth" / f"{i + 1}.pgm") for i in range(len(poses))]
    return depths, poses


@pytest.fixture(scope="module")
def redwood():
    poses, _ = read_redwood_log(DATA / "redwood" / "trajectory.log")
    intr = read_open3d_intrinsics(DATA / "redwood" / "camera_primesense.json")
    depths = [read_depth(DATA / "redwood" / "depth" / f"{i:05d}.png") for i in range(len(poses))]
    return depths, poses, intr


def test_slambook_room_floor_and_free_space(room):
    depths, poses = room
    grid = fuse(depths, poses, SLAMBOOK_INTRINSICS)
    occ = grid.centres(np.argwhere(grid.state() == 1))
    n, _, inliers = fit_plane_ransac(occ, threshold=0.05, normal_hint=-poses[:, :3, 1].mean(0))
    assert angle_deg(n, README_FLOOR_N) < 5.0
    assert inliers.mean() > 0.2  # the floor is the dominant plane of the occupied voxels
    for d, T in zip(depths, poses, strict=True):
        assert free_along_rays(grid, T, d, SLAMBOOK_INTRINSICS) > 0.8


def test_slambook_level_frame(room):
    depths, poses = room
    T, (n, d) = level_frame_from_frames(depths, poses, SLAMBOOK_INTRINSICS)
    assert angle_deg(n, README_FLOOR_N) < 5.0 and abs(abs(d) - 1.40) < 0.05
    stored, _ = read_pose_list(ROOM / "poses_level.txt")
    assert np.allclose(stored, T @ poses, atol=1e-6)
    cloud = np.vstack(
        [backproject(dd, SLAMBOOK_INTRINSICS, P) for dd, P in zip(depths, stored, strict=True)]
    )
    n2, d2, _ = fit_plane_ransac(cloud, threshold=0.03, normal_hint=[0, 0, 1])
    assert angle_deg(n2, [0, 0, 1]) < 1.0 and abs(d2) < 0.02  # floor is z = 0
    assert np.all(stored[:, 2, 3] > 1.2)  # cameras ~1.4 m above the floor


def test_redwood_pose_convention_by_overlap(redwood):
    depths, poses, intr = redwood

    def overlap(Ta, Tb):
        a = backproject(depths[0], intr, Ta)[::4]
        b = backproject(depths[4], intr, Tb)[::4]
        return np.mean(cKDTree(a).query(b)[0] < 0.01)

    right = overlap(poses[0], poses[4])  # .log matrices are camera-to-world
    assert right > 0.7
    assert overlap(np.linalg.inv(poses[0]), np.linalg.inv(poses[4])) < 0.5 * right
    assert overlap(np.eye(4), np.eye(4)) < 0.5 * right


def test_redwood_map_floor_and_free_space(redwood):
    depths, poses, intr = redwood
    grid = fuse(depths, poses, intr)
    occ = grid.centres(np.argwhere(grid.state() == 1))
    up = -poses[:, :3, 1].mean(0)  # the optical y axis points down
    n, d, inliers = fit_plane_ransac(occ, threshold=0.05, normal_hint=up)
    assert angle_deg(n, [0, 1, 0]) < 5.0  # this world frame has y up
    assert inliers.mean() > 0.2
    assert np.all(poses[:, :3, 3] @ n + d > 0.3)  # cameras above the floor
    for dd, T in zip(depths, poses, strict=True):
        assert free_along_rays(grid, T, dd, intr) > 0.8


def test_ray_casting_clears_a_removed_box():
    intr = KinectIntrinsics()
    T = make_transform(R_LOOK_X, [0.5, 3.0, 1.0])
    wall = Box([0.1, 6, 2], make_transform(None, [4.0, 3.0, 1.0]))
    box = Box([0.4, 0.6, 0.6], make_transform(None, [2.52, 3.01, 1.01]))
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], 0.05)
    box_vox = voxelise(grid, [box])
    seen = render_depth([wall, box], T, intr, floor=True)
    for _ in range(3):  # seen three times: log-odds saturate
        grid.integrate_depth(seen, intr, T, floor_height=0.05)
    front = grid.state()[box_vox] == 1
    assert front.sum() >= 100  # the face towards the camera is occupied
    empty = render_depth([wall], T, intr, floor=True)
    states = []
    for _ in range(3):
        grid.integrate_depth(empty, intr, T, floor_height=0.05)
        states.append(grid.state()[box_vox][front])
    assert not (states[1] == 1).any()  # saturated: no longer occupied after two frames
    assert (states[2] == 0).all()  # free after three
    flat, _ = grid.flat_index(backproject(empty, intr, T))
    wall_hits = flat[backproject(empty, intr, T)[:, 2] > 0.05]
    assert (grid.state().reshape(-1)[wall_hits] == 1).mean() > 0.99


def test_cloud_rays_match_depth_projection():
    intr = KinectIntrinsics()
    T = make_transform(R_LOOK_X, [0.5, 3.0, 1.0])
    wall = Box([0.1, 6, 2], make_transform(None, [3.0, 3.0, 1.0]))
    depth = render_depth([wall], T, intr, floor=False)
    a = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], 0.05)
    b = OccupancyGrid.from_bounds([[0, 0, 0], [5, 6, 2]], 0.05)
    a.integrate_depth(depth, intr, T)
    b.integrate_cloud(backproject(depth, intr, T), T[:3, 3])
    sa, sb = a.state(), b.state()
    assert np.array_equal(sa == 1, sb == 1)
    both_seen = (sa != -1) & (sb != -1)
    assert (sa[both_seen] == sb[both_seen]).mean() > 0.99
    assert (sb == 0).sum() > 0.8 * (sa == 0).sum()


def test_sonar_projection_and_insertion():
    from wbmp.robot import load_robot

    sonars = load_robot("robuter_ulm").sonars
    assert sonars.shape == (24, 4)
    base = (1.0, 2.0, 0.3)
    ranges = np.linspace(0.5, 2.0, 24)
    pts = sonar_points(base, sonars, ranges)
    Tb = planar_pose_matrix(*base)
    local = (
        sonars[:, :3]
        + ranges[:, None] * np.c_[np.cos(sonars[:, 3]), np.sin(sonars[:, 3]), 0 * ranges]
    )
    assert np.allclose(pts, local @ Tb[:3, :3].T + Tb[:3, 3])
    wall = Box([0.2, 4.0, 1.0], make_transform(None, [2.7, 2.0, 0.5]))
    base = (1.0, 2.0, 0.0)
    r = simulate_sonar([wall], base, sonars, max_range=3.0)
    front = np.abs(sonars[:, 3]) < 1e-6
    assert np.allclose(r[front], 2.6 - 1.0 - sonars[front, 0])
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [4, 4, 1]], 0.05)
    integrate_sonar(grid, base, sonars, r, max_range=3.0)
    s = grid.state()
    hits, _ = grid.flat_index(sonar_points(base, sonars, r)[front])
    assert (s.reshape(-1)[hits] == 1).all()
    mid, _ = grid.flat_index(sonar_points(base, sonars, r / 2)[front])
    assert (s.reshape(-1)[mid] == 0).all()


def test_exact_voxelisation_volume_and_states(tmp_path):
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [4, 4, 2]], 0.05)
    box = Box([1.0, 0.5, 0.4], make_transform(None, [1.0, 1.0, 0.2]))
    ball = Sphere(0.5, make_transform(None, [3.0, 3.0, 1.0]))
    m = voxelise(grid, [box, ball])
    vol = m.sum() * 0.05**3
    assert vol == pytest.approx(0.2 + 4 / 3 * np.pi * 0.125, rel=0.03)
    grid.logodds[:] = grid.l_min
    grid.set_occupied(m)
    assert grid.counts()["occupied"] == m.sum() and grid.counts()["unknown"] == 0
    grid.logodds[0, 0, 0] = 0.0
    assert grid.occupied_mask("occupied")[0, 0, 0] and not grid.occupied_mask("free")[0, 0, 0]
    grid.save(tmp_path / "g.npz")
    g2 = OccupancyGrid.load(tmp_path / "g.npz")
    assert np.array_equal(g2.state(), grid.state()) and np.allclose(g2.origin, grid.origin)


def test_readings_beyond_max_range_clear_up_to_max_range():
    intr = KinectIntrinsics()
    T = make_transform(R_LOOK_X, [0.5, 3.0, 1.0])
    depth = np.full((480, 640), 6.0)  # a wall at 6 m: beyond the 4 m range
    grid = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    grid.integrate_depth(depth, intr, T)
    s = grid.state()
    assert not (s == 1).any()
    axis = np.c_[np.arange(0.6, 8.0, 0.05) + 0.5, np.full(148, 3.0), np.full(148, 1.0)]
    flat, _ = grid.flat_index(axis)
    along = s.reshape(-1)[flat]
    x = axis[: len(along), 0]
    assert (along[(x > 1.0) & (x < 4.3)] == 0).all() and (along[x > 4.7] == -1).all()
    g2 = OccupancyGrid.from_bounds([[0, 0, 0], [8, 6, 2]], 0.05)
    g2.integrate_depth(depth, intr, T, clear_beyond_range=False)
    assert g2.counts()["unknown"] == g2.logodds.size
