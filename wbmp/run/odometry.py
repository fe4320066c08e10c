"""Where the robot is and where it believes it is, sample by sample along a run.

The simulated base follows the commanded motion with the execution check's
closed loop (:mod:`wbmp.planning.execute.tracking`: Kanayama's tracking law on
quantised wheel-encoder odometry, wheel-speed noise, wheel slip the encoders do
not see), integrated here step by step as the run goes on, since the commanded
motion ahead changes at every replan. Two poses come out at every sample:

* the **true** pose, from which the robot's sensors see the true scene;
* the **estimate** (odometry), at which the robot puts what they saw in its map.

A real robot's map carries this drift (thesis chapter III poses a sonar reading
at the robot's *estimated* pose). The stepping repeats ``_simulate_base`` of the
tracking module draw for draw (the same seeded generator, the same order of
draws), so :func:`wbmp.planning.execute.tracking.simulate_execution` of the
stitched motion with the same seed gives the same poses: that is how the run's
``executed`` poses are made, and what the tests check.
"""

from __future__ import annotations

import numpy as np

from wbmp.planning.execute.tracking import (
    KanayamaGains,
    NoiseModel,
    kanayama_control,
    reference_twists,
)
from wbmp.robot import diffdrive as dd

#: the execution check's wheel noise and slip, the run's default
WHEEL_NOISE = NoiseModel()
_GAINS = KanayamaGains()


def wrap(a):
    """Angle(s) wrapped to [-pi, pi), rad."""
    return (np.asarray(a, float) + np.pi) % (2.0 * np.pi) - np.pi


class RunOdometry:
    """True and estimated base poses along a run's commanded motion (module docstring).

    Parameters
    ----------
    robot : wbmp.robot.Robot
        ``wheel_radius``, ``half_track`` and ``limits.wheel_rim_speed`` (m, m, m/s).
    q0 : (9,) start configuration; both poses start at its base pose.
    seed : int
        Seed of the noise generator (the run uses ``options.seed``, as the execution check).
    noise : NoiseModel
    gains : KanayamaGains
    """

    def __init__(self, robot, q0, seed: int, noise: NoiseModel = WHEEL_NOISE, gains=_GAINS):
        self.r, self.l = float(robot.wheel_radius), float(robot.half_track)
        lim = getattr(robot, "limits", None)
        self.rim = float(getattr(lim, "wheel_rim_speed", None) or 1.2)
        self.noise, self.gains = noise, gains
        self.rng = np.random.default_rng(int(seed))
        self.bias = 1.0 + noise.bias_std * self.rng.standard_normal(2)
        p0 = np.asarray(q0, float)[:3]
        self.true, self.odom = [p0.copy()], [p0.copy()]
        self.phi = np.zeros(2)  # true wheel angles (right, left), rad
        self.ticks = np.zeros(2, dtype=np.int64)
        self.frames = []  # (t, |estimate - truth| m) at each fused Kinect frame

    def _step(self, ref0, ref1, dt: float) -> None:
        """One control step from sample ``k`` (reference poses ``ref0`` → ``ref1``, (3,))."""
        nz, r, l = self.noise, self.r, self.l
        v_ff, w_ff = reference_twists(np.stack([ref0, ref1]), np.array([dt]))
        v, w = kanayama_control(ref0, self.odom[-1], v_ff[0], w_ff[0], self.gains)
        wheel = np.array(dd.twist_to_wheels(v, w, r, l))
        wheel = np.clip(wheel, -self.rim / r, self.rim / r)
        wheel *= 1.0 + nz.cmd_noise_std * self.rng.standard_normal(2)
        dphi = wheel * dt
        self.phi += dphi
        ticks = dd.wheel_angles_to_ticks(self.phi, nz.counts_per_rev)
        d_enc = dd.ticks_to_distance(ticks - self.ticks, r, nz.counts_per_rev)
        self.ticks = ticks
        slip = (
            nz.slip_std * self.rng.standard_normal()
            + nz.diff_slip_std * self.rng.standard_normal(2)
        )
        ground = r * dphi * self.bias * (1.0 + slip)
        self.true.append(
            dd.arc_pose(
                self.true[-1], 0.5 * (ground[0] + ground[1]), (ground[0] - ground[1]) / (2 * l)
            )
        )
        self.odom.append(dd.odometry_step(self.odom[-1], d_enc[0], d_enc[1], l))

    def advance(self, traj, i: int) -> None:
        """Drive along ``traj`` (a Trajectory, uniform samples) up to its sample ``i``.

        Samples already driven are kept: the run only ever changes the motion ahead.
        """
        for k in range(len(self.true) - 1, int(i)):
            self._step(traj.q[k, :3], traj.q[k + 1, :3], float(traj.t[k + 1] - traj.t[k]))

    def poses(self, i: int):
        """(true base pose (3,), estimated base pose (3,)) at sample ``i`` (driven already)."""
        return np.asarray(self.true[i]), np.asarray(self.odom[i])

    def frame(self, traj, i: int):
        """(q_true (9,), q_estimate (9,)) of a Kinect frame at sample ``i``; records its drift.

        The arm joints are as commanded (the tracking model's assumption).
        """
        self.advance(traj, i)
        true, est = self.poses(i)
        q = np.asarray(traj.q[i], float)
        self.frames.append((float(traj.t[i]), float(np.linalg.norm(est[:2] - true[:2]))))
        return np.concatenate([true, q[3:]]), np.concatenate([est, q[3:]])

    def summary(self) -> dict:
        """The drift at the last driven sample, estimate minus truth, and the largest at a frame.

        ``odometry_drift_end_{dx,dy}_m``, ``odometry_drift_end_m`` (its length),
        ``odometry_drift_end_heading_rad`` and ``map_misregistration_max_m`` (largest
        position drift at any fused Kinect frame: how far the map put what it saw).
        """
        true, est = self.true[-1], self.odom[-1]
        d = est[:2] - true[:2]
        return {
            "odometry_drift_end_dx_m": float(d[0]),
            "odometry_drift_end_dy_m": float(d[1]),
            "odometry_drift_end_m": float(np.hypot(*d)),
            "odometry_drift_end_heading_rad": float(wrap(est[2] - true[2])),
            "map_misregistration_max_m": max((m for _, m in self.frames), default=0.0),
        }
