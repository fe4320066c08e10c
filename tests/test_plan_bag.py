"""``--bag PATH`` (docs/design.md §4.3): the plan read back from the ROS 2 bag is the solution.

The bundled bag problem (problems/kinect_room_bag.yaml: the kinect_room frames as a ROS 1
bag written by another tool) is planned through the CLI; the bag is read with
``rosbags.highlevel.AnyReader`` only (no wbmp code) and compared with the solution JSON,
sample by sample, topic by topic.
"""

from __future__ import annotations

import json
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
import yaml
from rosbags.highlevel import AnyReader

from wbmp.cli import main
from wbmp.plan_bag import write_plan_bag
from wbmp.solution import Solution

ROOT = Path(__file__).resolve().parents[1]
BAG_PROBLEM = ROOT / "problems" / "kinect_room_bag.yaml"
ROS2_SHARED = ROOT / "tests" / "data" / "rosbags" / "kinect_room_32fc1_ros2"
NINE = ["base_x", "base_y", "base_theta", *(f"ulm_q{i}" for i in range(1, 7))]
TYPES = {  # docs/design.md §4.3
    "/wbmp/arm_trajectory": "trajectory_msgs/msg/JointTrajectory",
    "/cmd_vel": "geometry_msgs/msg/Twist",
    "/wbmp/wheel_speeds": "sensor_msgs/msg/JointState",
    "/wbmp/planned_joint_states": "sensor_msgs/msg/JointState",
    "/wbmp/base_path": "nav_msgs/msg/Path",
}


def read_bag(path):
    """``({topic: type}, {topic: [(record ns, message)]})`` of a bag folder."""
    with AnyReader([Path(path)]) as r:
        types = {c.topic: c.msgtype for c in r.connections}
        msgs = defaultdict(list)
        for c, t, raw in r.messages():
            msgs[c.topic].append((t, r.deserialize(raw, c.msgtype)))
    return types, msgs


def ns(stamp):
    return stamp.sec * 10**9 + stamp.nanosec


