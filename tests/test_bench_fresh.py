"""Test splits drawn at evaluation time: families, witnesses, dev seeds (``wbmp bench --fresh``)."""

import json
import math

import numpy as np
import pytest

from wbmp.bench import changes, families
from wbmp.bench.fresh import CHANGE_FAMILIES, DEV_SEEDS, STATIC_FAMILIES, draw_split
from wbmp.bench.generate import write_problems
from wbmp.cli import main
from wbmp.errors import InputError
from wbmp.perception import build_world
from wbmp.problem import Problem, load_problem
from wbmp.robot import load_robot

SEED = 987_654  # never used for tuning (not in DEV_SEEDS)
ALL = {**STATIC_FAMILIES, **CHANGE_FAMILIES}


@pytest.fixture(scope="module")
def drawn(tmp_path_factory):
    """Two draws of every family (indices 0 and 1), written and read back."""
    out = tmp_path_factory.mktemp("families")
    got = {name: [f(SEED, i, out) for i in range(2)] for name, f in ALL.items()}
    return out, got


def test_seed_is_not_a_dev_seed():
    assert SEED not in DEV_SEEDS and 1 in DEV_SEEDS


def test_a_fixed_seed_gives_the_same_problems_twice(drawn):
    out, got = drawn
    for name, f in ALL.items():
        again = [f(SEED, i, out) for i in range(2)]
        for a, b in zip(got[name], again, strict=True):
            assert (a is None) == (b is None), name
            if a is not None:
                assert a.to_yaml() == b.to_yaml(), name
    other = families.door(SEED + 1, 0)
    assert other.to_yaml() != got["door"][0].to_yaml()  # the seed matters


def test_every_family_gives_valid_problems(drawn):
    out, got = drawn
    for name, gps in got.items():
        gps = [gp for gp in gps if gp is not None]
        assert gps, f"family {name} drew nothing for two indices"
        for path in write_problems(gps, out):  # the folder a map path is relative to
            p = load_problem(path)  # the schema, bounds, events replayed by name
            assert p.name.startswith(name if name != "rooms" else "bench_s")
        for gp in gps:
            if "twin" in gp.info:
                twin = Problem.from_dict(gp.info["twin"], source=out / "twin.yaml")
                assert not twin.world.events


def _dividers(data):
    return [o for o in data["world"]["obstacles"] if o.get("name", "").startswith("divider")]


def test_door_rooms_have_a_door_of_the_stated_width_between_start_and_target(drawn):
    _, got = drawn
    for gp in got["door"] + got["box_past_door"] + got["door_closes"]:
        if gp is None:
            continue
        a, b = _dividers(gp.data)
        d = gp.info["door"]
        axis, other = d["axis"], 1 - d["axis"]
        lo = a["pose"][other] + a["size"][other] / 2  # wall piece a ends, piece b begins
        hi = b["pose"][other] - b["size"][other] / 2
        assert 0.95 <= hi - lo <= 1.15
        assert a["pose"][axis] == pytest.approx(d["at"]) == b["pose"][axis]
        start = gp.data["start"]["base"][axis]
        target = gp.data["goal"]["end_effector"]["position"][axis]
        assert (start - d["at"]) * (target - d["at"]) < 0  # the wall separates them


def test_shelf_targets_have_a_horizontal_tool_axis(drawn):
    from wbmp.transforms import quat_wxyz_to_matrix

    _, got = drawn
    for gp in got["shelf"]:
        ee = gp.data["goal"]["end_effector"]
        R = quat_wxyz_to_matrix(np.asarray(ee["orientation"]))
        assert abs(R[2, 2]) < 1e-6  # tool z horizontal, into the compartment
        assert 0.6 < ee["position"][2] < 1.2


def test_changes_happen_at_least_1_5_m_of_route_ahead(drawn):
    _, got = drawn
    v = load_robot("robuter_ulm").limits.base_speed
    n = 0
    for name in CHANGE_FAMILIES:
        for gp in got[name]:
            if gp is None:
                continue
            p = Problem.from_dict(gp.data)
            obs = {o.name: o for o in p.world.obstacles if o.name}
            start = np.asarray(p.start.base[:2])
            for ev in p.world.events:
                if ev.move is not None:
                    ob, pose = obs[ev.move.name], ev.move.pose
                else:
                    ob = ev.add if ev.add is not None else obs[ev.remove]
                    pose = ob.pose
                r = ob.radius if ob.size is None else math.hypot(*ob.size[:2]) / 2
                gap = np.linalg.norm(np.asarray(pose[:2]) - start) - r - changes.FRONT
                # the robot drives at most v m/s and no route is shorter than the line
                assert gap - v * ev.at >= 1.5, (gp.name, ev)
                n += 1
    assert n >= 10


