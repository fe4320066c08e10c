"""``judge``: the verdict on a solution or run document (docs/design.md §4.2).

What is judged depends on what the document claims:

* a **solution** (no ``replans``) whose status is ``solved`` claims a motion that
  reaches the goal: every check runs;
* a solution with any other status claims no motion: nothing is judged, the
  verdict is not ok with one ``status`` violation (``Verdict.safe`` stays True);
* a **run** (``replans`` present) was executed whatever its status: every check
  of the motion runs; the goal checks run when it says ``solved``, otherwise the
  verdict is not ok with a ``status`` violation, and ``Verdict.safe`` tells
  whether the motion itself was right (e.g. ``unreachable_goal`` for a door that
  closed, the robot stopped at rest without contact).
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.judge import kinematics as kin
from wbmp.judge.collision import clearance
from wbmp.judge.document import read_motion
from wbmp.judge.options import JudgeOptions
from wbmp.judge.scene import JudgeContext
from wbmp.judge.verdict import CHECKS, KINEMATIC_CHECKS, Verdict, Violation

FIGURES = (
    "motion_time_s",
    "base_path_length_m",
    "arm_path_length_rad",
    "min_clearance_m",
    "min_clearance_map_m",
    "min_clearance_truth_m",
    "min_self_distance_m",
    "tool_error_m",
    "orientation_error_rad",
    "base_goal_error_m",
    "lateral_slip_m",
    "max_lateral_speed_mps",
    "limit_ratio",
    "accel_ratio",
    "wheel_ratio",
    "continuity_error",
    "checked_poses",
    "cpu_s",
)


#: the default tolerances
DEFAULT_OPTIONS = JudgeOptions()


def judge(problem, doc, options: JudgeOptions = DEFAULT_OPTIONS, context=None, file=None):
    """The :class:`Verdict` on ``doc`` (a parsed solution or run JSON) for ``problem``.

    Parameters
    ----------
    problem : wbmp.problem.Problem
    doc : dict
        The document (docs/design.md §4 / §4.1); a run has ``replans``.
    options : JudgeOptions
    context : JudgeContext, optional
        Built for ``problem`` when None; pass one to judge several documents of the
        same problem without rebuilding its map.
    file : str, optional
        Named in the :class:`~wbmp.errors.InputError` of a malformed document.

    Returns
    -------
    Verdict
    """
    cpu = time.process_time()
    m = read_motion(doc, file)
    fig = dict.fromkeys(FIGURES)
    if not m.is_run and m.status != "solved":
        v = Violation(
            "status",
            None,
            "status",
            0.0,
            0.0,
            f"status: the solution says {m.status}; it claims no motion to judge",
        )
        return _verdict(m, [v], fig, ["status"], cpu)
    if len(m.t) == 0:
        v = Violation(
            "times",
            None,
            "trajectory",
            0.0,
            0.0,
            f"times: the {'run' if m.is_run else 'solution'} has no trajectory",
        )
        return _verdict(m, [v], fig, ["status", "times"], cpu)
    ctx = context or JudgeContext(problem, map_cells=options.map_cells)
    robot = ctx.robot
    bad, ran = [], list(KINEMATIC_CHECKS)
    _motion_figures(m, fig)
    bad += kin.check_times(m)
    bad += kin.check_start(problem, robot, m, options)
    bad += kin.check_rest(m, options)
    bad += kin.check_joint_positions(robot, m, options)
    if len(m.t) > 1 and np.all(np.diff(m.t) > 0):  # rates need increasing sample times
        bad += kin.check_rates(problem, robot, m, options, fig)
        bad += kin.check_continuity(m, options, fig)
        bad += kin.check_slip(m, options, fig)
    if m.status == "solved":
        goal_bad, goal_ran = kin.check_goal(problem, robot, m, options, fig)
        bad, ran = bad + goal_bad, ran + goal_ran
    else:
        bad.append(
            Violation(
                "status",
                float(m.t[-1]),
                "status",
                0.0,
                0.0,
                f"status: the run ends {m.status} at t = {m.t[-1]:.2f} s; the goal is not reached",
            )
        )
    col_bad, col_ran = _collisions(ctx, m, options, fig)
    bad, ran = bad + col_bad, ran + col_ran
    return _verdict(m, bad, fig, ran, cpu)


def _verdict(m, bad, fig, ran, cpu) -> Verdict:
    order = {c: i for i, c in enumerate(CHECKS)}
    bad = sorted(bad, key=lambda v: (order[v.check], v.t if v.t is not None else -1.0))
    fig["cpu_s"] = time.process_time() - cpu
    ran = tuple(c for c in CHECKS if c in ran)
    return Verdict(not bad, tuple(bad), fig, ran, m.status, m.is_run)


def _motion_figures(m, fig) -> None:
    dq = np.diff(m.q, axis=0)
    fig["motion_time_s"] = float(m.t[-1] - m.t[0])
    fig["base_path_length_m"] = float(np.hypot(dq[:, 0], dq[:, 1]).sum())
    fig["arm_path_length_rad"] = float(np.linalg.norm(dq[:, 3:], axis=1).sum())


def _collisions(ctx: JudgeContext, m, opt, fig):
    """(violations, checks run) of the map, the true primitives and self-collision."""
    geom = ctx.geometry
    t, Q = geom.densify(m.t, m.q, opt.max_travel)
    R, p, selfd = geom.placements(Q, self_distance=True)
    fig["checked_poses"] = len(Q)
    bad, ran = [], ["self_collision"]
    sets = []
    if ctx.map is not None:
        ran.append("collision_map")
        sets.append(("collision_map", ctx.map, np.ones(len(t), bool), "min_clearance_map_m"))
    if ctx.truth:
        ran.append("collision_truth")
    for ob, spans in ctx.truth:
        present = np.zeros(len(t), bool)
        for a, b in spans:
            present |= (t >= a) & (t < b)
        sets.append(("collision_truth", ob, present, "min_clearance_truth_m"))
    for check, ob, present, key in sets:
        idx = np.flatnonzero(present)
        if not len(idx):
            continue
        tol = opt.contact - ob.error
        for g, name in enumerate(geom.names):
            d = clearance(geom, g, ob, R[idx, g], p[idx, g], tol, opt.far)
            k = int(np.argmin(d))
            fig[key] = min(fig[key] if fig[key] is not None else opt.far, float(d[k]))
            if d[k] < -tol:
                bad.append(_contact(check, ob, name, t[idx], d, k, p[idx[k], g], opt))
    vals = [fig[k] for k in ("min_clearance_map_m", "min_clearance_truth_m") if fig[k] is not None]
    fig["min_clearance_m"] = min(vals) if vals else None
    if geom.has_pairs:
        k = int(np.argmin(selfd))
        fig["min_self_distance_m"] = float(selfd[k])
        if selfd[k] < -opt.contact:
            pair = _self_pair(ctx.robot, Q[k])
            inside = selfd < -opt.contact
            bad.append(
                Violation(
                    "self_collision",
                    float(t[k]),
                    pair,
                    float(-selfd[k]),
                    opt.contact,
                    f"self_collision: t = {t[k]:.2f} s, {pair} "
                    f"{-selfd[k] * 1000:.1f} mm into each other "
                    f"({_span(t[inside])})",
                )
            )
    return bad, ran


def _span(ts) -> str:
    return f"in contact from t = {ts.min():.2f} s to {ts.max():.2f} s"


def _contact(check, ob, name, t, d, k, where, opt) -> Violation:
    depth = float(-d[k])
    inside = d < -(opt.contact - ob.error)
    what = ob.name
    if check == "collision_map":
        c = ob.cell_near(where)
        what = f"the map (cell at {c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f} m)"
    part = f"{name} / {ob.name}"
    msg = (
        f"{check}: t = {t[k]:.2f} s, {name} {depth * 1000:.1f} mm into {what} ({_span(t[inside])})"
    )
    return Violation(check, float(t[k]), part, depth, opt.contact, msg)


def _self_pair(robot, q) -> str:
    """Names of the closest self-collision pair at q (9,)."""
    # lazy: pinocchio is heavy; loaded on first use
    import pinocchio as pin

    gm = robot.collision_model
    gd = pin.GeometryData(gm)
    pin.computeDistances(robot.model, robot.model.createData(), gm, gd, np.asarray(q, float))
    k = int(np.argmin([r.min_distance for r in gd.distanceResults]))
    cp = gm.collisionPairs[k]
    return f"{gm.geometryObjects[cp.first].name} / {gm.geometryObjects[cp.second].name}"


def json_safe(x):
    """``x`` with non-finite floats as None and NumPy scalars as Python numbers."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if np.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    return x
