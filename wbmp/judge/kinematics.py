"""The judge's checks of a sampled motion that need no obstacles.

Each function takes the problem, the robot, the :class:`~wbmp.judge.document.Motion`,
the :class:`~wbmp.judge.options.JudgeOptions` and a figures dict it fills, and
returns a list of :class:`~wbmp.judge.verdict.Violation`. Speeds and
accelerations are measured twice: from the document's own velocities
(accelerations), and from finite differences of its positions, so a trajectory
whose velocities do not match its positions cannot hide a jump.
"""

from __future__ import annotations

import numpy as np

from wbmp.judge.document import JOINTS
from wbmp.judge.verdict import Violation
from wbmp.transforms import quat_wxyz_to_matrix


def wrap(a):
    """Angles wrapped to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(a, float)))


def start_configuration(problem, robot) -> np.ndarray:
    """The problem's start q (9,)."""
    arm = problem.start.arm
    arm = np.asarray(robot.q_home_arm if isinstance(arm, str) else arm, float)
    return np.r_[np.asarray(problem.start.base, float), arm]


def check_times(m) -> list:
    t = m.t
    bad = []
    if abs(t[0]) > 1e-9:
        bad.append(
            Violation(
                "times",
                float(t[0]),
                "t",
                float(t[0]),
                0.0,
                f"times: the motion starts at t = {t[0]:.4f} s, not 0",
            )
        )
    dt = np.diff(t)
    if len(dt) and dt.min() <= 0:
        k = int(np.argmin(dt))
        bad.append(
            Violation(
                "times",
                float(t[k]),
                "t",
                float(dt[k]),
                0.0,
                f"times: t = {t[k]:.4f} s is followed by t = {t[k + 1]:.4f} s "
                "(times must increase)",
            )
        )
    return bad


def check_start(problem, robot, m, opt) -> list:
    err = np.abs(m.q[0] - start_configuration(problem, robot))
    err[2] = abs(wrap(m.q[0, 2] - start_configuration(problem, robot)[2]))
    k = int(np.argmax(err))
    if err[k] <= opt.start:
        return []
    unit = "m" if k < 2 else "rad"
    return [
        Violation(
            "start",
            0.0,
            JOINTS[k],
            float(err[k]),
            opt.start,
            f"start: t = 0 s, {JOINTS[k]} is {err[k]:.4f} {unit} from the start "
            f"(tolerance {opt.start:g})",
        )
    ]


def check_rest(m, opt) -> list:
    bad = []
    for name, i in (("start", 0), ("end", len(m.t) - 1)):
        speeds = [np.abs(m.qd[i])]
        if m.wheels is not None:
            speeds.append(np.abs(m.wheels[i]))  # rad/s of the wheels
        parts = [*JOINTS, "wheel_left", "wheel_right"]
        s = np.concatenate(speeds)
        k = int(np.argmax(s))
        if s[k] > opt.rest:
            bad.append(
                Violation(
                    "rest",
                    float(m.t[i]),
                    parts[k],
                    float(s[k]),
                    opt.rest,
                    f"rest: t = {m.t[i]:.2f} s, the motion's {name} is not at rest: "
                    f"{parts[k]} speed {s[k]:.4f} (tolerance {opt.rest:g})",
                )
            )
    return bad


def check_joint_positions(robot, m, opt) -> list:
    lo, hi = np.asarray(robot.lower, float), np.asarray(robot.upper, float)
    bad = []
    for j in range(3, 9):
        over = np.maximum(m.q[:, j] - hi[j], lo[j] - m.q[:, j])
        k = int(np.argmax(over))
        if over[k] > opt.position_slack:
            bad.append(
                Violation(
                    "joint_position",
                    float(m.t[k]),
                    JOINTS[j],
                    float(m.q[k, j]),
                    float(hi[j] if m.q[k, j] > hi[j] else lo[j]),
                    f"joint_position: t = {m.t[k]:.2f} s, {JOINTS[j]} = "
                    f"{m.q[k, j]:.4f} rad is {over[k]:.4f} rad outside "
                    f"[{lo[j]:.4f}, {hi[j]:.4f}]",
                )
            )
    return bad


