"""build_world on problem files, `wbmp map build`, the mapping benchmark entry point."""

from pathlib import Path

import numpy as np
import pytest

from wbmp.cli import main
from wbmp.perception.build import build_world
from wbmp.perception.rosmap import read_map
from wbmp.problem import load_problem
from wbmp.robot import load_robot

PROBLEMS = Path(__file__).parent / "data" / "perception_problems"


@pytest.fixture(scope="module")
def sim_and_exact():
    problem = load_problem(PROBLEMS / "sim_kinect.yaml")
    sim = build_world(problem, load_robot(problem.robot_path))
    exact = build_world(load_problem(PROBLEMS / "exact.yaml"))
    return sim, exact


def test_simulated_views_see_the_primitives_not_the_floor(sim_and_exact):
    sim, exact = sim_and_exact
    occ = sim.grid.centres(np.argwhere(sim.grid.state() == 1))
    assert len(occ) > 500
    assert occ[:, 2].min() > 0.05  # the floor never becomes an obstacle
    d = exact.sdf.query(occ)  # distance of each sensed voxel to the true obstacles
    assert np.mean(d < 1.5 * sim.resolution) > 0.98
    for prim in sim.primitives:  # every primitive was seen by some view
        near = np.linalg.norm(occ - prim.T[:3, 3], axis=1) < 0.7
        assert near.sum() > 20
    assert len(sim.clouds) == 3 and set(sim.timings) >= {"sensing", "sdf", "total"}
    assert sim.sdf.query([[1.0, 3.0, 0.02]])[0] > 0.5  # standing on the floor is free


def test_exact_world_sdf_matches_box_distance(sim_and_exact):
    _, exact = sim_and_exact
    box = exact.primitives[0]
    assert exact.unknown_as == "occupied" and exact.grid.counts()["unknown"] == 0
    rng = np.random.default_rng(0)
    p = rng.uniform([2.6, 2.0, 0.1], [4.4, 4.0, 1.5], size=(400, 3))
    q = np.abs((p - box.T[:3, 3]) @ box.T[:3, :3]) - box.size / 2
    dist = np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(axis=1), 0)
    others = [np.linalg.norm(p - prim.T[:3, 3], axis=1) - 0.3 for prim in exact.primitives[1:]]
    far = dist < np.min(others, axis=0) - 0.2  # the box is the nearest obstacle
    far &= p[:, 2] < 1.2
    out = far & (dist > 0)
    assert out.sum() > 50
    assert np.abs(exact.sdf.query(p[out]) - dist[out]).max() <= exact.resolution
    # inside, the distance is to free space (the bottom face rests on the grid floor)
    inside = dist < -exact.resolution
    assert inside.sum() > 10 and np.all(exact.sdf.query(p[inside]) < 0)


def test_ros_map_problem_unknown_counts_as_occupied_above_the_floor():
    w = build_world(load_problem(PROBLEMS / "ros_map.yaml"))
    m = read_map(Path(__file__).parent / "data" / "maps" / "tb3_world" / "map.yaml")
    from scipy.ndimage import minimum_filter

    open_cells = np.argwhere(minimum_filter(m.state() == 0, size=9))  # 9 x 9 free patches
    xy = m.origin[:2] + (open_cells[len(open_cells) // 2] + 0.5) * m.resolution
    assert m.lookup([xy, [-4.9, -4.9]]).tolist() == [0, -1]
    assert w.sdf.query([[xy[0], xy[1], 0.5]])[0] > 0.15
    assert w.sdf.query([[xy[0], xy[1], 0.02]])[0] > 0.15  # free floor layer
    assert w.sdf.query([[-4.9, -4.9, 0.5]])[0] < 0  # unknown, counted as occupied
    assert w.grid.state()[:, :, 0].max() == 1  # walls reach the floor layer


def test_real_kinect_room_problem_is_level():
    w = build_world(load_problem(PROBLEMS / "kinect_room.yaml"))
    c = w.grid.counts()
    assert c["occupied"] > 2000 and c["free"] > 20000
    cloud = np.vstack(w.clouds)
    assert abs(np.median(cloud[cloud[:, 2] < 0.1, 2])) < 0.03  # floor returns at z = 0
    occ = w.grid.centres(np.argwhere(w.grid.state() == 1))
    assert occ[:, 2].min() > 0.05
    assert w.sdf.query([[0.9, 3.3, 0.6]])[0] > 0.1  # under camera 1: free space


def test_cli_map_build(tmp_path, capsys):
    out = tmp_path / "map.npz"
    rc = main(
        [
            "map",
            "build",
            str(PROBLEMS / "exact.yaml"),
            "-o",
            str(out),
            "--pgm",
            str(tmp_path / "slice.yaml"),
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "occupied" in text and "timings" in text
    from wbmp.perception.mapfile import load_map

    w = load_map(out)
    g = w.grid
    assert g.shape == (160, 120, 40) and g.counts()["occupied"] > 1000
    assert w.sdf.shape == g.shape
    s = read_map(tmp_path / "slice.yaml")
    assert s.data.shape == (160, 120) and s.counts()["occupied"] > 100
    assert main(["map", "build", str(tmp_path / "missing.yaml")]) == 2


def test_mapping_benchmark_runs():
    from wbmp.bench.mapping import run_mapping_benchmark

    r = run_mapping_benchmark(repeats=1)
    assert r["voxels"] == 160 * 120 * 40 and r["valid_pixels"] > 100_000
    assert r["integrate_ms"] > 0 and r["sdf_ms"] > 0 and r["occupied"] > 0


def test_robot_volume_is_free_when_unknown_counts_as_occupied():
    from wbmp.robot import load_robot

    problem = load_problem(PROBLEMS / "sim_kinect.yaml").with_world(unknown="occupied")
    robot = load_robot("robuter_ulm")
    w = build_world(problem, robot)
    q = robot.home(base=tuple(problem.start.base))
    clearance = w.sdf.query(robot.sphere_centres(q)) - robot.sphere_radii
    assert clearance.min() >= problem.options.clearance
    assert w.sdf.query([[7.5, 0.5, 1.0]])[0] < 0  # never seen: counted as occupied
