"""``wbmp bench generate``: deterministic, loadable, feasible-by-construction problems."""

from pathlib import Path

import numpy as np
import pytest

from wbmp.bench.generate import INSCRIBED, generate_problems, write_problems
from wbmp.cli import main
from wbmp.perception.costmap import BaseCostmap, footprint_clearance, free_components
from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.primitives import primitives_from_problem
from wbmp.perception.world_map import voxelise
from wbmp.problem import load_problem
from wbmp.robot import load_robot

SHIPPED = Path(__file__).resolve().parents[1] / "problems" / "bench"
N, SEED = 30, 1


@pytest.fixture(scope="module")
def generated():
    return generate_problems(N, SEED)


@pytest.fixture(scope="module")
def robot():
    return load_robot("robuter_ulm")


def _texts(directory):
    return {p.name: p.read_bytes() for p in sorted(Path(directory).glob("*.yaml"))}


def test_same_seed_gives_identical_files_and_the_shipped_set_is_current(tmp_path):
    assert (
        main(
            ["bench", "generate", "--rooms", str(N), "--seed", str(SEED), "-o", str(tmp_path / "a")]
        )
        == 0
    )
    write_problems(generate_problems(N, SEED), tmp_path / "b")
    a, b = _texts(tmp_path / "a"), _texts(tmp_path / "b")
    assert len(a) == N and a == b
    assert _texts(SHIPPED) == a  # problems/bench is `wbmp bench generate --rooms 30 --seed 1`
    other = generate_problems(3, SEED + 1)
    assert [g.to_yaml() for g in other] != [g.to_yaml() for g in generate_problems(3, SEED)]
    # problem i does not depend on how many are generated
    assert generate_problems(5, SEED)[4].to_yaml() == generate_problems(N, SEED)[4].to_yaml()


def test_every_generated_problem_loads_with_a_header_and_the_mix_is_varied():
    problems = [load_problem(p) for p in sorted(SHIPPED.glob("*.yaml"))]
    assert len(problems) >= 30
    for p in sorted(SHIPPED.glob("*.yaml")):
        assert p.read_text().startswith("# wbmp bench generate --seed 1, index ")
    modes = {p.world.sensing.mode for p in problems}
    assert modes == {"exact", "kinect"}
    for p in problems:
        lo, hi = p.world.bounds
        assert 6.0 <= hi[0] - lo[0] <= 10.0 and 5.0 <= hi[1] - lo[1] <= 8.0
        if p.world.sensing.mode == "kinect":
            assert 2 <= len(p.world.sensing.views) <= 3
    oriented = [p for p in problems if p.goal.end_effector.orientation is not None]
    assert 3 <= len(oriented) < len(problems)


def test_start_and_approach_are_free_and_connected_in_the_costmap(generated, robot):
    """Exact voxelisation of the band below 0.6 m -> the planner's 2-D costmap."""
    for gp in generated:
        p = load_problem(SHIPPED / f"{gp.name}.yaml")
        lo, hi = p.world.bounds
        grid = OccupancyGrid.from_bounds((lo, [hi[0], hi[1], 0.6]), p.world.resolution)
        mask = voxelise(grid, primitives_from_problem(p))  # what exact sensing occupies
        cm = BaseCostmap.from_mask3d(mask, grid.origin, grid.resolution)
        start = np.asarray(p.start.base, float)
        assert footprint_clearance(cm, robot.footprint_circles, start[None])[0] >= 0.1, gp.name
        centre, size, yaw = gp.approach
        u = np.linspace(-size[0] / 2, size[0] / 2, 15)
        v = np.linspace(-size[1] / 2, size[1] / 2, 11)
        U, V = (a.ravel() for a in np.meshgrid(u, v))
        c, s = np.cos(yaw), np.sin(yaw)
        pts = np.stack([centre[0] + c * U - s * V, centre[1] + s * U + c * V], axis=1)
        assert cm.query(pts).min() > 0.0, gp.name  # the whole approach area is free
        labels = free_components(cm, INSCRIBED)
        fc = start[:2] + 0.0725 * np.array([np.cos(start[2]), np.sin(start[2])])
        ls = labels[tuple(cm.cell_of(fc[None])[0])]
        la = labels[tuple(cm.cell_of(np.asarray(centre)[None])[0])]
        assert ls > 0 and ls == la, gp.name
        # simulated views stand in free space too (their robot volume is cleared)
        if p.world.sensing.mode == "kinect":
            views = np.asarray(p.world.sensing.views, float)
            assert footprint_clearance(cm, robot.footprint_circles, views).min() > 0.1


def test_targets_are_not_inside_obstacles():
    rng = np.random.default_rng(0)
    ball = rng.normal(size=(64, 3))
    ball = 0.05 * ball / np.linalg.norm(ball, axis=1, keepdims=True)
    for path in sorted(SHIPPED.glob("*.yaml")):
        p = load_problem(path)
        t = np.asarray(p.goal.end_effector.position, float)
        pts = np.vstack([t, t + ball])
        lo, hi = p.world.bounds
        assert np.all(t > lo + 0.3) and np.all(t[:2] < hi[:2] - 0.3)
        assert 0.8 < t[2] < 1.25
        for prim in primitives_from_problem(p):
            local = (pts - prim.T[:3, 3]) @ prim.T[:3, :3]
            assert not prim.local_inside(local).any(), (path.name, prim)


def test_cli_generate_reports_and_rejects_bad_counts(tmp_path, capsys):
    assert main(["bench", "generate", "--rooms", "2", "--seed", "7", "-o", str(tmp_path)]) == 0
    assert "wrote 2 problems" in capsys.readouterr().out
    assert len(list(tmp_path.glob("*.yaml"))) == 2
    assert main(["bench", "generate", "--rooms", "0", "-o", str(tmp_path)]) == 2


def test_every_generated_primitive_is_at_least_one_voxel_thick():
    for path in sorted(SHIPPED.glob("*.yaml")):
        p = load_problem(path)
        for ob in p.world.obstacles:
            dims = ob.size if ob.type == "box" else [2 * ob.radius, ob.height]
            assert min(dims) > p.world.resolution, (path.name, ob)
