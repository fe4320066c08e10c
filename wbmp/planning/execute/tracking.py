"""Execution check: simulate the RobuTER following a timed trajectory.

The base is driven by a posture-tracking feedback controller (thesis II.2.3.2)
of Kanayama et al. [1] that closes the loop on wheel-encoder odometry (eq. 2.10
with quantised counts, see ``wbmp.robot.diffdrive``). The simulated robot
differs from what the encoders report through a seeded noise model:

* wheel-speed command noise: each wheel turns at (1 + ε_c) times its command
  (the encoders see it; feedback corrects it);
* wheel slip: each wheel's ground travel is (1 + b)(1 + ε_s + ε_d) times its
  rim rotation, with a per-run bias b (effective radius error), a common-mode
  white slip ε_s and a per-wheel white slip ε_d per control step (the encoders
  do *not* see it: odometry drifts).

The reported errors compare the *true* pose with the reference, so they include
the unobservable odometry drift. The arm joints are taken as commanded (their
servos are far stiffer than the base error budget).

[1] Y. Kanayama, Y. Kimura, F. Miyazaki, T. Noguchi, "A stable tracking control
    method for an autonomous mobile robot", Proc. IEEE ICRA 1990, pp. 384–389.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from wbmp.errors import InputError
from wbmp.robot import diffdrive as dd

log = logging.getLogger("wbmp")


def _check_nonneg(obj, names):
    for n in names:
        v = getattr(obj, n)
        if not (np.isfinite(v) and v >= 0):
            raise InputError(f"expected a non-negative number, got {v!r}", field=n)


@dataclass(frozen=True)
class NoiseModel:
    """Seeded disturbance model (dimensionless standard deviations).

    Attributes
    ----------
    cmd_noise_std : float
        Multiplicative wheel-speed tracking noise per control step (2 %).
    slip_std : float
        Common-mode multiplicative white ground slip of both wheels per control
        step (1 %: longitudinal slip moves the robot along its heading).
    diff_slip_std : float
        Independent per-wheel white slip per control step (0.1 %); this part
        turns the robot and is what makes odometry drift sideways.
    bias_std : float
        Per-wheel constant ground-travel scale error drawn once per run
        (0: calibrated odometry).
    counts_per_rev : int
        Encoder counts per wheel revolution (500 lines × 4 quadrature).
    """

    cmd_noise_std: float = 0.02
    slip_std: float = 0.01
    diff_slip_std: float = 0.001
    bias_std: float = 0.0
    counts_per_rev: int = dd.COUNTS_PER_REV

    def __post_init__(self):
        _check_nonneg(self, ("cmd_noise_std", "slip_std", "diff_slip_std", "bias_std"))
        if int(self.counts_per_rev) < 1:
            raise InputError("counts_per_rev must be >= 1", field="counts_per_rev")


@dataclass(frozen=True)
class KanayamaGains:
    """Gains of v = v_r cos e_θ + k_x e_x, ω = ω_r + v_r k_y e_y + |v_r| k_θ sin e_θ.

    Units: k_x 1/s, k_y 1/m², k_θ 1/m (k_θ = 2√k_y: critically damped).
    """

    k_x: float = 5.0
    k_y: float = 25.0
    k_theta: float = 10.0

    def __post_init__(self):
        _check_nonneg(self, ("k_x", "k_y", "k_theta"))


@dataclass(frozen=True)
class DriveParams:
    """Base drive parameters when no robot object is at hand (m, m/s)."""

    wheel_radius: float = dd.WHEEL_RADIUS
    half_track: float = dd.HALF_TRACK
    wheel_rim_speed: float = 1.2


@dataclass(frozen=True)
class ExecutionReport:
    """Result of :func:`simulate_execution`.

    Attributes
    ----------
    ok : bool
        All errors within tolerance.
    message : str
        Why not, in words (empty when ok).
    max_base_error_m, rms_base_error_m, final_base_error_m : float
        True base position vs reference, m.
    final_heading_error_rad : float
    final_tool_error_m : float
        |tool(q_true, end) − tool(q_ref, end)|, m (nan without a tool model).
    max_odometry_drift_m : float
        Largest |true − odometry| position, m (unobservable from encoders).
    base_tolerance_m, tool_tolerance_m : float
        Thresholds used for ``ok``.
    t : ndarray, shape (M,)
    true_pose, odom_pose, ref_pose : ndarray, shape (M, 3)
    """

    ok: bool
    message: str
    max_base_error_m: float
    rms_base_error_m: float
    final_base_error_m: float
    final_heading_error_rad: float
    final_tool_error_m: float
    max_odometry_drift_m: float
    base_tolerance_m: float
    tool_tolerance_m: float
    t: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))
    true_pose: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    odom_pose: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    ref_pose: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))


def _wrap(a):
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def kanayama_control(ref, pose, v_r, w_r, gains: KanayamaGains):
    """Kanayama et al. (1990) tracking law, extended to reversing.

    ω uses |v_r| in the heading term (ω = ω_r + v_r k_y e_y + |v_r| k_θ sin e_θ),
    which keeps the linearised error dynamics
    ë_y + |v_r| k_θ ė_y + v_r² k_y e_y = 0 stable for v_r < 0 as well.

    Parameters
    ----------
    ref, pose : array_like, shape (3,)
        Reference and estimated posture (x, y, θ).
    v_r, w_r : float
        Reference forward speed (m/s) and yaw rate (rad/s).

    Returns
    -------
    v, omega : float
    """
    dx, dy = ref[0] - pose[0], ref[1] - pose[1]
    c, s = np.cos(pose[2]), np.sin(pose[2])
    ex, ey, eth = c * dx + s * dy, -s * dx + c * dy, _wrap(ref[2] - pose[2])
    v = v_r * np.cos(eth) + gains.k_x * ex
    w = w_r + v_r * gains.k_y * ey + abs(v_r) * gains.k_theta * np.sin(eth)
    return v, w


def reference_twists(pose, dt):
    """Feed-forward (v, ω) per interval: the arc joining consecutive reference poses.

    Parameters
    ----------
    pose : ndarray, shape (M, 3)
    dt : ndarray, shape (M − 1,)

    Returns
    -------
    v, omega : ndarray, shape (M − 1,)
    """
    dp = np.diff(pose[:, :2], axis=0)
    dth = np.diff(pose[:, 2])
    mid = pose[:-1, 2] + 0.5 * dth
    chord = np.cos(mid) * dp[:, 0] + np.sin(mid) * dp[:, 1]
    return chord / np.sinc(dth / (2 * np.pi)) / dt, dth / dt


def _drive_params(robot_or_params):
    r = float(getattr(robot_or_params, "wheel_radius", dd.WHEEL_RADIUS))
    l = float(getattr(robot_or_params, "half_track", dd.HALF_TRACK))
    lim = getattr(robot_or_params, "limits", None)
    rim = getattr(lim, "wheel_rim_speed", None) or getattr(robot_or_params, "wheel_rim_speed", 1.2)
    return r, l, float(rim)


def _tool_fn(robot_or_params, tool_position):
    if tool_position is not None:
        return tool_position
    if hasattr(robot_or_params, "tool_pose"):
        return lambda q: np.asarray(robot_or_params.tool_pose(q))[:3, 3]
    return None


def _simulate_base(ref, dts, r, l, rim, noise, gains, rng):
    """Closed loop over the reference poses; returns true and odometry poses (M, 3)."""
    v_ff, w_ff = reference_twists(ref, dts)
    bias = 1.0 + noise.bias_std * rng.standard_normal(2)
    true = np.empty_like(ref)
    odom = np.empty_like(ref)
    true[0] = odom[0] = ref[0]
    phi = np.zeros(2)  # true wheel angles (right, left), rad
    ticks = np.zeros(2, dtype=np.int64)
    for k, dt in enumerate(dts):
        v, w = kanayama_control(ref[k], odom[k], v_ff[k], w_ff[k], gains)
        wheel = np.array(dd.twist_to_wheels(v, w, r, l))
        wheel = np.clip(wheel, -rim / r, rim / r)  # motor saturation
        wheel *= 1.0 + noise.cmd_noise_std * rng.standard_normal(2)
        dphi = wheel * dt
        phi += dphi
        new_ticks = dd.wheel_angles_to_ticks(phi, noise.counts_per_rev)
        d_enc = dd.ticks_to_distance(new_ticks - ticks, r, noise.counts_per_rev)
        ticks = new_ticks
        slip = noise.slip_std * rng.standard_normal() + noise.diff_slip_std * rng.standard_normal(2)
        ground = r * dphi * bias * (1.0 + slip)
        true[k + 1] = dd.arc_pose(
            true[k], 0.5 * (ground[0] + ground[1]), (ground[0] - ground[1]) / (2 * l)
        )
        odom[k + 1] = dd.odometry_step(odom[k], d_enc[0], d_enc[1], l)
    return true, odom


def simulate_execution(
    timing_result,
    robot_or_params=DriveParams(),
    noise: NoiseModel = NoiseModel(),
    seed: int = 0,
    tool_position=None,
    gains: KanayamaGains = KanayamaGains(),
    base_tolerance_m: float = 0.05,
    tool_tolerance_m: float = 0.01,
    settle_time: float = 0.5,
) -> ExecutionReport:
    """Simulate tracking of a timed trajectory from encoder odometry and judge it.

    Parameters
    ----------
    timing_result : wbmp.planning.timing.topp.TimingResult
        Needs ``ok``, ``t`` (M,) and ``q`` (M, 9).
    robot_or_params : Robot or DriveParams
        Anything with ``wheel_radius``, ``half_track`` and either
        ``limits.wheel_rim_speed`` or ``wheel_rim_speed``.
    noise : NoiseModel
    seed : int
        Seed of the noise generator.
    tool_position : callable q (9,) -> (3,), optional
        Tool point in world (m); defaults to ``robot.tool_pose(q)[:3, 3]``.
    gains : KanayamaGains
    base_tolerance_m, tool_tolerance_m : float
        Thresholds on the max base position error and the final tool error.
    settle_time : float
        Seconds the controller keeps regulating to the final pose after the end.

    Returns
    -------
    ExecutionReport
        ``ok`` False with a message naming the exceeded quantity when a
        tolerance is broken (also logged as a warning).
    """
    if not getattr(timing_result, "ok", False) or len(timing_result.t) < 2:
        status = getattr(timing_result, "status", "unknown")
        msg = f"execution check FAILED: no trajectory to execute (timing status {status!r})"
        nan = float("nan")
        return ExecutionReport(
            False, msg, nan, nan, nan, nan, nan, nan, base_tolerance_m, tool_tolerance_m
        )
    r, l, rim = _drive_params(robot_or_params)
    t = np.asarray(timing_result.t, dtype=float)
    q_ref = np.asarray(timing_result.q, dtype=float)
    n_settle = int(np.ceil(settle_time / 0.01))
    t = np.concatenate([t, t[-1] + 0.01 * np.arange(1, n_settle + 1)])
    ref = np.vstack([q_ref[:, :3], np.repeat(q_ref[-1:, :3], n_settle, axis=0)])
    rng = np.random.default_rng(seed)
    true, odom = _simulate_base(ref, np.diff(t), r, l, rim, noise, gains, rng)
    err = np.linalg.norm(true[:, :2] - ref[:, :2], axis=1)
    drift = np.linalg.norm(true[:, :2] - odom[:, :2], axis=1)
    tool = _tool_fn(robot_or_params, tool_position)
    q_end = np.concatenate([true[-1], q_ref[-1, 3:]])
    tool_err = (
        float(np.linalg.norm(np.asarray(tool(q_end)) - np.asarray(tool(q_ref[-1]))))
        if tool is not None
        else float("nan")
    )
    problems = []
    if err.max() > base_tolerance_m:
        problems.append(f"max base tracking error {err.max():.3f} m > {base_tolerance_m:.3f} m")
    if np.isfinite(tool_err) and tool_err > tool_tolerance_m:
        problems.append(f"final tool error {tool_err:.4f} m > {tool_tolerance_m:.4f} m")
    msg = ""
    if problems:
        msg = (
            "execution check FAILED: "
            + "; ".join(problems)
            + f" (odometry drift up to {drift.max():.3f} m: wheel slip is invisible to the"
            " encoders, the controller tracks the odometry estimate)"
        )
        log.warning(msg)
    return ExecutionReport(
        ok=not problems,
        message=msg,
        max_base_error_m=float(err.max()),
        rms_base_error_m=float(np.sqrt(np.mean(err**2))),
        final_base_error_m=float(err[-1]),
        final_heading_error_rad=float(abs(_wrap(true[-1, 2] - ref[-1, 2]))),
        final_tool_error_m=tool_err,
        max_odometry_drift_m=float(drift.max()),
        base_tolerance_m=base_tolerance_m,
        tool_tolerance_m=tool_tolerance_m,
        t=t,
        true_pose=true,
        odom_pose=odom,
        ref_pose=ref,
    )