#: window (s) of the accelerations measured from positions (second differences over one
#: 10 ms sample amplify 20 µm of rounding in the positions to 0.4 m/s²)
ACCEL_WINDOW = 0.1


def _rates(m):
    """{source: (times (n,), v (n,), w (n,), arm (n, 6))}: from the velocities and from
    finite differences of the positions (at the interval midpoints)."""
    t, q, qd = m.t, m.q, m.qd
    th = q[:, 2]
    out = {"velocities": (t, np.cos(th) * qd[:, 0] + np.sin(th) * qd[:, 1], qd[:, 2], qd[:, 3:])}
    if len(t) > 1:
        P = _steps(q, np.diff(t), per_time=True)
        out["positions"] = (0.5 * (t[1:] + t[:-1]), P[:, 0], P[:, 1], P[:, 2:])
    return out


def _steps(q, dt=None, per_time=False):
    """Steps (N-1, 8) of (forward distance, yaw, arm joints) between samples (per s with
    ``per_time``)."""
    dq = np.diff(q, axis=0)
    dq[:, 2] = wrap(dq[:, 2])
    thm = q[:-1, 2] + 0.5 * dq[:, 2]
    S = np.column_stack([np.cos(thm) * dq[:, 0] + np.sin(thm) * dq[:, 1], dq[:, 2:]])
    return S / dt[:, None] if per_time else S


def _window_accel(m):
    """(times (n,), accelerations (n, 8)) from the positions over :data:`ACCEL_WINDOW`."""
    t = m.t
    w = max(1, int(np.ceil(ACCEL_WINDOW / max(float(np.median(np.diff(t))), 1e-9))))
    if len(t) < 2 * w + 1:
        return t[:0], np.zeros((0, 8))
    P = np.vstack([np.zeros(8), np.cumsum(_steps(m.q), axis=0)])  # path coordinates
    v = (P[w:] - P[:-w]) / (t[w:] - t[:-w])[:, None]
    tv = 0.5 * (t[w:] + t[:-w])
    return 0.5 * (tv[w:] + tv[:-w]), (v[w:] - v[:-w]) / (tv[w:] - tv[:-w])[:, None]


def _worst(check, parts, series, limits, slack, unit, fig_key, fig):
    """Violations (one per part) of |value| / limit > 1 + slack over every source.

    ``series``: list of (source, times (n,), values (n, P)); ``limits`` (P,); ``unit`` of
    the forward speed and the wheels (``rad`` for the yaw and the arm joints)."""
    best = {}
    ratio_all = 0.0
    for source, tt, vals in series:
        if not len(tt):
            continue
        r = np.abs(vals) / limits
        ratio_all = max(ratio_all, float(r.max()))
        for j, part in enumerate(parts):
            k = int(np.argmax(r[:, j]))
            if part not in best or r[k, j] > best[part][0]:
                best[part] = (float(r[k, j]), float(tt[k]), float(vals[k, j]), source)
    fig[fig_key] = max(fig.get(fig_key) or 0.0, ratio_all)
    bad = []
    for j, part in enumerate(parts):
        if part in best and best[part][0] > 1.0 + slack:
            r, tk, val, source = best[part]
            u = unit if part.startswith(("base forward", "left", "right")) else "rad" + unit[1:]
            bad.append(
                Violation(
                    check,
                    tk,
                    part,
                    abs(val),
                    float(limits[j]),
                    f"{check}: t = {tk:.2f} s, {part} {abs(val):.3f} {u} over "
                    f"the limit {limits[j]:.3f} ({r:.2f} x, from the {source})",
                )
            )
    return bad


