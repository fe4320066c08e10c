"""How much space the robot drove into during a run before any sensor had observed it.

At each Kinect frame the run asks :meth:`UnseenSteps.advance` about the stretch of
commanded motion driven since the previous frame, judged on the map as it was
when the robot committed to that stretch (before this frame is fused): a voxel
the body reaches (:func:`wbmp.perception.unseen.body_voxels`) is *entered unseen*
when the Kinect grid holds no evidence either way, the sonar band has not touched
it, and the body has not been there before (the space the body filled is free).
Voxels :mod:`wbmp.run.lookahead` presumed occupied count as unseen until a sensor
observes them. Entered voxels no sensor of the robot can observe
(:class:`wbmp.run.lookahead.SensorReach`) are counted apart (``unseen_blind_*``):
the rule "the next stretch may enter only observed space" holds for the others.
"""

from __future__ import annotations

import numpy as np

from wbmp.perception.unseen import body_voxels


class UnseenSteps:
    """Unseen space entered by the motion, step by step (see the module docstring).

    Parameters
    ----------
    robot : wbmp.robot.Robot
    grid : wbmp.perception.occupancy.OccupancyGrid
        The robot's map (updated in place by the run).
    band : wbmp.perception.sonar_map.SonarBand
        The sonar evidence (the same voxels' band layers).
    q0 : (9,) start configuration (its body's space is free).
    reach : wbmp.run.lookahead.SensorReach, optional
        What the sensors can observe (entered voxels beyond it are counted apart).
    stride : int
        Samples between two voxelised configurations.
    """

    def __init__(self, robot, grid, band, q0, reach=None, stride: int = 2):
        self.robot, self.grid, self.band, self.reach = robot, grid, band, reach
        self.stride = max(int(stride), 1)
        self.been = np.zeros(grid.logodds.size, bool)
        self.been[body_voxels(grid, robot, q0)] = True
        self.entered = np.zeros_like(self.been)
        self.entered_blind = np.zeros_like(self.been)
        self.entered_goal = np.zeros_like(self.been)
        self.i_done = 0
        self.first_t = None
        self.steps = 0

    def unseen_mask(self) -> np.ndarray:
        """Flat bool: voxels neither sensor has evidence about."""
        g = self.grid
        lo = g.logodds.reshape(-1)
        out = lo == 0.0  # never updated: no ray passed it, no return fell in it
        sonar = np.zeros(g.logodds.shape, bool)
        sonar[:, :, self.band.layers] = self.band.logodds != 0.0
        return out & ~sonar.reshape(-1)

    def advance(self, traj, i: int, presumed=None) -> None:
        """Judge the samples ``(i_done, i]`` of ``traj`` against the map as it is now;
        ``presumed`` (flat bool, optional): voxels presumed occupied, still unobserved."""
        i = int(i)
        if i <= self.i_done:
            return
        unseen = self.unseen_mask()
        if presumed is not None:
            unseen |= presumed
        rows = list(range(self.i_done + self.stride, i + 1, self.stride))
        if not rows or rows[-1] != i:
            rows.append(i)
        hit = False
        for r in rows:
            v = body_voxels(self.grid, self.robot, traj.q[r])
            new = v[unseen[v] & ~self.been[v]]
            if len(new) and self.reach is not None:
                c = self.grid.flat_centres(new)
                blind = self.reach.blind(c)
                self.entered_blind[new[blind]] = True
                new = new[~blind]
                if len(new):  # the goal's space as the look rule leaves it
                    goal = self.reach.goal_space(self.grid, self.robot, new, traj.q[-1])
                    self.entered_goal[new[goal]] = True
            if len(new):
                hit = True
                self.entered[new] = True
                if self.first_t is None:
                    self.first_t = float(traj.t[r])
            self.been[v] = True
        self.steps += int(hit)
        self.i_done = i

    def would_enter(self, Q) -> bool:
        """True when configurations ``Q`` (M, 9) reach a voxel no sensor has observed
        that the body has not filled before (and a sensor could observe)."""
        unseen = self.unseen_mask() & ~self.been
        for q in np.atleast_2d(Q):
            v = body_voxels(self.grid, self.robot, q)
            v = v[unseen[v]]
            if len(v) and self.reach is not None:
                v = v[~self.reach.blind(self.grid.flat_centres(v))]
            if len(v):
                return True
        return False

    def summary(self) -> dict:
        """``unseen_entered_m3``, ``unseen_entered_first_t_s`` and ``unseen_entered_steps``
        (frame periods during which the body entered unseen space a sensor could have
        observed) and ``unseen_blind_entered_m3`` (space no sensor can observe)."""
        v3 = self.grid.resolution**3
        return {
            "unseen_entered_m3": float(self.entered.sum() * v3),
            "unseen_blind_entered_m3": float(self.entered_blind.sum() * v3),
            # of unseen_entered_m3, the part in the goal's space (near the tool's target
            # or in the final configuration's body, wbmp.run.lookahead)
            "unseen_goal_entered_m3": float(self.entered_goal.sum() * v3),
            "unseen_entered_first_t_s": self.first_t,
            "unseen_entered_steps": self.steps,
        }