def assert_bag_is_the_motion(path, traj, stamp_s=0.0, frame="map"):
    types, msgs = read_bag(path)
    assert types == TYPES
    t0 = round(stamp_s * 1e9)
    want = [t0 + round(t * 1e9) for t in traj.t]
    m = len(traj.t)
    assert m > 10
    # one JointTrajectory: the arm joints, a point per sample
    [(t, jt)] = msgs["/wbmp/arm_trajectory"]
    assert t == t0 and ns(jt.header.stamp) == t0 and list(jt.joint_names) == NINE[3:]
    assert len(jt.points) == m
    got = np.array([[ns(p.time_from_start) * 1e-9] for p in jt.points])[:, 0]
    assert np.abs(got - traj.t).max() <= 0.5e-9
    for key, arr in (("positions", traj.q), ("velocities", traj.qd), ("accelerations", traj.qdd)):
        np.testing.assert_array_equal(np.array([getattr(p, key) for p in jt.points]), arr[:, 3:])
    # per sample: twist, wheel speeds, the nine joint states, all stamped t0 + t
    cmd = traj.base_cmd
    twists = msgs["/cmd_vel"]
    assert [t for t, _ in twists] == want
    np.testing.assert_array_equal([w.linear.x for _, w in twists], cmd.v)
    np.testing.assert_array_equal([w.angular.z for _, w in twists], cmd.omega)
    assert all(w.linear.y == w.linear.z == w.angular.x == w.angular.y == 0.0 for _, w in twists)
    wheels = msgs["/wbmp/wheel_speeds"]
    assert [t for t, _ in wheels] == want == [ns(w.header.stamp) for _, w in wheels]
    assert all(list(w.name) == ["wheel_left", "wheel_right"] for _, w in wheels)
    np.testing.assert_array_equal(
        [w.velocity for _, w in wheels], np.column_stack([cmd.wheel_left, cmd.wheel_right])
    )
    states = msgs["/wbmp/planned_joint_states"]
    assert [ns(s.header.stamp) for _, s in states] == want
    assert all(list(s.name) == NINE for _, s in states)
    np.testing.assert_array_equal([s.position for _, s in states], traj.q)
    np.testing.assert_array_equal([s.velocity for _, s in states], traj.qd)
    # one Path: the base poses in the map frame, yaw as a quaternion about z
    [(t, path_msg)] = msgs["/wbmp/base_path"]
    assert t == t0 and path_msg.header.frame_id == frame and len(path_msg.poses) == m
    xy = np.array(
        [[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in path_msg.poses]
    )
    np.testing.assert_array_equal(xy[:, :2], traj.q[:, :2])
    assert np.all(xy[:, 2] == 0.0)
    o = np.array([[p.pose.orientation.w, p.pose.orientation.z] for p in path_msg.poses])
    yaw = 2.0 * np.arctan2(o[:, 1], o[:, 0])
    assert np.abs(np.angle(np.exp(1j * (yaw - traj.q[:, 2])))).max() < 1e-12
    assert [ns(p.header.stamp) for p in path_msg.poses] == want
    assert all(p.header.frame_id == frame for p in path_msg.poses)


def solve(tmp_path, problem, *extra):
    out = tmp_path / "solution.json"
    rc = main(["solve", "--quiet", str(problem), "-o", str(out), *extra])
    return rc, Solution.from_json(out.read_text())


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("plan")
    rc, sol = solve(tmp, BAG_PROBLEM, "--bag", str(tmp / "plan") + "/")
    return rc, sol, tmp / "plan"


def test_wbmp_solve_bag_writes_the_solution_as_a_ros2_bag(planned):
    rc, sol, bag = planned
    assert rc == 0 and sol.success
    assert (bag / "metadata.yaml").is_file() and (bag / "plan.db3").is_file()
    assert_bag_is_the_motion(bag, sol.trajectory)


def test_mcap_storage_a_start_stamp_and_another_frame(planned, tmp_path):
    _, sol, _ = planned
    path = write_plan_bag(sol.trajectory, tmp_path / "p", 1_734_567_890.25, "odom", "mcap")
    assert (path / "p.mcap").is_file()
    assert_bag_is_the_motion(path, sol.trajectory, 1_734_567_890.25, "odom")
    # written again over the earlier bag: replaced, not refused
    write_plan_bag(sol.trajectory, path, 3.0, "map", "sqlite3")
    assert sorted(p.name for p in path.iterdir()) == ["metadata.yaml", "p.db3"]
    assert_bag_is_the_motion(path, sol.trajectory, 3.0)


def test_the_two_shared_bags_plan_the_same_way(planned, tmp_path):
    """The ROS 2 (sqlite3) copy of the recording gives the plan of the ROS 1 bag."""
    _, sol1, _ = planned
    d = yaml.safe_load(BAG_PROBLEM.read_text())
    d["world"]["rosbag"]["path"] = str(ROS2_SHARED)
    problem = tmp_path / "ros2.yaml"
    problem.write_text(yaml.safe_dump(d))
    rc, sol2 = solve(tmp_path, problem)
    assert rc == 0 and sol2.status == sol1.status == "solved"
    np.testing.assert_allclose(sol2.trajectory.t, sol1.trajectory.t, atol=1e-9)
    np.testing.assert_allclose(sol2.trajectory.q, sol1.trajectory.q, atol=1e-6)


def test_wbmp_run_bag_writes_the_commanded_motion(tmp_path, capsys):
    out, bag = tmp_path / "run.json", tmp_path / "run_plan"
    rc = main(["run", "--quiet", str(BAG_PROBLEM), "-o", str(out), "--bag", str(bag)])
    assert rc == 0
    doc = json.loads(out.read_text())
    traj = Solution.from_dict(doc, validate=False)  # run.json: a solution's fields and more
    assert_bag_is_the_motion(bag, traj.trajectory)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--bag", "{tmp}/taken"], "holding other files than a ROS 2 bag"),
        (["--bag", "{tmp}/no/such/folder/plan"], "does not exist"),
        (["--bag", "{tmp}/p", "--bag-stamp", "-1"], "--bag-stamp"),
    ],
    ids=["folder_in_use", "no_parent", "negative_stamp"],
)
def test_a_bag_path_that_cannot_be_written_fails_before_planning(argv, words, tmp_path, capsys):
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "notes.txt").write_text("keep me")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    rc = main(["solve", "--quiet", str(BAG_PROBLEM), *argv])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and words in err[0], err
    assert (tmp_path / "taken" / "notes.txt").read_text() == "keep me"


def test_the_python_of_docs_rosbag_reads_the_plan(planned, monkeypatch, capsys):
    import re

    _, sol, bag = planned
    code = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "rosbag.md").read_text(), re.S)
    monkeypatch.chdir(bag.parent)  # the snippet reads ./plan
    exec(compile(code[0], "docs/rosbag.md", "exec"), {})
    out = capsys.readouterr().out
    assert f"{len(sol.trajectory.t)} samples over {sol.trajectory.duration:.2f} s" in out
