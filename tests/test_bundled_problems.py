"""Every bundled problem (problems/*.yaml) loads, its map builds and its start is free."""

from pathlib import Path

import numpy as np
import pytest

from wbmp.perception.build import build_world
from wbmp.perception.costmap import BaseCostmap, footprint_clearance
from wbmp.perception.world_map import sdf_mask
from wbmp.problem import load_problem
from wbmp.robot import load_robot

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"
FILES = sorted(PROBLEMS.glob("*.yaml"))
EXPECTED = {
    "open_room",
    "office_cluttered",
    "narrow_door",
    "shelf_reach",
    "sim_kinect_room",
    "house_counter",
    "kinect_room_table",
}


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def test_the_bundled_set_is_complete_and_each_file_says_what_it_tests():
    assert {p.stem for p in FILES} >= EXPECTED
    for p in FILES:
        first = p.read_text().splitlines()[0]
        assert first.startswith("# Tests "), p.name


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_problem_loads_and_its_map_builds_with_the_start_free(path, robot):
    problem = load_problem(path)
    world = build_world(problem, robot)
    mask = sdf_mask(world.grid, world.unknown_as)
    assert mask.any() and not mask.all()
    cm = BaseCostmap.from_mask3d(mask, world.grid.origin, world.resolution)
    start = np.asarray(problem.start.base, float)[None]
    assert footprint_clearance(cm, robot.footprint_circles, start)[0] >= 0.0
    # the start arm is free in the 3-D map and the target is outside every obstacle
    q = robot.home(base=tuple(problem.start.base))
    sph = world.sdf.query(robot.sphere_centres(q)) - robot.sphere_radii
    assert sph.min() > 0.0
    target = np.asarray(problem.goal.end_effector.position, float)
    assert world.sdf.query(target[None])[0] > 0.05


def test_office_straight_line_to_the_goal_collides(robot):
    """The seed matters: driving straight from the start towards the goal hits the pillar."""
    problem = load_problem(PROBLEMS / "office_cluttered.yaml")
    world = build_world(problem, robot)
    cm = BaseCostmap.from_mask3d(world.grid.occupied_mask("free"), world.grid.origin, 0.05)
    s = np.asarray(problem.start.base[:2], float)
    g = np.asarray(problem.goal.end_effector.position[:2], float)
    th = np.arctan2(*(g - s)[::-1])
    line = [(*(s + f * (g - s)), th) for f in np.linspace(0, 1, 200)]
    assert footprint_clearance(cm, robot.footprint_circles, np.array(line)).min() < 0.0


def test_narrow_door_is_one_metre_and_the_start_faces_away():
    problem = load_problem(PROBLEMS / "narrow_door.yaml")
    walls = [o for o in problem.world.obstacles if abs(o.pose[0] - 5.0) < 1e-9 and o.size[0] < 0.2]
    gaps = sorted((o.pose[1] - o.size[1] / 2, o.pose[1] + o.size[1] / 2) for o in walls)
    assert gaps[1][0] - gaps[0][1] == pytest.approx(1.0)
    assert np.cos(problem.start.base[2]) < -0.99  # facing -x, the door is at +x


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_every_primitive_is_at_least_one_voxel_thick(path):
    """Exact sensing occupies voxels whose centre is inside: thinner parts could vanish."""
    problem = load_problem(path)
    for ob in problem.world.obstacles:
        dims = ob.size if ob.type == "box" else [2 * ob.radius] * 2 + [ob.height or 2 * ob.radius]
        assert min(dims) >= problem.world.resolution, (path.name, ob)
