"""The next stretch of a run enters only observed space: look ahead, presume, replan.

At every frame the run asks :meth:`Lookahead.ahead` about the commanded motion over
the next few seconds -- long enough to stop after the next frame (the stop's time
bound plus :data:`LOOK_FRAMES` frame periods). A voxel the body would reach there
(:func:`wbmp.perception.unseen.body_voxels`) that no sensor has observed (neither
the Kinect grid nor the sonar band holds evidence about it), that the body has not
filled before and that a sensor *could* observe (:class:`SensorReach`) is a voxel
the robot would enter unseen. Those voxels are *presumed occupied*
(:meth:`wbmp.perception.incremental.MapFusion.presume`): the SDF and the base's
costmap get them as obstacles, and the run replans round them as it does round an
obstacle a frame showed (the new motion keeps the optimiser's clearance from them).
A later frame or sonar echo that observes a presumed voxel replaces the presumption
with evidence (its log-odds change), so space seen free is free again. This is the
"stop and replan" answer of the rule "the next stretch may enter only observed
space"; the robot looks by driving on towards space while it is still far enough
ahead to be seen: a voxel is presumed only when it is about to be entered.

The goal's space -- the target's neighbourhood (:data:`GOAL_RADIUS` round the tool's
goal position) and the body at the motion's final configuration -- is looked at like
the rest but never presumed occupied: the task sends the robot there, and presuming
it would forbid the task. The final approach enters it whether seen or not, and
``run.json`` reports the unseen part near the target it entered
(``unseen_goal_entered_m3``).

What no sensor of this robot can observe is a stated prior, not presumed occupied
(:class:`SensorReach`; ``run.json`` reports the volume entered there):

* above the camera's height: the Kinect is fixed on the mast (0.9 m high, pitched
  20° down), and the top edge of its view rises only a few degrees above the
  horizontal, so it observes space above its own height only in front of a surface
  within its 4 m range: a pixel with no return (a wall further away) says nothing.
  The folded arm and the mast sweep such space on every motion; a robot that must
  know it needs a sensor that looks up;
* the start disc: round the start, within the Kinect's blind radius (where the
  lower edge of its view meets the floor) plus the camera's offset from the base,
  the robot starts in the space it was put in; the sonar ring covers the base's
  band there, the Kinect sees it only once the robot has moved away.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbmp.perception.unseen import body_voxels
from wbmp.perception.visibility import in_view

#: frame periods of look-ahead beyond the stop's time bound (the next frame may come late)
LOOK_FRAMES = 3
#: motion (s) searched for unseen space that no coming frame will show (a look is due):
#: the whole rest of a motion, so that the arm's final approach is looked at in time
LOOK_AHEAD = 30.0
#: samples between the voxelised configurations of that search (0.1 s at 0.01 s)
LOOK_STRIDE = 10
#: unseen voxels a turn must bring into view for a look to be worth it (1.25 l at 5 cm)
LOOK_MIN_VOXELS = 10
#: radius (m) round the tool's target where unseen space is looked at but not presumed
#: occupied: the task sends the tool there, and presuming it would forbid the task
GOAL_RADIUS = 0.3


@dataclass(frozen=True)
class SensorReach:
    """What the robot's sensors can observe at all, from any pose of the base.

    Attributes
    ----------
    z_top : float
        World height (m) above which the Kinect observes space only in front of a
        surface within its range (no pixel returns otherwise): the camera's height.
    start_xy : (2,) float
        The start's base position, m.
    start_radius : float
        Radius (m) of the start disc (see the module docstring).
    goal : (3,) float or None
        The tool's goal position, m (None: a base goal).
    """

    z_top: float
    start_xy: tuple
    start_radius: float
    goal: tuple | None = None

    @classmethod
    def of(cls, robot, q0, goal=None) -> SensorReach:
        """The reach of ``robot``'s Kinect: its camera pose at ``q0`` (9,) and intrinsics.

        The image's bottom edge (row H - 1/2 of the centre column) meets the floor
        (z = 0) where the start disc ends; :attr:`z_top` is the camera's height."""
        T = np.asarray(robot.camera_pose(q0), float)
        k, R, p = robot.kinect, T[:3, :3], T[:3, 3]

        def ray(v):  # world direction of image row v (centre column) at unit depth
            return R @ np.array([0.0, (v - k.cy) / k.fy, 1.0])

        bottom = ray(k.height - 0.5)
        z_top = float(p[2])
        if bottom[2] < 0:  # where the bottom edge meets the floor
            hit = p + (-p[2] / bottom[2]) * bottom
        else:
            hit = p + k.max_range * bottom
        radius = float(np.hypot(hit[0] - q0[0], hit[1] - q0[1]))
        goal = None if goal is None else tuple(float(v) for v in np.asarray(goal).reshape(3))
        return cls(z_top, (float(q0[0]), float(q0[1])), radius, goal)

    def blind(self, centres) -> np.ndarray:
        """Bool (K,): voxel centres ``centres`` (K, 3) m no sensor can observe."""
        c = np.asarray(centres, float)
        d = np.hypot(c[:, 0] - self.start_xy[0], c[:, 1] - self.start_xy[1])
        return (c[:, 2] > self.z_top) | (d <= self.start_radius)

    def near_goal(self, centres) -> np.ndarray:
        """Bool (K,): voxel centres ``centres`` (K, 3) m within :data:`GOAL_RADIUS` of
        the tool's goal (none for a base goal)."""
        c = np.asarray(centres, float)
        if self.goal is None:
            return np.zeros(len(c), bool)
        return np.linalg.norm(c - np.asarray(self.goal), axis=1) <= GOAL_RADIUS

    def goal_space(self, grid, robot, flat, q_final) -> np.ndarray:
        """Bool (K,): of the grid's voxels ``flat`` (K,), those in the goal's space, which
        is looked at but never presumed occupied: near the tool's goal
        (:meth:`near_goal`) or in the body at the motion's final configuration
        ``q_final`` (9,)."""
        flat = np.asarray(flat)
        final = body_voxels(grid, robot, q_final)
        return self.near_goal(grid.flat_centres(flat)) | np.isin(flat, final)


