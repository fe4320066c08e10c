"""The sonar ring during a run: each group fires on schedule, posed where the robot is then.

Between two Kinect frames the run asks :meth:`RunSonar.advance` to fire every
group due since the last call (:meth:`wbmp.perception.sonar.SonarModel.firings`):
each firing measures the *true* scene at its own time (:class:`wbmp.run.true_scene.TrueScene`:
events applied) from the robot's true pose then, with seeded range noise, and is
put in the map at the robot's own estimate of that pose (``poses``, e.g.
:meth:`wbmp.run.odometry.RunOdometry.poses`; without, both are the commanded pose).
The readings go into the sonar evidence of the base's height band
(:class:`wbmp.perception.sonar_map.SonarBand`), whose blocked columns the run's
:class:`~wbmp.run.motion_check.MotionCheck` ORs into
the base costmap, so the rest-of-motion check, a replan's seed and its
optimiser all see what only the sonars heard (a box lower than the Kinect's
view). The check itself runs at the Kinect frame rate (the run's tick): a
reading waits up to ``1 / sensing.rate`` s before it can trigger a replan.
"""

from __future__ import annotations

import time

import numpy as np

from wbmp.perception.costmap import Z_BAND
from wbmp.perception.sonar import SonarModel, ring_ranges, sonar_axes, sonar_origins
from wbmp.perception.sonar_map import SonarBand
from wbmp.run.stitch import sample_index

#: offset of the sonar noise seeds from ``options.seed`` (the Kinect frames use + 1000)
SEED_OFFSET = 7000


class RunSonar:
    """The robot's sonar ring in a run (see the module docstring).

    Parameters
    ----------
    robot : wbmp.robot.Robot
        Its ``sonars`` table (S, 4).
    world : wbmp.perception.World
        The robot's map; its planning index is dropped when the sonars change the costmap.
    check : wbmp.run.motion_check.MotionCheck
        Receives the sonar's blocked columns (:meth:`MotionCheck.set_overlay`).
    scene : wbmp.run.true_scene.TrueScene
    seed : int
    model : SonarModel, optional
    """

    def __init__(self, robot, world, check, scene, seed: int, model: SonarModel | None = None):
        self.sonars = np.asarray(robot.sonars, float)
        self.world, self.check, self.scene = world, check, scene
        self.seed = int(seed) + SEED_OFFSET
        self.model = model or SonarModel()
        self.band = SonarBand.for_grid(world.grid, Z_BAND)
        self.t_done = 0.0
        self.readings = 0
        self.echoes = 0
        self.changes = 0
        self.arcs = 0
        self.cpu_s = 0.0
        self.first_block_t = None
        self._returns = []  # (k, 4) arrays [t, x, y, z] of the echoes, map frame
        #: readings taken by :meth:`measure`, not yet in the map: (n, t, q, map pose, idx, r)
        self._pending = []

    def fire(self, q, t: float, n: int, group: int, map_pose=None):
        """Fire one group at configuration ``q`` (9,) at time ``t`` s (firing number ``n``).

        ``map_pose`` (3,): the base pose at which the readings are put in the map (the
        robot's estimate; default ``q[:3]``, the pose the true scene is measured from).
        Returns the sonar indices (k,) and their readings (k,) m (``inf``: no echo).
        """
        idx, r = self._measure(q, t, n, group)
        self._insert(q, t, idx, r, map_pose)
        return idx, r

    def _measure(self, q, t: float, n: int, group: int):
        """The readings (k,) m of group ``group`` at ``q`` (9,) and time ``t``: the true scene
        then, seeded noise of firing ``n``; returns the sonar indices (k,) and the readings."""
        idx = self.model.group_members(group, len(self.sonars))
        rng = np.random.default_rng([self.seed, int(n)])
        pose = np.asarray(q, float)[:3]
        return idx, ring_ranges(self.scene.primitives(t), pose, self.sonars, self.model, rng, idx)

    def _insert(self, q, t: float, idx, r, map_pose=None) -> None:
        """Put the readings ``r`` of the sonars ``idx`` into the band, posed at ``map_pose``."""
        at = np.asarray(q, float)[:3] if map_pose is None else np.asarray(map_pose, float)[:3]
        o, ax = sonar_origins(at, self.sonars)[idx], sonar_axes(at, self.sonars)[idx]
        for k in range(len(idx)):
            self.arcs += self.band.insert(o[k], ax[k], r[k], self.model, grid=self.world.grid)
        self.readings += len(idx)
        echo = np.isfinite(r)
        self.echoes += int(echo.sum())
        if echo.any():
            xyz = o[echo] + r[echo, None] * ax[echo]
            self._returns.append(np.column_stack([np.full(len(xyz), float(t)), xyz]))

    def returns(self) -> np.ndarray:
        """(E, 4) every echo so far: time s and position m [t, x, y, z], where the map put it."""
        return np.concatenate(self._returns) if self._returns else np.zeros((0, 4))

    def measure(self, traj, t_now: float, poses=None) -> None:
        """Take the readings of every group due in ``(t_done, t_now]`` along ``traj`` (the
        simulated sensor: the true scene measured from the true pose), not yet put in
        the map; :meth:`advance` puts them in. A run measures before it starts timing a
        frame's processing, as it renders the Kinect frame (the readings are the
        sensor's, not the robot's computation). ``poses`` as in :meth:`advance`."""
        c0 = time.process_time()
        t_from = self._pending[-1][1] if self._pending else self.t_done
        for n, t, g in self.model.firings(t_from, t_now):
            i = sample_index(traj, t)
            q = traj.q[i]
            est = None
            if poses is not None:
                true, est = poses(i)
                q = np.concatenate([true, q[3:]])
            idx, r = self._measure(q, t, n, g)
            self._pending.append((n, t, q, est, idx, r))
        self.cpu_s += time.process_time() - c0

    def advance(self, traj, t_now: float, poses=None) -> bool:
        """Fire every group due in ``(t_done, t_now]`` along ``traj`` and update the costmap.

        ``poses``: callable sample index -> (true base pose (3,), estimated base pose (3,));
        None: the commanded pose for both. Returns True when the sonar's blocked columns
        changed. Readings already taken by :meth:`measure` are used as they are.
        """
        self.measure(traj, t_now, poses)
        c0 = time.process_time()
        pending, self._pending = self._pending, []
        for _, t, q, est, idx, r in pending:
            self._insert(q, t, idx, r, map_pose=est)
        self.t_done = max(self.t_done, float(t_now))
        changed = self.check.set_overlay(self.band.blocked())
        if changed:
            self.changes += 1
            if self.first_block_t is None and self.check.overlay.any():
                self.first_block_t = float(t_now)
        self.cpu_s += time.process_time() - c0
        return changed

    def summary(self) -> dict:
        """What the ring did: readings, echoes, arcs marked (echoes the map did not explain),
        costmap changes, cells it blocks at the end,
        the first time it blocked a cell (s) and its CPU time (s)."""
        return {
            "sonar_readings": self.readings,
            "sonar_echoes": self.echoes,
            "sonar_arcs_marked": self.arcs,
            "sonar_costmap_changes": self.changes,
            "sonar_blocked_cells": int(self.check.overlay.sum()),
            "sonar_first_block_t_s": self.first_block_t,
            "sonar_cpu_s": self.cpu_s,
        }