def test_door_closing_is_marked_unreachable_and_seals_the_goal_side(drawn):
    _, got = drawn
    gp = next(g for g in got["door_closes"] if g is not None)
    assert Problem.from_dict(gp.data).expect == "unreachable_goal"
    with pytest.raises(InputError, match="expect"):
        Problem.from_dict(dict(gp.data, expect="reached"))
    W, H = gp.info["room"]
    obs = gp.data["world"]["obstacles"]
    leaf = gp.data["world"]["events"][0]["add"]
    start, goal = gp.data["start"]["base"], gp.approach[0]
    assert families.connected(obs, W, H, start, goal)
    assert not families.connected(obs + [leaf], W, H, start, goal)


def test_moved_obstacle_twin_holds_both_poses(drawn):
    _, got = drawn
    gp = next(g for g in got["moved_obstacle"] if g is not None)
    twin = gp.info["twin"]["world"]["obstacles"]
    before = next(o for o in twin if o.get("name") == "moved_obstacle")
    after = next(o for o in twin if o.get("name") == "moved_obstacle_after")
    assert after["pose"][:2] == gp.data["world"]["events"][0]["move"]["pose"][:2]
    assert before["pose"][:2] != after["pose"][:2]


@pytest.mark.parametrize("name", ["kinect_free", "kinect_occupied"])
def test_kinect_rooms_never_see_their_far_side(drawn, name):
    _, got = drawn
    gp = got[name][0]
    p = Problem.from_dict(gp.data)
    assert p.world.sensing.mode == "kinect" and p.world.unknown == name.split("_")[1]
    w = build_world(p, load_robot(p.robot_path))
    st = w.grid.state()
    f = gp.info["far_side"]
    c = w.grid.axis_centres(f["axis"])
    far = f["sign"] * (c - f["at"]) > 0.0
    idx = [slice(None)] * 3
    idx[f["axis"]] = far
    assert far.sum() * w.resolution >= 1.0  # a far side of 1 m or more
    assert (st[tuple(idx)] >= 0).sum() == 0  # not one voxel of it seen
    idx[f["axis"]] = ~far
    assert (st[tuple(idx)] >= 0).sum() > 1000  # the near side was
    hidden = gp.data["world"]["obstacles"][-gp.info["hidden"] :]
    assert hidden and all(f["sign"] * (o["pose"][f["axis"]] - f["at"]) > 0 for o in hidden)


def test_draws_no_planner_solves_are_listed_apart_not_dropped(tmp_path):
    d = draw_split(2, SEED, tmp_path, family="shelf", planners=(), max_draws=3)  # no witness
    assert not d.kept and len(d.unsolved) == 3 and d.drawn == 3
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert [e["status"] for e in m["problems"]] == ["unsolved"] * d.drawn
    for e in m["problems"]:
        load_problem(e["file"])
        assert "/unsolved/" in e["file"]
    assert not list(tmp_path.glob("*.yaml"))  # nothing unsolved in the split's folder


def test_a_witnessed_door_room_is_kept_with_its_witness(tmp_path):
    d = draw_split(1, SEED, tmp_path, family="door", planners=("wbmp", "ompl"))
    assert d.drawn == len(d.kept) + len(d.unsolved) + sum(d.dropped.values())
    assert len(d.kept) == 1
    e = json.loads((tmp_path / "manifest.json").read_text())["problems"][-1]
    assert e["status"] == "kept" and e["tried"][e["witness"]] == "accepted"
    assert f"# Witness: {e['witness']} solves it, judged." in d.kept[0].read_text()
    assert len(e["witness_route"]) > 5


def test_cli_refuses_a_dev_seed_and_runs_a_fresh_one(tmp_path, capsys):
    assert main(["bench", "--fresh", "1", "--seed", "1", "--no-dev"]) == 2
    assert "dev seed" in capsys.readouterr().err
    assert main(["bench", "--fresh", "1", "--no-dev"]) == 2  # no seed given: refused too
    argv = ["bench", "--fresh", "1", "--seed", str(SEED), "--family", "shelf"]
    argv += ["--planners", "wbmp", "--witness", "wbmp,ompl", "--no-dev", "--no-progress"]
    argv += ["--fresh-dir", str(tmp_path / "split"), "-o", str(tmp_path / "r.json")]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert f"test split (seed {SEED})" in out and "drew " in out
    res = json.loads((tmp_path / "r.json").read_text())
    assert res["draw"]["seed"] == SEED and res["test"]["wbmp"]["problems"] == 1
