"""Goal configurations (planning/goal): physical facts checked independently.

The IK's kinematics are compared with pinocchio's own frame placements and with
finite differences; its step QP with the KKT conditions; the goal candidates of
bundled problems with pinocchio forward kinematics (tool at the target), a
brute-force distance to every occupied voxel (clearance), the joint limits and
coal (no self-collision).
"""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.paths import problems_dir
from wbmp.planning.attempts import GOAL_POS_TOL, goal_candidates
from wbmp.planning.goal.ik import GoalOptions
from wbmp.planning.goal.qp import solve_step
from wbmp.planning.goal.reach import reach_kinematics
from wbmp.planning.pipeline import goal_spec, start_configuration
from wbmp.planning.planner import Planner
from wbmp.problem import load_problem
from wbmp.robot import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def _rotation_angle(Ra, Rb) -> float:
    c = (np.trace(Ra.T @ Rb) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def test_reach_state_matches_pinocchio_and_finite_differences(robot):
    rk = reach_kinematics(robot)
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = robot.random_configuration(rng)
        st = rk.state(q)
        assert np.allclose(st.tool, robot.tool_pose(q), atol=1e-12)
        assert np.allclose(st.centres, robot.sphere_centres(q)[rk.arm_idx], atol=1e-12)
        h = 1e-6
        for j in range(robot.nq):
            dq = np.zeros(robot.nq)
            dq[j] = h
            fd = (robot.sphere_centres(q + dq) - robot.sphere_centres(q - dq))[rk.arm_idx] / 2 / h
            assert np.allclose(st.centres_jac[:, :, j], fd, atol=1e-6)
            fd_t = (robot.tool_pose(q + dq)[:3, 3] - robot.tool_pose(q - dq)[:3, 3]) / 2 / h
            assert np.allclose(st.tool_jac[:3, j], fd_t, atol=1e-6)
            ds = (rk.state(q + dq).self_dist - rk.state(q - dq).self_dist) / 2 / h
            assert np.allclose(st.self_jac[:, j], ds, atol=1e-5)


def _kkt_ok(H, f, lb, ub, A, l, x, tol=1e-6) -> bool:
    """x optimal for min ½xᵀHx + fᵀx, lb ≤ x ≤ ub, Ax ≥ l: feasible, and no feasible
    direction among the ±unit and random ones decreases the cost (brute force)."""
    if np.any(x < lb - tol) or np.any(x > ub + tol) or np.any(A @ x < l - tol):
        return False
    cost = 0.5 * x @ H @ x + f @ x
    rng = np.random.default_rng(0)
    dirs = np.vstack([np.eye(len(x)), -np.eye(len(x)), rng.normal(size=(400, len(x)))])
    for d in dirs:
        for t in (1e-3, 1e-2):
            y = x + t * d
            if np.all(y >= lb - tol) and np.all(y <= ub + tol) and np.all(A @ y >= l - tol):
                if 0.5 * y @ H @ y + f @ y < cost - 1e-9:
                    return False
    return True


def test_step_qp_is_optimal_and_soft_only_when_infeasible():
    rng = np.random.default_rng(1)
    n, m = 9, 32
    M = rng.normal(size=(n, n))
    H = M @ M.T + 1e-2 * np.eye(n)
    f = rng.normal(size=n)
    lb, ub = -0.3 * np.ones(n), 0.3 * np.ones(n)
    A = rng.normal(size=(m, n))
    l = rng.uniform(-1.0, 0.2, size=m)
    x, hard = solve_step(H, f, lb, ub, A, l, penalty=5.0)
    assert hard
    assert _kkt_ok(H, f, lb, ub, A, l, x)
    # two contradicting rows: no step satisfies both; the soft form still gives one in bounds
    A2 = np.vstack([A[:30], np.eye(n)[:1], -np.eye(n)[:1]])
    l2 = np.r_[np.full(30, -10.0), 0.2, 0.2]  # x0 >= 0.2 and -x0 >= 0.2
    x2, hard2 = solve_step(H, f, lb, ub, A2, l2, penalty=5.0)
    assert not hard2
    assert x2 is not None and np.all(x2 >= lb - 1e-9) and np.all(x2 <= ub + 1e-9)
    # the ℓ1 penalty splits the violation between the two rows: x0 between them
    assert -0.2 - 1e-6 <= x2[0] <= 0.2 + 1e-6


def _occupied_centres(world) -> np.ndarray:
    from wbmp.perception.world_map import sdf_mask

    g = world.grid
    idx = np.argwhere(sdf_mask(g, world.unknown_as))
    return g.origin + (idx + 0.5) * g.resolution


def _brute_force_clearance(points, radii, occupied, resolution) -> np.ndarray:
    """Distance (m) from each sphere (surface) to the nearest occupied voxel (its face,
    approximated by centre distance − half a voxel), by brute force over all voxels."""
    out = np.empty(len(points))
    for i, (p, r) in enumerate(zip(points, radii, strict=True)):
        out[i] = np.sqrt(((occupied - p) ** 2).sum(1)).min() - 0.5 * resolution - r
    return out


@pytest.mark.parametrize("name", ["shelf_reach", "open_room"])
def test_goal_candidates_reach_clear_and_respect_limits(robot, name):
    problem = load_problem(problems_dir() / f"{name}.yaml")
    planner = Planner()
    index, _ = planner.worlds.get(problem, robot)
    world = index.world
    ctx, _ = index.context(robot, problem.options.clearance)
    goal = goal_spec(problem)
    cands = list(goal_candidates(ctx, start_configuration(problem, robot), goal, GoalOptions()))
    assert cands, "no goal candidate"
    occupied = _occupied_centres(world)
    rk = reach_kinematics(robot)
    for c in cands:
        T = robot.tool_pose(c.q)  # pinocchio, independent of the IK's own evaluation
        assert np.linalg.norm(T[:3, 3] - goal.position) <= GOAL_POS_TOL
        if goal.rotation is not None:
            assert _rotation_angle(T[:3, :3], goal.rotation) <= goal.orientation_tolerance
        assert np.all(c.q[3:] >= robot.lower[3:]) and np.all(c.q[3:] <= robot.upper[3:])
        assert not robot.self_collision(c.q)
        centres = robot.sphere_centres(c.q)[rk.arm_idx]
        d = _brute_force_clearance(centres, rk.radii, occupied, world.grid.resolution)
        # the IK keeps the requested clearance in the trilinear SDF (2 mm tolerance);
        # the exact voxel distance may differ from it by the interpolation error
        assert d.min() >= problem.options.clearance - 0.01, d.min()


def test_goal_search_is_deterministic(robot):
    problem = load_problem(problems_dir() / "shelf_reach.yaml")
    index, _ = Planner().worlds.get(problem, robot)
    ctx, _ = index.context(robot, problem.options.clearance)
    q0, goal = start_configuration(problem, robot), goal_spec(problem)
    a = next(goal_candidates(ctx, q0, goal, GoalOptions())).q
    b = next(goal_candidates(ctx, q0, goal, GoalOptions())).q
    assert np.array_equal(a, b)


def test_shelf_target_is_reached_from_the_first_base_pose_tried(robot, monkeypatch):
    """A target 0.13 m deep in a shelf compartment (bench_s1_022): the tool enters the
    compartment through the pre-reach point instead of stalling on the board above, so
    the first base pose tried gives the goal; checked by pinocchio FK and the
    brute-force voxel distance."""
    from wbmp.planning.goal import ik

    problem = load_problem(problems_dir() / "bench" / "bench_s1_022.yaml")
    index, _ = Planner().worlds.get(problem, robot)
    world = index.world
    ctx, _ = index.context(robot, problem.options.clearance)
    goal = goal_spec(problem)
    assert (
        ik.pre_reach_point(ctx, start_configuration(problem, robot)[:3], goal.position) is not None
    )
    assert ik.pre_reach_point(ctx, [0.0, 0.0, 0.0], [3.0, 3.0, 1.0]) is None  # open space
    calls = []
    solve = ik._IkSolver.solve

    def counted(self, *a, **k):
        calls.append(1)
        return solve(self, *a, **k)

    monkeypatch.setattr(ik._IkSolver, "solve", counted)
    c = next(goal_candidates(ctx, start_configuration(problem, robot), goal, GoalOptions()))
    assert len(calls) == 1
    T = robot.tool_pose(c.q)
    assert np.linalg.norm(T[:3, 3] - goal.position) <= GOAL_POS_TOL
    rk = reach_kinematics(robot)
    centres = robot.sphere_centres(c.q)[rk.arm_idx]
    d = _brute_force_clearance(centres, rk.radii, _occupied_centres(world), world.grid.resolution)
    assert d.min() >= problem.options.clearance - 0.01