class Lookahead:
    """Presume unseen space on the next stretch occupied (see the module docstring).

    Parameters
    ----------
    robot : wbmp.robot.Robot
    fusion : wbmp.perception.incremental.MapFusion
        The run's map (its grid and SDF are updated in place).
    unseen : wbmp.run.unseen.UnseenSteps
        What the run has observed and filled so far.
    reach : SensorReach
    stride : int
        Samples between two voxelised configurations of the stretch.
    """

    def __init__(self, robot, fusion, unseen, reach: SensorReach, stride: int | None = None):
        self.robot, self.fusion, self.unseen, self.reach = robot, fusion, unseen, reach
        # the stretch is voxelised as the run's measure of what it entered is (every
        # voxel the body touches, at the same samples), so that a voxel the measure
        # counts is never one the look-ahead missed between its samples
        self.stride = max(int(stride or unseen.stride), 1)
        grid = fusion.world.grid
        #: the log-odds a presumed voxel gets (just occupied: two misses observe it free)
        self.l_presumed = np.float32(grid.l_occ + 0.5 * (grid.l_hit - grid.l_occ))
        self.presumed = np.zeros(grid.logodds.size, bool)
        #: voxels a look turned the camera to (not looked at twice)
        self.looked = np.zeros(grid.logodds.size, bool)
        self.count, self.looks = 0, 0

    def still_presumed(self) -> np.ndarray:
        """Flat bool: presumed voxels no sensor has observed since."""
        lo = self.fusion.world.grid.logodds.reshape(-1)
        return self.presumed & (lo == self.l_presumed)

    def ahead(self, traj, i: int, horizon: float):
        """Voxels the motion ``traj`` enters unseen over ``(t_i, t_i + horizon]``, the
        goal's space (the target's neighbourhood, the final configuration's body) left out.

        Returns
        -------
        flat : (K,) int64
            Flat grid indices (observable by :attr:`reach`, not filled before).
        t_first : float
            Time (s) of the first sample that enters one (inf when none).
        """
        flat, t_first = self._unseen_on(traj, i, horizon)
        if len(flat):
            grid = self.fusion.world.grid
            flat = flat[~self.reach.goal_space(grid, self.robot, flat, traj.q[-1])]
        return flat, (t_first if len(flat) else np.inf)

    def away_from(self, flat, Q, margin: float):
        """Of the voxels ``flat`` (K,), those farther than ``margin`` (m) from the body at
        configurations ``Q`` (M, 9) (a stop: the robot enters those near it whatever it
        does, and a replan must start clear of the map)."""
        grid = self.fusion.world.grid
        d = 0.5 * grid.resolution + float(margin)
        near = [body_voxels(grid, self.robot, q, dilate=d) for q in (*Q[::5], Q[-1])]
        return flat[~np.isin(flat, np.concatenate(near))]

    def _unseen_on(self, traj, i: int, horizon: float, keep=None, stride=None):
        """(flat, t_first) of :meth:`ahead`; ``keep`` (flat bool): only those voxels;
        ``stride``: samples between voxelised configurations (default :attr:`stride`)."""
        grid = self.fusion.world.grid
        unseen = self.unseen.unseen_mask() & ~self.unseen.been
        if keep is not None:
            unseen &= keep
        t_end = float(traj.t[i]) + float(horizon)
        rows = np.arange(i + 1, len(traj.t), stride or self.stride)
        rows = rows[traj.t[rows] <= t_end]
        found, t_first = [], np.inf
        for r in rows:
            v = body_voxels(grid, self.robot, traj.q[r])
            v = v[unseen[v]]
            if len(v):
                v = v[~self.reach.blind(grid.flat_centres(v))]
            if len(v):
                found.append(v)
                t_first = min(t_first, float(traj.t[r]))
        flat = np.unique(np.concatenate(found)) if found else np.zeros(0, np.int64)
        return flat, t_first

    def look_target(self, traj, i: int, period: float):
        """A heading to look at the unseen space the motion enters over the next
        :data:`LOOK_AHEAD` s that neither the camera now nor the coming frames along
        ``traj`` (every ``period`` s) will show: turning the base in place at sample
        ``i`` to face its centroid must bring :data:`LOOK_MIN_VOXELS` of it into view.

        Returns
        -------
        (3,) float array or None
            The centroid (m) of the space to look at, or None when no look is due.
            The voxels the turn shows are not looked at again (if a frame does not
            see them, something hides them; they are presumed when the motion is
            about to enter them).
        """
        grid, robot = self.fusion.world.grid, self.robot
        flat, _ = self._unseen_on(traj, i, LOOK_AHEAD, ~self.looked, LOOK_STRIDE)
        if len(flat) < LOOK_MIN_VOXELS:
            return None
        c = grid.flat_centres(flat)
        t_end = float(traj.t[i]) + LOOK_AHEAD
        times = np.arange(float(traj.t[i]), min(t_end, float(traj.t[-1])) + 1e-9, period)
        seen = np.zeros(len(flat), bool)
        for t in times:  # now and the coming frames along the motion
            k = min(int(np.searchsorted(traj.t, t)), len(traj.t) - 1)
            seen |= in_view(robot.camera_pose(traj.q[k]), robot.kinect, c)
        doomed = ~seen
        if doomed.sum() < LOOK_MIN_VOXELS:
            return None
        q = np.array(traj.q[i], float)
        centroid = c[doomed].mean(0)
        q[2] = float(np.arctan2(centroid[1] - q[1], centroid[0] - q[0]))
        shown = doomed & in_view(robot.camera_pose(q), robot.kinect, c)
        if shown.sum() < LOOK_MIN_VOXELS:
            return None
        self.looked[flat[shown]] = True
        self.looks += 1
        return centroid

    def presume(self, flat):
        """Presume the voxels ``flat`` (K,) occupied; returns the map's ChangedRegion."""
        self.presumed[flat] = True
        self.count += len(flat)
        return self.fusion.presume(flat, self.l_presumed)

    def summary(self) -> dict:
        """``unseen_presumed_m3``: the volume presumed occupied in the run (m³);
        ``looks``: the turns in place made to look."""
        res = self.fusion.world.grid.resolution
        return {"unseen_presumed_m3": float(self.presumed.sum() * res**3), "looks": self.looks}
