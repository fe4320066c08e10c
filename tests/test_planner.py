"""Acceptance tests of the planner (issue 4): physical facts checked independently.

Every assertion recomputes its evidence here (pinocchio forward kinematics,
coal distances against the ground-truth primitives, finite differences of the
sampled trajectory); nothing is read from ``solution.metrics``.

Every bundled problem (``problems/*.yaml``, the perception ones included) is
planned at the user's settings, with the options its file gives (time limit
included), and must be solved and pass the bench's independent check
(:func:`wbmp.judge.judge`). The synthetic problems built here get
a larger ``time_limit`` (``TIME_LIMIT``): they test what the planner returns,
not how fast it is on a busy 2-core machine (``wbmp bench`` measures speed).
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest

from wbmp.paths import problems_dir
from wbmp.planning import Planner
from wbmp.problem import Problem, load_problem
from wbmp.robot import load_robot

FAST_PROBLEMS = ("open_room", "office_cluttered", "narrow_door", "shelf_reach")
BUNDLED = tuple(sorted(p.stem for p in problems_dir().glob("*.yaml")))
TIME_LIMIT = 60.0  # s, synthetic problems only; generous so CPU contention cannot time them out
MAX_TRAVEL = 0.02  # m a collision sphere may move between two checked configurations
SPEED_TOL = 1.02  # 2 % on the limits, finite differences


# ----------------------------------------------------------------------------
# independent physics helpers
# ----------------------------------------------------------------------------
def quat_wxyz_matrix(q) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion [w, x, y, z] (own formula)."""
    w, x, y, z = np.asarray(q, float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def geodesic_angle(Ra, Rb) -> float:
    """Angle (rad) of the rotation taking ``Ra`` to ``Rb``."""
    c = (np.trace(Ra.T @ Rb) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def primitive_geometry(prim):
    """(coal geometry, coal.Transform3s) of a wbmp ground-truth primitive."""
    kind = type(prim).__name__
    if kind == "Box":
        geom = coal.Box(*np.asarray(prim.size, float))
    elif kind == "Cylinder":
        geom = coal.Cylinder(float(prim.radius), float(prim.height))
    elif kind == "Sphere":
        geom = coal.Sphere(float(prim.radius))
    else:  # pragma: no cover - a new primitive type must be added here
        raise AssertionError(f"unknown primitive {kind}")
    T = np.asarray(prim.T, float)
    return geom, coal.Transform3s(T[:3, :3].copy(), T[:3, 3].copy())


class TruthChecker:
    """Distances (coal) between the robot's URDF collision geometry and true primitives."""

    def __init__(self, robot, primitives):
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.gmodel = robot.collision_model
        self.gdata = pin.GeometryData(self.gmodel)
        self.robot_geoms = [g.geometry for g in self.gmodel.geometryObjects]
        self.prims = [primitive_geometry(p) for p in primitives]
        assert self.prims, "the world has no ground-truth primitives"
        self.req = coal.DistanceRequest()
        self.res = coal.DistanceResult()
        self.creq = coal.CollisionRequest()
        self.cres = coal.CollisionResult()

    def placements(self, q):
        pin.framesForwardKinematics(self.model, self.data, np.asarray(q, float))
        pin.updateGeometryPlacements(self.model, self.data, self.gmodel, self.gdata)
        return [coal.Transform3s(M.rotation.copy(), M.translation.copy()) for M in self.gdata.oMg]

    def min_distance(self, q) -> tuple[float, str]:
        """Smallest robot-primitive distance (m) at ``q`` and which pair gives it."""
        best, which = np.inf, ""
        for gi, (g, Tg) in enumerate(zip(self.robot_geoms, self.placements(q), strict=True)):
            for pi, (p, Tp) in enumerate(self.prims):
                self.res.clear()
                d = coal.distance(g, Tg, p, Tp, self.req, self.res)
                if d < 1e-3:  # touching or penetrating: make sure with a collision query
                    self.cres.clear()
                    if coal.collide(g, Tg, p, Tp, self.creq, self.cres):
                        d = min(d, -1e-9)
                if d < best:
                    best, which = d, f"{self.gmodel.geometryObjects[gi].name} vs primitive {pi}"
        return float(best), which


def densify(robot, Q, max_travel=MAX_TRAVEL) -> tuple[np.ndarray, float]:
    """Configurations covering ``Q`` (M, 9) so that no sphere moves > ``max_travel``.

    Returns the configurations (linear interpolation inserted where two samples are
    farther apart) and the largest sphere travel between consecutive returned rows.
    """
    C = np.array([robot.sphere_centres(q) for q in Q])  # (M, S, 3)
    step = np.linalg.norm(np.diff(C, axis=0), axis=2).max(axis=1)  # (M-1,)
    out = [Q[0]]
    worst = 0.0
    for k, s in enumerate(step):
        n = max(1, int(np.ceil(s / max_travel)))
        for j in range(1, n + 1):
            out.append(Q[k] + (Q[k + 1] - Q[k]) * j / n)
        worst = max(worst, s / n)
    return np.array(out), worst


def min_truth_clearance(robot, primitives, Q) -> tuple[float, int, str, float]:
    """(min distance, index, pair, worst travel) over densified configurations of ``Q``."""
    checker = TruthChecker(robot, primitives)
    dense, travel = densify(robot, Q)
    best, at, which = np.inf, -1, ""
    for k, q in enumerate(dense):
        d, w = checker.min_distance(q)
        if d < best:
            best, at, which = d, k, w
    return best, at, which, travel


def fd_rates(traj):
    """Finite-difference rates of a trajectory: (qdot (M-1, 9), theta_mid (M-1,), dt (M-1,))."""
    dt = np.diff(traj.t)
    qd = np.diff(traj.q, axis=0) / dt[:, None]
    th = 0.5 * (traj.q[1:, 2] + traj.q[:-1, 2])
    return qd, th, dt


# ----------------------------------------------------------------------------
# fixtures: one planner, one solve per problem
# ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def planner(robot):
    return Planner(robot)


@pytest.fixture(scope="module")
def solved(planner):
    cache: dict = {}

    def get(name):
        if name not in cache:
            problem = load_problem(problems_dir() / f"{name}.yaml")  # the file's own options
            cache[name] = (problem, planner.plan(problem))
        return cache[name]

    return get


def start_q(robot, problem):
    base = np.asarray(problem.start.base, float)
    if isinstance(problem.start.arm, str):
        return robot.home(base)
    return np.concatenate([base, np.asarray(problem.start.arm, float)])


# ----------------------------------------------------------------------------
# bundled problems
# ----------------------------------------------------------------------------
def test_the_bundled_set_includes_the_perception_problems():
    assert {"sim_kinect_room", "kinect_room_table", "house_counter"} <= set(BUNDLED)
    assert set(FAST_PROBLEMS) <= set(BUNDLED)


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_problem_solves_at_its_own_settings(solved, robot, name):
    import json

    from wbmp.judge import judge

    problem, sol = solved(name)
    assert problem.options.time_limit <= 10.0  # the user's setting, not a raised one
    assert sol.status == "solved", f"{name}: {sol.status} ({sol.message})"
    chk = judge(problem, json.loads(sol.to_json()))
    assert chk.ok, f"{name}: {chk.lines()}"
    assert not [w for w in sol.warnings if not w.startswith("unseen space")]


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_bundled_problem_is_solved(solved, name):
    _, sol = solved(name)
    assert sol.status == "solved", f"{name}: {sol.status} ({sol.message})"
    assert sol.success
    assert len(sol.trajectory.t) >= 2
    assert sol.world is not None and sol.world.primitives


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_tool_reaches_target(solved, robot, name):
    problem, sol = solved(name)
    assert sol.success, sol.message
    ee = problem.goal.end_effector
    T = robot.tool_pose(sol.trajectory.q[-1])
    err = np.linalg.norm(T[:3, 3] - np.asarray(ee.position))
    assert err <= 1e-3, f"{name}: tool ends {err * 1000:.2f} mm from the target"
    if ee.orientation is not None:
        ang = geodesic_angle(quat_wxyz_matrix(ee.orientation), T[:3, :3])
        assert ang <= ee.orientation_tolerance + 1e-6, (
            f"{name}: tool orientation off by {ang:.4f} rad > {ee.orientation_tolerance}"
        )


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_trajectory_starts_at_start(solved, robot, name):
    problem, sol = solved(name)
    assert sol.success, sol.message
    assert sol.trajectory.t[0] == 0.0
    np.testing.assert_array_equal(sol.trajectory.q[0], start_q(robot, problem))
    assert np.all(np.diff(sol.trajectory.t) > 0)


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_joint_limits_hold(solved, robot, name):
    _, sol = solved(name)
    assert sol.success, sol.message
    Q = sol.trajectory.q
    below = robot.lower - 1e-9 - Q
    above = Q - robot.upper - 1e-9
    worst = max(below.max(), above.max())
    assert worst <= 0, f"{name}: joint limit exceeded by {worst:.3g} rad"


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_lateral_slip_small(solved, name):
    _, sol = solved(name)
    assert sol.success, sol.message
    qd, th, dt = fd_rates(sol.trajectory)
    lateral = np.abs(-np.sin(th) * qd[:, 0] + np.cos(th) * qd[:, 1])
    slip = float(np.sum(lateral * dt))
    assert slip <= 0.01, f"{name}: base slips {slip * 100:.2f} cm sideways"


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_clearance_against_true_primitives(solved, robot, name):
    _, sol = solved(name)
    assert sol.success, sol.message
    d, at, which, travel = min_truth_clearance(robot, sol.world.primitives, sol.trajectory.q)
    assert travel <= MAX_TRAVEL + 1e-12
    assert d >= 0.0, f"{name}: penetration {d:.4f} m at checked configuration {at} ({which})"


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_wheel_commands_match_velocities(solved, robot, name):
    _, sol = solved(name)
    assert sol.success, sol.message
    tr = sol.trajectory
    th = tr.q[:, 2]
    v = np.cos(th) * tr.qd[:, 0] + np.sin(th) * tr.qd[:, 1]
    w = tr.qd[:, 2]
    l, r = robot.half_track, robot.wheel_radius
    cmd = tr.base_cmd
    np.testing.assert_allclose(cmd.v, v, atol=1e-6, rtol=0)
    np.testing.assert_allclose(cmd.omega, w, atol=1e-6, rtol=0)
    np.testing.assert_allclose(cmd.wheel_left, (v - l * w) / r, atol=1e-6, rtol=0)
    np.testing.assert_allclose(cmd.wheel_right, (v + l * w) / r, atol=1e-6, rtol=0)


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_speed_limits_hold(solved, robot, name):
    _, sol = solved(name)
    assert sol.success, sol.message
    lim = robot.limits
    qd, th, _ = fd_rates(sol.trajectory)
    v = np.cos(th) * qd[:, 0] + np.sin(th) * qd[:, 1]
    w = qd[:, 2]
    rim = np.maximum(np.abs(v - robot.half_track * w), np.abs(v + robot.half_track * w))
    assert np.abs(v).max() <= lim.base_speed * SPEED_TOL, f"v {np.abs(v).max():.4f} m/s"
    assert np.abs(w).max() <= lim.base_yaw_rate * SPEED_TOL, f"omega {np.abs(w).max():.4f}"
    assert rim.max() <= lim.wheel_rim_speed * SPEED_TOL, f"rim {rim.max():.4f} m/s"
    arm = np.abs(qd[:, 3:]).max(axis=0)
    assert np.all(arm <= np.asarray(lim.arm_speed) * SPEED_TOL), f"arm {arm.round(4)} rad/s"


@pytest.mark.parametrize("name", FAST_PROBLEMS)
def test_velocities_consistent_with_positions(solved, name):
    """Reported qd is d(q)/dt (central differences); the motion starts and ends at rest."""
    _, sol = solved(name)
    assert sol.success, sol.message
    tr = sol.trajectory
    central = np.gradient(tr.q, tr.t, axis=0)[1:-1]
    worst = np.abs(central - tr.qd[1:-1]).max()
    assert worst <= 0.05, f"{name}: qd differs from d(q)/dt by {worst:.4f}"
    assert np.abs(tr.qd[0]).max() <= 1e-9 and np.abs(tr.qd[-1]).max() <= 1e-9


# ----------------------------------------------------------------------------
# a problem whose straight line collides
# ----------------------------------------------------------------------------
def walled_room_problem() -> Problem:
    """8 x 6 m room split at x = 4 by a wall with a 1.2 m door near the top (y 4.2..5.4)."""
    wall = [0.1, 0.0, 2.0]

    def box(size, x, y, z):
        return {"type": "box", "size": size, "pose": [x, y, z, 1, 0, 0, 0]}

    obstacles = [
        box([8.0, 0.1, 2.0], 4.0, 0.05, 1.0),
        box([8.0, 0.1, 2.0], 4.0, 5.95, 1.0),
        box([0.1, 6.0, 2.0], 0.05, 3.0, 1.0),
        box([0.1, 6.0, 2.0], 7.95, 3.0, 1.0),
        # dividing wall x = 4: y in [0, 4.2] and [5.4, 6]
        box([wall[0], 4.2, 2.0], 4.0, 2.1, 1.0),
        box([wall[0], 0.6, 2.0], 4.0, 5.7, 1.0),
        # table in the right room, near edge at x = 6.0
        box([0.8, 1.0, 0.75], 6.4, 1.5, 0.375),
    ]
    return Problem.from_dict(
        {
            "name": "walled_room",
            "start": {"base": [1.5, 1.5, 0.0], "arm": "home"},
            "goal": {"end_effector": {"position": [6.15, 1.5, 0.9]}},
            "world": {
                "bounds": [[0, 0, 0], [8, 6, 2]],
                "resolution": 0.05,
                "obstacles": obstacles,
                "sensing": {"mode": "exact"},
                "unknown": "free",
            },
            "options": {"seed": 0, "time_limit": TIME_LIMIT},
        }
    )


def test_straight_line_collides_but_motion_does_not(planner, robot):
    problem = walled_room_problem()
    sol = planner.plan(problem)
    assert sol.status == "solved", f"{sol.status} ({sol.message})"
    q0, q1 = sol.trajectory.q[0], sol.trajectory.q[-1]
    T = robot.tool_pose(q1)
    assert np.linalg.norm(T[:3, 3] - problem.goal.end_effector.position) <= 1e-3
    line = q0 + np.linspace(0.0, 1.0, 101)[:, None] * (q1 - q0)
    d_line, *_ = min_truth_clearance(robot, sol.world.primitives, line)
    assert d_line < 0.0, "the straight line was meant to hit the dividing wall"
    d, at, which, _ = min_truth_clearance(robot, sol.world.primitives, sol.trajectory.q)
    assert d >= 0.0, f"planned motion penetrates {d:.4f} m at {at} ({which})"


def test_straight_line_collides_office(solved, robot):
    _, sol = solved("office_cluttered")
    assert sol.success, sol.message
    q0, q1 = sol.trajectory.q[0], sol.trajectory.q[-1]
    line = q0 + np.linspace(0.0, 1.0, 101)[:, None] * (q1 - q0)
    d_line, *_ = min_truth_clearance(robot, sol.world.primitives, line)
    assert d_line < 0.0, "the office straight line was meant to hit the pillar / furniture"


# ----------------------------------------------------------------------------
# determinism, base-only goal
# ----------------------------------------------------------------------------
def test_deterministic(solved, planner, robot):
    problem, first = solved("shelf_reach")
    assert first.success, first.message
    again = Planner(robot).plan(problem)  # fresh planner
    assert again.status == first.status
    assert np.array_equal(again.trajectory.q, first.trajectory.q)
    assert np.array_equal(again.trajectory.t, first.trajectory.t)
    third = planner.plan(problem)  # the shared planner, after every other problem of the module
    assert np.array_equal(third.trajectory.q, first.trajectory.q)


BASE_GOALS = [
    pytest.param((6.0, 1.5, 3.0), id="drive_and_turn"),
    # these three ended "infeasible" (TOPP-RA uncontrollable) before be38342
    pytest.param((3.5, 4.0, 1.2), id="diagonal"),
    pytest.param((4.0, 2.0, 0.0), id="offset_straight"),
    pytest.param((3.5, 4.0, None), id="free_heading"),
]


@pytest.mark.parametrize("goal_base", BASE_GOALS)
def test_base_only_goal(planner, robot, goal_base):
    problem = load_problem(problems_dir() / "open_room.yaml").with_options(time_limit=TIME_LIMIT)
    problem = problem.with_goal(end_effector=None, base=goal_base)
    sol = planner.plan(problem)
    assert sol.status == "solved", f"{sol.status} ({sol.message})"
    x, y, th = sol.trajectory.q[-1, :3]
    assert np.hypot(x - goal_base[0], y - goal_base[1]) <= 0.01
    if goal_base[2] is not None:
        dth = np.arctan2(np.sin(th - goal_base[2]), np.cos(th - goal_base[2]))
        assert abs(dth) <= 0.02, f"heading off by {dth:.4f} rad"
    np.testing.assert_array_equal(sol.trajectory.q[0], start_q(robot, problem))
    d, at, which, _ = min_truth_clearance(robot, sol.world.primitives, sol.trajectory.q)
    assert d >= 0.0, f"penetration {d:.4f} m at {at} ({which})"
    qd, thm, dt = fd_rates(sol.trajectory)
    slip = float(np.sum(np.abs(-np.sin(thm) * qd[:, 0] + np.cos(thm) * qd[:, 1]) * dt))
    assert slip <= 0.01, f"base slips {slip * 100:.2f} cm sideways"
    v = np.cos(thm) * qd[:, 0] + np.sin(thm) * qd[:, 1]
    assert np.abs(v).max() <= robot.limits.base_speed * SPEED_TOL
