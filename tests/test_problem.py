"""Problem schema: defaults, normalisation, paths, Python construction, fuzzing."""

from __future__ import annotations

import copy
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from wbmp.errors import InputError
from wbmp.paths import models_dir
from wbmp.problem import (
    KINECT_V1,
    EndEffectorGoal,
    Goal,
    ObstacleSpec,
    PlanOptions,
    Problem,
    Start,
    WorldSpec,
    arm_joint_limits,
    load_problem,
)
from wbmp.robot.limits import RobotLimits

DATA = Path(__file__).parent / "data"
MINIMAL = DATA / "problems" / "minimal.yaml"

TABLE_2_1_DEG = [(-95, 96), (-24, 88), (-2, 160), (-50, 107), (-73, 40), (-91, 91)]


@pytest.fixture(scope="module")
def base_dict():
    return yaml.safe_load(MINIMAL.read_text())


def _write(tmp_path, d, name="p.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    return path


def test_minimal_loads_with_defaults():
    p = load_problem(MINIMAL)
    assert p.name == "minimal" and p.robot == "robuter_ulm"
    assert p.source == MINIMAL.resolve() and p.base_dir == MINIMAL.resolve().parent
    assert p.robot_path == models_dir() / "robuter_ulm.yaml"
    np.testing.assert_array_equal(p.start.base, [1, 1, 0])
    assert p.start.arm == "home"
    ee = p.goal.end_effector
    np.testing.assert_array_equal(ee.position, [5, 3, 0.9])
    assert ee.orientation is None and ee.position_tolerance == 0.005
    assert ee.orientation_tolerance == 0.05 and p.goal.base is None
    lo, hi = p.world.bounds
    np.testing.assert_array_equal(hi - lo, [8, 6, 2])
    (table,) = p.world.obstacles
    assert table.type == "box" and table.radius is None
    np.testing.assert_array_equal(table.size, [1.2, 0.8, 0.75])
    assert p.world.unknown == "free" and p.world.sensing.mode == "exact"
    o = p.options
    assert (o.knots, o.clearance, o.time_limit, o.sample_dt, o.seed) == (40, 0.05, 10.0, 0.01, 0)
    assert PlanOptions().knots is None  # by default the planner picks 20, 30, 40, 60 or 80
    assert dict(o.limits) == {}


def test_name_defaults_to_file_stem(tmp_path, base_dict):
    d = dict(base_dict)
    d.pop("name")
    assert load_problem(_write(tmp_path, d, "office_reach.yaml")).name == "office_reach"
    assert Problem.from_dict(d).name == "problem"


def test_quaternions_are_normalised(base_dict):
    d = copy.deepcopy(base_dict)
    d["goal"]["end_effector"]["orientation"] = [2, 0, 2, 0]
    d["world"]["obstacles"][0]["pose"] = [5.6, 3, 0.375, 0, 0, 0, 3]
    p = Problem.from_dict(d)
    np.testing.assert_allclose(p.goal.end_effector.orientation, [0.5**0.5, 0, 0.5**0.5, 0])
    np.testing.assert_allclose(p.world.obstacles[0].pose[3:], [0, 0, 0, 1])


def test_arrays_are_read_only():
    p = load_problem(MINIMAL)
    with pytest.raises(ValueError):
        p.start.base[0] = 3.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.start.arm = "x"


def test_full_problem_all_sections(tmp_path, base_dict):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "0001.png").write_bytes(
        (DATA / "bad_problems/frames/depth.png").read_bytes()
    )
    np.save(tmp_path / "cloud.npy", np.zeros((3, 3)))
    (tmp_path / "map.yaml").write_text("image: map.pgm\n")
    d = copy.deepcopy(base_dict)
    d["goal"]["base"] = [6.0, 2.5, None]
    d["start"]["arm"] = [0.0, 0.5, 1.0, 0.0, 0.0, 0.0]
    d["world"].update(
        occupancy_map="map.yaml",
        wall_height=2.5,
        depth_frames=[
            {
                "depth": "frames/0001.png",
                "pose": [1, 1, 1, 1, 0, 0, 0],
                "intrinsics": {"fx": 500, "fy": 501, "cx": 320, "cy": 240},
                "depth_scale": 1000,
            }
        ],
        point_clouds=[{"file": "cloud.npy", "pose": [0, 0, 0, 1, 0, 0, 0]}],
        sensing={"mode": "kinect", "views": [[0.5, 0.5, 0.0], [3, 3, 1.57]]},
        obstacles=d["world"]["obstacles"]
        + [
            {"type": "cylinder", "radius": 0.2, "height": 1.8, "pose": [2, 4, 0.9, 1, 0, 0, 0]},
            {"type": "sphere", "radius": 0.3, "pose": [5, 5, 1, 1, 0, 0, 0]},
        ],
    )
    d["options"]["limits"] = {"base_speed": 0.5, "arm_speed": [0.5] * 6, "arm_accel": 1.5}
    p = load_problem(_write(tmp_path, d))
    assert p.goal.base == (6.0, 2.5, None)
    assert p.world.occupancy_map == tmp_path / "map.yaml"  # relative to the problem file
    frame = p.world.depth_frames[0]
    assert frame.depth == tmp_path / "frames" / "0001.png" and frame.depth_scale == 1000
    assert (frame.intrinsics.fx, frame.intrinsics.cy) == (500, 240)
    assert p.world.point_clouds[0].file == tmp_path / "cloud.npy"
    assert len(p.world.sensing.views) == 2
    limits = p.options.limits.apply(RobotLimits())
    assert limits.base_speed == 0.5 and limits.arm_accel == (1.5,) * 6
    assert limits.arm_speed == (0.5,) * 6 and limits.base_yaw_rate == 1.0
    text = p.summary()
    for words in ("1 box, 1 cylinder, 1 sphere", "any heading", "2 views", "base_speed=0.5"):
        assert words in text
    # round trip through plain data
    assert Problem.from_dict(p.to_dict(), source=p.source) == p


