"""`wbmp bench generate --map`: reaching problems on a real ROS map, feasible by construction."""

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from wbmp.bench.generate import write_problems
from wbmp.bench.generate_map import generate_map_problems, index_map
from wbmp.perception.rosmap import read_map
from wbmp.problem import load_problem

MAP = Path(__file__).parent.parent / "problems/maps/aws_small_house/map.yaml"


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench_real")
    site = index_map(MAP)
    problems = generate_map_problems(MAP, 3, 7, out, site)
    return out, site, problems, write_problems(problems, out)


def test_problems_load_and_share_one_world(generated):
    out, _, problems, paths = generated
    assert len(paths) == 3
    loaded = [load_problem(p) for p in paths]
    assert {Path(p.world.occupancy_map).resolve() for p in loaded} == {MAP.resolve()}
    assert len({tuple(np.ravel(p.world.bounds)) for p in loaded}) == 1
    assert all(p.world.unknown == "occupied" for p in loaded)


def test_targets_are_off_a_face_at_arm_height(generated):
    _, _, _, paths = generated
    rmap = read_map(MAP)
    st = rmap.state()
    ij = np.argwhere(st != 0)  # occupied or unknown: both count as obstacles
    centres = rmap.origin[:2] + (ij + 0.5) * rmap.resolution
    tree = cKDTree(centres)
    for p in paths:
        pos = load_problem(p).goal.end_effector.position
        off = tree.query(pos[:2])[0] - 0.5 * rmap.resolution  # to the nearest cell's face
        assert 0.10 - 0.04 <= off <= 0.20 + 0.04
        assert 0.75 <= pos[2] <= 1.2


def test_start_is_free_and_far_by_the_route(generated):
    _, site, problems, paths = generated
    ctx = site.ctx
    from wbmp.perception.costmap import footprint_clearance

    for gp, p in zip(problems, paths, strict=True):
        prob = load_problem(p)
        start = np.asarray(prob.start.base)
        assert footprint_clearance(ctx.costmap, ctx.robot.footprint_circles, start[None])[0] > 0.1
        assert gp.info["route_m"] >= 5.0
        target = prob.goal.end_effector.position
        assert np.hypot(*(target[:2] - start[:2])) > 2.0


def test_same_seed_same_problems(generated, tmp_path):
    out, site, problems, _ = generated
    again = generate_map_problems(MAP, 3, 7, out, site)
    assert [g.to_yaml() for g in again] == [g.to_yaml() for g in problems]


def test_shipped_real_map_benchmark():
    root = MAP.resolve().parents[2]
    files = sorted((root / "bench_real").glob("*.yaml"))
    assert len(files) >= 16
    problems = [load_problem(f) for f in files]
    maps = {Path(p.world.occupancy_map).resolve() for p in problems}
    assert len(maps) >= 4
    for m in maps:
        assert m.is_relative_to(root / "maps")  # shipped in the repo, not read from elsewhere
        assert "Licence:" in (m.parent / "README.md").read_text()
    sizes = [np.ptp(np.asarray(p.world.bounds), axis=0)[:2] for p in problems]
    assert max(min(s) for s in sizes) >= 25.0  # at least one map of 25 x 25 m or more
