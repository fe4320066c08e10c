"""Every broken problem file gives exit code 2 and one clear line, never a traceback."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from wbmp.cli import main

DATA = Path(__file__).parent / "data"
BAD = DATA / "bad_problems"
MINIMAL = DATA / "problems" / "minimal.yaml"

# file -> (field path named in the message, or "" for file-level errors; words expected)
EXPECTED = {
    "bad_intrinsics.yaml": ("world.depth_frames[0].intrinsics", "'kinect_v1' or a mapping"),
    "binary_junk.yaml": ("", "not a text file"),
    "bounds_flat.yaml": ("world.bounds", "expected [[x, y, z], [x, y, z]]"),
    "bounds_inverted.yaml": ("world.bounds", "upper corner > lower corner"),
    "clearance_negative.yaml": ("options.clearance", "number >= 0"),
    "comments_only.yaml": ("", "expected a mapping"),
    "depth_scale_zero.yaml": ("world.depth_frames[0].depth_scale", "positive number"),
    "duplicate_key.yaml": ("", "duplicate key 'start'"),
    "empty.yaml": ("", "the file is empty"),
    "event_duplicate_name.yaml": ("world.events[0].add.name", "duplicate obstacle name 'chair'"),
    "event_moved_after_removal.yaml": ("world.events[1].move.name", "no obstacle named 'chair'"),
    "event_negative_time.yaml": ("world.events[0].at", "number >= 0"),
    "event_two_kinds.yaml": ("world.events[0]", "exactly one of add / remove / move"),
    "event_unknown_name.yaml": ("world.events[0].remove", "no obstacle named 'table'"),
    "empty_goal.yaml": ("goal", "at least one of base / end_effector"),
    "goal_base_outside.yaml": ("goal.base", "outside world.bounds"),
    "goal_base_theta_text.yaml": ("goal.base[2]", "expected a number"),
    "goal_ee_outside.yaml": ("goal.end_effector.position", "outside world.bounds"),
    "goal_ee_position_inf.yaml": ("goal.end_effector.position[1]", "finite"),
    "goal_ee_unknown_key.yaml": ("goal.end_effector.pos", "unknown key 'pos'"),
    "goal_quat_three.yaml": ("goal.end_effector.orientation", "wxyz quaternion"),
    "goal_quat_zero.yaml": ("goal.end_effector.orientation", "norm 0"),
    "goal_tolerance_negative.yaml": ("goal.end_effector.position_tolerance", "positive number"),
    "intrinsics_missing_cy.yaml": ("world.depth_frames[0].intrinsics.cy", "missing"),
    "knots_fraction.yaml": ("options.knots", "integer >= 4"),
    "knots_small.yaml": ("options.knots", "integer >= 4"),
    "limit_arm_five.yaml": ("options.limits.arm_speed", "6 numbers"),
    "limit_negative.yaml": ("options.limits.arm_speed", "positive number"),
    "limit_unknown_name.yaml": ("options.limits.base_sped", "unknown limit"),
    "missing_depth_frame.yaml": ("world.depth_frames[0].depth", "file not found"),
    "missing_goal.yaml": ("goal", "missing"),
    "missing_occupancy_map.yaml": ("world.occupancy_map", "file not found"),
    "missing_point_cloud.yaml": ("world.point_clouds[0].file", "file not found"),
    "missing_start.yaml": ("start", "missing"),
    "missing_world.yaml": ("world", "missing"),
    "name_list.yaml": ("name", "non-empty text"),
    "nul_bytes.yaml": ("", "binary data"),
    "obstacle_duplicate_name.yaml": ("world.obstacles[1].name", "duplicate obstacle name"),
    "obstacle_bad_type.yaml": ("world.obstacles[0].type", "box, cylinder, sphere"),
    "obstacle_box_size_negative.yaml": ("world.obstacles[0].size[1]", "positive number"),
    "obstacle_box_size_two.yaml": ("world.obstacles[0].size", "3 numbers"),
    "obstacle_cylinder_no_height.yaml": ("world.obstacles[1].height", "needs radius, height"),
    "obstacle_missing_pose.yaml": ("world.obstacles[0].pose", "missing"),
    "obstacle_pose_quat_zero.yaml": ("world.obstacles[0].pose", "norm 0"),
    "obstacle_pose_six.yaml": ("world.obstacles[0].pose", "[x, y, z, qw, qx, qy, qz]"),
    "obstacle_sphere_inf_radius.yaml": ("world.obstacles[1].radius", "finite"),
    "obstacle_sphere_with_size.yaml": ("world.obstacles[1].size", "a sphere has no size"),
    "obstacles_mapping.yaml": ("world.obstacles", "expected a list"),
    "options_list.yaml": ("options", "expected a mapping"),
    "point_cloud_png.yaml": ("world.point_clouds[0].file", ".ply, .pcd or .npy"),
    "python_tag.yaml": ("", "invalid YAML at line 2"),
    "resolution_negative.yaml": ("world.resolution", "positive number"),
    "resolution_text.yaml": ("world.resolution", "got text '5cm'"),
    "resolution_tiny.yaml": ("world.resolution", "voxels"),
    "robot_missing_path.yaml": ("robot", "file not found"),
    "robot_unknown.yaml": ("robot", "unknown robot model 'robuter_xl'"),
    "sample_dt_text.yaml": ("options.sample_dt", "positive number"),
    "seed_negative.yaml": ("options.seed", "integer >= 0"),
    "sensing_rate_zero.yaml": ("world.sensing.rate", "positive number"),
    "sensing_mode_lidar.yaml": ("world.sensing.mode", "kinect, exact"),
    "start_arm_degrees.yaml": ("start.arm[1]", "outside the joint limits"),
    "start_arm_five.yaml": ("start.arm", '"home" or 6 angles'),
    "start_arm_limit.yaml": ("start.arm[2]", "outside the joint limits"),
    "start_arm_word.yaml": ("start.arm", '"home" or 6 angles'),
    "start_base_nan.yaml": ("start.base[0]", "finite"),
    "start_base_short.yaml": ("start.base", "3 numbers"),
    "start_base_text.yaml": ("start.base", "3 numbers"),
    "start_outside_bounds.yaml": ("start.base", "outside world.bounds"),
    "syntax_error.yaml": ("", "YAML syntax error at line 5"),
    "tab_indent.yaml": ("", "YAML syntax error at line 3"),
    "time_limit_zero.yaml": ("options.time_limit", "positive number"),
    "top_level_list.yaml": ("", "at the top level"),
    "top_level_text.yaml": ("", "at the top level"),
    "unknown_top_key.yaml": ("goals", "did you mean 'goal'"),
    "unknown_word.yaml": ("world.unknown", "free, occupied"),
    "view_outside.yaml": ("world.sensing.views[1]", "outside world.bounds"),
    "wall_height_negative.yaml": ("world.wall_height", "positive number"),
    "whitespace_only.yaml": ("", "the file is empty"),
}


def test_every_bad_file_is_listed():
    on_disk = {p.name for p in BAD.glob("*.yaml")}
    assert on_disk == set(EXPECTED)
    assert len(on_disk) >= 30


def _check_line(err: str, name: str, field: str, words: str):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert line.startswith("wbmp: error: ")
    assert "Traceback" not in err
    assert str(BAD / name) in line  # the file
    if field:
        assert f"{name}: {field}: " in line  # the field path, right after the file
    assert words in line


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_check_exit_2_one_line(name, capsys):
    field, words = EXPECTED[name]
    rc = main(["check", str(BAD / name)])
    out, err = capsys.readouterr()
    assert rc == 2
    assert out == ""
    _check_line(err, name, field, words)


@pytest.mark.parametrize("name", ["missing_goal.yaml", "binary_junk.yaml", "start_arm_limit.yaml"])
def test_solve_exit_2_one_line(name, capsys):
    field, words = EXPECTED[name]
    rc = main(["solve", str(BAD / name)])
    out, err = capsys.readouterr()
    assert rc == 2
    assert out == ""
    _check_line(err, name, field, words)


def _run(*args):
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    return subprocess.run(
        [sys.executable, "-m", "wbmp.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )


@pytest.mark.parametrize(
    "cmd, name",
    [
        ("check", "obstacle_box_size_two.yaml"),
        ("check", "syntax_error.yaml"),
        ("solve", "missing_depth_frame.yaml"),
        ("solve", "empty.yaml"),
    ],
)
def test_subprocess_exit_2(cmd, name):
    res = _run(cmd, str(BAD / name))
    assert res.returncode == 2, res.stderr
    assert res.stdout == ""
    _check_line(res.stderr, name, *EXPECTED[name])


def test_missing_problem_file(capsys):
    rc = main(["check", str(BAD / "no_such_file.yaml")])
    _, err = capsys.readouterr()
    assert rc == 2
    assert "no_such_file.yaml" in err and "not found" in err
    assert len(err.strip().splitlines()) == 1


def test_debug_shows_the_exception():
    res = _run("check", "--debug", str(BAD / "knots_small.yaml"))
    assert res.returncode != 0
    assert "Traceback" in res.stderr and "InputError" in res.stderr


def test_check_valid_problem(capsys):
    rc = main(["check", str(MINIMAL)])
    out, err = capsys.readouterr()
    assert rc == 0
    assert "robuter_ulm" in out and "8 × 6 × 2 m" in out and "[5, 3, 0.9]" in out
    assert main(["check", "--quiet", str(MINIMAL)]) == 0
    assert capsys.readouterr().out == ""


def test_solve_bad_input_json_and_output(tmp_path, capsys):
    """With --json / -o a bad problem still yields a schema-valid invalid_problem document."""
    from wbmp.solution import Solution

    out_file = tmp_path / "sol.json"
    rc = main(["solve", str(BAD / "knots_small.yaml"), "--json", "-o", str(out_file)])
    out, err = capsys.readouterr()
    assert rc == 2
    doc = json.loads(out)
    assert doc["status"] == "invalid_problem" and doc["success"] is False
    assert "options.knots" in doc["message"]
    assert Solution.load(out_file).status == "invalid_problem"
    assert len(err.strip().splitlines()) == 1


def test_solve_bad_flag_value(capsys):
    rc = main(["solve", str(MINIMAL), "--time-limit", "-1"])
    _, err = capsys.readouterr()
    assert rc == 2
    assert "--time-limit" in err and "positive" in err