def test_default_intrinsics_are_kinect_v1(tmp_path, base_dict):
    d = copy.deepcopy(base_dict)
    (tmp_path / "d.png").write_bytes((DATA / "bad_problems/frames/depth.png").read_bytes())
    d["world"]["depth_frames"] = [{"depth": "d.png", "pose": [1, 1, 1, 1, 0, 0, 0]}]
    p = load_problem(_write(tmp_path, d))
    assert p.world.depth_frames[0].intrinsics == KINECT_V1
    assert (KINECT_V1.fx, KINECT_V1.fy, KINECT_V1.cx, KINECT_V1.cy) == (525, 525, 319.5, 239.5)
    assert p.world.depth_frames[0].depth_scale == 5000


def test_exponent_without_dot_is_a_number(tmp_path):
    text = MINIMAL.read_text().replace("clearance: 0.05", "clearance: 5e-2")
    assert load_problem(_write_text(tmp_path, text)).options.clearance == 0.05


def _write_text(tmp_path, text):
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return path


def test_robot_as_a_relative_path(tmp_path, base_dict):
    (tmp_path / "models").mkdir()
    model = tmp_path / "models" / "mine.yaml"
    model.write_text("joints:\n  ulm_q1: {lower: -0.1, upper: 0.1}\n")
    d = copy.deepcopy(base_dict)
    d["robot"] = "models/mine.yaml"
    d["start"]["arm"] = [0.2, 0, 0, 0, 0, 0]
    with pytest.raises(InputError) as exc:
        load_problem(_write(tmp_path, d))
    assert exc.value.field == "start.arm[0]"  # limit read from that model file
    d["start"]["arm"] = [0.05, 0, 0, 0, 0, 0]
    p = load_problem(_write(tmp_path, d))
    assert p.robot_path == model and p.robot == str(model)


def test_arm_limits_from_the_model_match_table_2_1():
    lo, hi = arm_joint_limits(models_dir() / "robuter_ulm.yaml")
    np.testing.assert_allclose(np.degrees(lo), [a for a, _ in TABLE_2_1_DEG], atol=1e-9)
    np.testing.assert_allclose(np.degrees(hi), [b for _, b in TABLE_2_1_DEG], atol=1e-9)


def test_start_arm_on_the_limits_is_accepted(base_dict):
    lo, hi = arm_joint_limits(models_dir() / "robuter_ulm.yaml")
    for q in (lo, hi):
        d = copy.deepcopy(base_dict)
        d["start"]["arm"] = q.tolist()
        np.testing.assert_array_equal(Problem.from_dict(d).start.arm, q)


def _python_problem(**kw):
    return Problem(
        start=Start(base=[1, 1, 0]),
        goal=Goal(end_effector=EndEffectorGoal(position=[5, 3, 0.9])),
        world=WorldSpec(
            bounds=[[0, 0, 0], [8, 6, 2]],
            obstacles=[ObstacleSpec("box", [5.6, 3, 0.375, 1, 0, 0, 0], size=[1.2, 0.8, 0.75])],
        ),
        name="minimal",
        **kw,
    )


def test_python_construction_equals_the_file():
    p = _python_problem(options=PlanOptions(knots=40), robot="robuter_ulm")
    f = load_problem(MINIMAL)
    assert p.source is None
    assert p.to_dict()["world"]["obstacles"] == f.to_dict()["world"]["obstacles"]
    assert p.with_world(sensing={"mode": "exact"}) == f