def check_rates(problem, robot, m, opt, fig) -> list:
    """Velocity, acceleration and wheel-rim speed limits."""
    lim = problem.options.limits.apply(robot.limits)
    arm_v, arm_a = np.asarray(lim.arm_speed, float), np.asarray(lim.arm_accel, float)
    rates = _rates(m)
    parts_v = ("base forward speed", "base yaw rate", *JOINTS[3:])
    vlim = np.r_[lim.base_speed, lim.base_yaw_rate, arm_v]
    alim = np.r_[lim.base_accel, lim.base_yaw_accel, arm_a]
    series_v, series_a, series_w = [], [], []
    b = robot.half_track
    for source, (tt, v, w, a) in rates.items():
        V = np.column_stack([v, w, a])
        series_v.append((source, tt, V))
        series_w.append((source, tt, np.column_stack([v - b * w, v + b * w])))
    V = np.column_stack(rates["velocities"][1:])
    series_a.append(
        (
            "differences of the velocities",
            0.5 * (m.t[1:] + m.t[:-1]),
            np.diff(V, axis=0) / np.diff(m.t)[:, None],
        )
    )
    series_a.append((f"positions over {ACCEL_WINDOW:g} s", *_window_accel(m)))
    if m.qdd is not None:
        th = m.q[:, 2]
        acc = np.column_stack([np.cos(th) * m.qdd[:, 0] + np.sin(th) * m.qdd[:, 1], m.qdd[:, 2:]])
        series_a.append(("accelerations", m.t, acc))
    if m.wheels is not None:
        series_w.append(("wheel speeds", m.t, m.wheels * robot.wheel_radius))
    bad = _worst("velocity", parts_v, series_v, vlim, opt.limit_slack, "m/s", "limit_ratio", fig)
    bad += _worst(
        "acceleration",
        parts_v,
        series_a,
        alim,
        opt.limit_slack,
        "m/s²",
        "accel_ratio",
        fig,
    )
    bad += _worst(
        "wheel_rim",
        ("left wheel rim", "right wheel rim"),
        series_w,
        np.full(2, lim.wheel_rim_speed),
        opt.limit_slack,
        "m/s",
        "wheel_ratio",
        fig,
    )
    return bad


def check_slip(m, opt, fig) -> list:
    """Sideways motion of the base: summed displacement and speed (positions and velocities)."""
    t, q, qd = m.t, m.q, m.qd
    th = q[:, 2]
    lat_v = np.abs(-np.sin(th) * qd[:, 0] + np.cos(th) * qd[:, 1])
    slip, k_lat, lat = 0.0, int(np.argmax(lat_v)), float(lat_v.max())
    t_lat = float(t[k_lat])
    if len(t) > 1:
        dq = np.diff(q, axis=0)
        thm = th[:-1] + 0.5 * wrap(dq[:, 2])
        side = np.abs(-np.sin(thm) * dq[:, 0] + np.cos(thm) * dq[:, 1])
        slip = float(side.sum())
        fd = side / np.diff(t)
        if fd.max() > lat:
            k_lat, lat = int(np.argmax(fd)), float(fd.max())
            t_lat = float(0.5 * (t[k_lat] + t[k_lat + 1]))
    fig["lateral_slip_m"], fig["max_lateral_speed_mps"] = slip, lat
    bad = []
    if slip > opt.slip:
        bad.append(
            Violation(
                "slip",
                None,
                "base",
                slip,
                opt.slip,
                f"slip: the base moves {slip:.3f} m sideways in all (tolerance {opt.slip:g} m)",
            )
        )
    if lat > opt.lateral_speed:
        bad.append(
            Violation(
                "slip",
                t_lat,
                "base",
                lat,
                opt.lateral_speed,
                f"slip: t = {t_lat:.2f} s, the base moves sideways at {lat:.3f} m/s "
                f"(tolerance {opt.lateral_speed:g} m/s)",
            )
        )
    return bad