def test_python_construction_is_validated():
    with pytest.raises(InputError, match="3 numbers") as exc:
        Start(base=[1, 1])
    assert exc.value.field == "base"
    with pytest.raises(InputError) as exc:
        _python_problem().with_start(base=[9, 9, 0])
    assert exc.value.field == "start.base"
    with pytest.raises(InputError) as exc:
        ObstacleSpec("box", [0, 0, 0, 1, 0, 0, 0], size=[1, 1, -1])
    assert exc.value.field == "size[2]"
    with pytest.raises(InputError):
        Goal()
    with pytest.raises(InputError) as exc:
        Problem.from_dict(
            {
                "start": {"base": [1, 1, 0]},
                "goal": {"base": [2, 2, None]},
                "world": {"bounds": [[0, 0, 0], [8, 6, 2]], "resolution": 0},
            }
        )
    assert exc.value.field == "world.resolution" and exc.value.file is None


def test_replace_helpers():
    p = load_problem(MINIMAL)
    q = p.with_options(clearance=0.1, limits={"base_speed": 0.3})
    assert q.options.clearance == 0.1 and q.options.limits["base_speed"] == 0.3
    assert p.options.clearance == 0.05  # unchanged
    assert p.with_goal(base=(6, 2, 1.0)).goal.base == (6.0, 2.0, 1.0)
    assert p.replace(name="other").name == "other"
    assert dataclasses.replace(p.options, knots=10).knots == 10
    with pytest.raises(InputError) as exc:
        p.with_options(knots=3)
    assert exc.value.field == "knots"
    with pytest.raises(InputError) as exc:
        p.with_options(limits={"warp": 9})
    assert exc.value.field == "limits.warp"
    assert hash(p) == hash(load_problem(MINIMAL)) and p == load_problem(MINIMAL)


# ---------------------------------------------------------------- property-based fuzzing

_junk = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**30), 10**30)
    | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12)
    | st.sampled_from(["home", "box", "kinect", "free", "robuter_ulm", "", "\x00"]),
    lambda inner: (
        st.lists(inner, max_size=8) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, (*prefix, i))


def _get(node, path):
    for k in path:
        node = node[k]
    return node


@st.composite
def _mutated(draw, base):
    d = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(d) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent, key = _get(d, path[:-1]), path[-1]
        action = draw(st.sampled_from(["drop", "junk", "longer", "shorter", "extra_key"]))
        if action == "drop":
            del parent[key]
        elif action == "junk":
            parent[key] = draw(_junk)
        elif action == "longer" and isinstance(parent[key], list):
            parent[key].append(draw(_junk))
        elif action == "shorter" and isinstance(parent[key], list) and parent[key]:
            parent[key].pop()
        elif action == "extra_key" and isinstance(parent[key], dict):
            parent[key][draw(st.text(max_size=6))] = draw(_junk)
        else:
            parent[key] = draw(st.floats(-1e3, 1e3) | st.integers(-5, 50))
    return d


BASE = yaml.safe_load(MINIMAL.read_text())
BASE["goal"]["base"] = [5, 2, 0.5]
BASE["goal"]["end_effector"]["orientation"] = [1, 0, 0, 0]
BASE["start"]["arm"] = [0, 0.5, 1.0, 0, 0, 0]
BASE["world"]["obstacles"] += [
    {"type": "cylinder", "radius": 0.2, "height": 1.8, "pose": [2, 4, 0.9, 1, 0, 0, 0]},
    {"type": "sphere", "radius": 0.3, "pose": [5, 5, 1, 1, 0, 0, 0]},
]
BASE["world"]["sensing"] = {"mode": "kinect", "views": [[0.5, 0.5, 0.0]]}
BASE["world"]["depth_frames"] = [
    {
        "depth": str(DATA / "bad_problems/frames/depth.png"),
        "pose": [1, 1, 1, 1, 0, 0, 0],
        "intrinsics": "kinect_v1",
    }
]
BASE["options"]["limits"] = {"base_speed": 1.0, "arm_speed": [1, 1, 1, 1, 1, 1]}


def test_fuzz_base_is_valid(tmp_path):
    p = Problem.from_dict(BASE, source=MINIMAL)
    q = load_problem(_write(tmp_path, BASE))
    assert p.world.obstacles == q.world.obstacles and p.goal == q.goal


@settings(
    max_examples=200,
    deadline=None,
    derandomize=True,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.data_too_large,
        HealthCheck.function_scoped_fixture,
    ],
)
@given(_mutated(BASE))
def test_fuzz_mutations_raise_only_input_error(tmp_path, d):
    path = tmp_path / "mutated.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False, allow_unicode=True))
    try:
        p = load_problem(path)
    except InputError as exc:
        assert exc.file == str(path)
        assert "\n" not in str(exc)
        return
    # whatever was accepted is fully valid and finite
    assert np.all(np.isfinite(p.start.base))
    assert math.isfinite(p.options.clearance)
    assert p.goal.base is not None or p.goal.end_effector is not None


@settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(st.binary(max_size=200) | st.text(max_size=200).map(str.encode))
def test_fuzz_file_contents_raise_only_input_error(tmp_path, raw):
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(raw)
    with pytest.raises(InputError) as exc:
        load_problem(path)
    assert exc.value.file == str(path)