def check_continuity(m, opt, fig) -> list:
    """Each step of the positions against the integral of the velocities over it
    (trapezoid; with accelerations, the cubic-exact correction dt²/12 (a0 - a1))."""
    if len(m.t) < 2:
        fig["continuity_error"] = 0.0
        return []
    dt = np.diff(m.t)[:, None]
    dq = np.diff(m.q, axis=0)
    dq[:, 2] = wrap(dq[:, 2])
    integral = 0.5 * dt * (m.qd[1:] + m.qd[:-1])
    if m.qdd is not None:
        integral += dt**2 / 12.0 * (m.qdd[:-1] - m.qdd[1:])
    err = np.abs(dq - integral)
    k, j = np.unravel_index(int(np.argmax(err)), err.shape)
    fig["continuity_error"] = float(err[k, j])
    if err[k, j] <= opt.continuity:
        return []
    return [
        Violation(
            "continuity",
            float(m.t[k]),
            JOINTS[j],
            float(err[k, j]),
            opt.continuity,
            f"continuity: t = {m.t[k]:.2f} s to {m.t[k + 1]:.2f} s, {JOINTS[j]} moves "
            f"{dq[k, j]:.4f} where its velocities integrate to {integral[k, j]:.4f} "
            f"(gap {err[k, j]:.4f}, tolerance {opt.continuity:g})",
        )
    ]


def check_goal(problem, robot, m, opt, fig) -> tuple:
    """(violations, checks run): tool position and orientation, the base goal."""
    bad, ran = [], []
    q_end, t_end = m.q[-1], float(m.t[-1])
    ee = problem.goal.end_effector
    if ee is not None:
        ran.append("goal_position")
        T = robot.tool_pose(q_end)
        err = float(np.linalg.norm(T[:3, 3] - np.asarray(ee.position, float)))
        tol = max(float(ee.position_tolerance), opt.tool)
        fig["tool_error_m"] = err
        if err > tol:
            bad.append(
                Violation(
                    "goal_position",
                    t_end,
                    "tool",
                    err,
                    tol,
                    f"goal_position: t = {t_end:.2f} s, the tool ends "
                    f"{err * 1000:.1f} mm from the target (tolerance "
                    f"{tol * 1000:.1f} mm)",
                )
            )
        if ee.orientation is not None:
            ran.append("goal_orientation")
            R = quat_wxyz_to_matrix(ee.orientation)
            c = (np.trace(R.T @ T[:3, :3]) - 1.0) / 2.0
            ori = float(np.arccos(np.clip(c, -1.0, 1.0)))
            fig["orientation_error_rad"] = ori
            otol = float(ee.orientation_tolerance)
            if ori > otol:
                bad.append(
                    Violation(
                        "goal_orientation",
                        t_end,
                        "tool",
                        ori,
                        otol,
                        f"goal_orientation: t = {t_end:.2f} s, the tool ends "
                        f"{ori:.3f} rad from the target orientation (tolerance "
                        f"{otol:.3f} rad)",
                    )
                )
    gb = problem.goal.base
    if gb is not None:
        ran.append("base_goal")
        d = float(np.hypot(q_end[0] - gb[0], q_end[1] - gb[1]))
        fig["base_goal_error_m"] = d
        if d > opt.base_position:
            bad.append(
                Violation(
                    "base_goal",
                    t_end,
                    "base",
                    d,
                    opt.base_position,
                    f"base_goal: t = {t_end:.2f} s, the base ends {d:.3f} m from "
                    f"the goal base (tolerance {opt.base_position:g} m)",
                )
            )
        if gb[2] is not None:
            e = abs(float(wrap(q_end[2] - gb[2])))
            if e > opt.base_heading:
                bad.append(
                    Violation(
                        "base_goal",
                        t_end,
                        "base_theta",
                        e,
                        opt.base_heading,
                        f"base_goal: t = {t_end:.2f} s, the base heading ends "
                        f"{e:.3f} rad from the goal's (tolerance "
                        f"{opt.base_heading:g} rad)",
                    )
                )
    return bad, ran
