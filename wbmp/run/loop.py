"""``run()``: plan, then execute in simulation while the scene changes, replanning on the way.

Timeline (simulated time ``t``, docs/design.md §3.2 / §4.1):

1. The world is built from the problem at t = 0 and the first motion planned in it.
   The planner only ever sees the map: the run hands it a world without ground truth.
2. Every ``1 / sensing.rate`` s the robot takes a Kinect frame of the *true* scene at
   that time (events applied, Kinect noise) from its true camera pose (the simulated
   base's tracked pose, :mod:`wbmp.run.odometry`), fuses it at the pose its encoder
   odometry believes (:class:`wbmp.perception.incremental.MapFusion`; the map carries
   the drift) and checks the rest of the commanded motion against the updated map with
   the optimiser's geometry (:class:`wbmp.run.motion_check.MotionCheck`: spheres in the SDF,
   the base's footprint in the costmap of its height band). The first frame is taken at
   rest at t = 0, before the robot moves. The sonar ring's firings
   since the last frame, each posed along the motion at its own time, update that
   costmap first (:mod:`wbmp.run.sonar`: measured from the true pose, mapped at the
   estimate); the stretch driven since the last frame is
   checked for space no sensor had observed (:mod:`wbmp.run.unseen`, reported), and the
   stretch ahead, long enough to stop in, may enter only observed space: unseen
   voxels it would enter are presumed occupied (:mod:`wbmp.run.lookahead`) and the
   run replans round them as round an obstacle.
3. When some part comes closer than ``TRIGGER_CLEARANCE`` to the map (a mere graze,
   less than ``GRAZE_DEPTH`` deep, only within ``GRAZE_HORIZON`` s), it replans
   (:func:`wbmp.run.replan.replan`: stop along the path, then a new motion), from
   its current state or, when the old motion stays clear for a while, from a state
   up to ``DRIVE_ON`` s further along it: the robot keeps driving while the replan
   runs (:mod:`wbmp.run.handover`). Only a lost free space triggers, and a failed
   replan leaves an old motion that only grazes the map far ahead going on
   (:mod:`wbmp.run.policy`). Any other failed replan stops the robot on its path;
   at rest it takes new frames and tries again, wider each time
   (:mod:`wbmp.run.recovery`: a wider search, backing out along the executed path,
   further goals, waiting), a counted number of tries.
4. The run ends when the commanded motion ends (``solved``) or after the last try
   failed, at rest, with its status (a closed door: ``unreachable_goal``).

Afterwards the encoder-odometry tracking controller executes the stitched commanded
motion (``executed``) and coal checks it against the true scene at every sample time.
"""

from __future__ import annotations

import dataclasses
import logging
import time

import numpy as np

from wbmp.perception.build import build_world
from wbmp.perception.incremental import MapFusion
from wbmp.perception.sensor_model import RangeSensorModel
from wbmp.planning.core.kin import planner_kinematics
from wbmp.planning.execute.tracking import NoiseModel
from wbmp.planning.index import WorldIndex
from wbmp.planning.planner import Planner
from wbmp.problem import load_problem
from wbmp.run.braking import brake_along
from wbmp.run.handover import Handover, first_collision, handover, stop_time_bound
from wbmp.run.look import look_motion
from wbmp.run.lookahead import LOOK_FRAMES, Lookahead, SensorReach
from wbmp.run.motion_check import MotionCheck
from wbmp.run.odometry import WHEEL_NOISE, RunOdometry
from wbmp.run.policy import TriggerGate, old_motion_holds
from wbmp.run.recovery import frames_along, next_frame, recover, tries_for
from wbmp.run.replan import replan
from wbmp.run.result import ReplanRecord, RunResult, replan_stages
from wbmp.run.sonar import RunSonar
from wbmp.run.stitch import join, sample_index
from wbmp.run.true_scene import TrueScene, robot_frame
from wbmp.run.unseen import UnseenSteps
from wbmp.schemas.checks import arm_joint_limits

log = logging.getLogger("wbmp")

#: a sphere deeper than this in the map (m, half a 5 cm voxel: Kinect noise grows a surface
#: by up to a voxel into the planned 0.05 m clearance) makes the rest of the motion collide
TRIGGER_CLEARANCE = -0.025
#: depth (m) behind each Kinect return counted as occupied until seen free (the unseen
#: back of a box that appeared; ``MapFusion.integrate(shadow=...)``)
SHADOW_DEPTH = 0.25
#: a rest of the motion that only grazes the map (no deeper than this, m) triggers a replan
#: only once it is within ``GRAZE_HORIZON`` s: later frames from closer (less Kinect
#: noise) often clear it, and a replan to a goal the noise crowds often fails
GRAZE_DEPTH, GRAZE_HORIZON = 0.05, 2.0
#: replans allowed in one run
MAX_REPLANS = 8
#: presumed space keeps this far (m) from the body along a stop: a replan's start must be
#: clear by the optimiser's clearance (0.05 m) for it to have a solution
PRESUME_MARGIN = 0.06
#: looks (turns in place to see unseen space ahead, :mod:`wbmp.run.look`) in one run
MAX_LOOKS = 6


#: the grid's fixed model during a run (what a fusion without a range model adds): one
#: hit marks a voxel occupied, about seven misses free it again (OctoMap's misses)
RUN_P_HIT, RUN_P_MISS = 0.95, 0.4
#: the run's Kinect fusion (docs/sensing.md): each return weighed by its range (a hit at
#: 1 m marks even a known-free voxel occupied, one from 3-4 m does not), misses likewise;
#: shadows behind new surfaces only
RUN_SENSOR = RangeSensorModel(p_hit=0.97, p_miss=RUN_P_MISS)


def _hit_dominant(grid) -> None:
    """Make the run's frames hit-dominant (:data:`RUN_P_HIT`, :data:`RUN_P_MISS`).

    With the mapping model (0.85 / 0.15) a voxel that was known free needs two hits,
    and a face seen at a grazing angle gets a hit from one pixel and a miss from its
    neighbour and stays unknown, which ``unknown: free`` counts as free: the robot
    would drive into a box it saw once. While moving, one hit is enough to avoid.
    The run's Kinect frames are fused with :data:`RUN_SENSOR`, which weighs each return
    by its range on top of this (:mod:`wbmp.perception.sensor_model`).
    """
    grid.use_sensor_model(RUN_P_HIT, RUN_P_MISS)


class _Senses:
    """The robot's senses during a run: Kinect frames and the sonar ring, posed at its
    odometry estimate; each fused into the map, the check and the planner's index."""

    def __init__(self, scene, robot, world, check, index, result, noise, odometry, look=True):
        self.scene, self.robot, self.check = scene, robot, check
        self.fusion = MapFusion(world, sensor=RUN_SENSOR)
        self.index, self.result, self.noise = index, result, noise
        self.seed = int(result.problem.options.seed)
        q0 = result.first.trajectory.q[0]
        self.sonar = RunSonar(robot, world, check, scene, self.seed)
        ee = result.problem.goal.end_effector
        reach = SensorReach.of(robot, q0, None if ee is None else ee.position)
        self.unseen = UnseenSteps(robot, world.grid, self.sonar.band, q0, reach)
        #: the look-ahead rule (None: the run only reports unseen space entered)
        self.look = Lookahead(robot, self.fusion, self.unseen, reach) if look else None
        self.odometry = odometry
        self.odo = RunOdometry(robot, q0, self.seed, odometry or WHEEL_NOISE)
        #: the sonar changed the costmap at the last frame (it heard a new obstacle)
        self.heard = False
        #: perf_counter when the last frame's fusion began (a replan's latency starts there)
        self.t0 = time.perf_counter()

    def frame(self, traj, i: int, t: float, k: int):
        """Take and fuse the frame of time ``t`` (s) at sample ``i`` of ``traj``, the
        ``k``-th of the run (its noise seed), and the sonar firings since the last one;
        returns the frame's ChangedRegion."""
        # the stretch driven since the last frame, on the map then
        self.unseen.advance(traj, i, self._presumed())
        q_true, q_map = self.odo.frame(traj, i) if self.odometry else (traj.q[i], traj.q[i])
        seed = self.seed + 1000 + k
        depth, _ = robot_frame(self.scene, self.robot, q_true, t, seed=seed, noise=self.noise)
        poses = self.odo.poses if self.odometry else None
        self.sonar.measure(traj, t, poses=poses)  # the ring's readings since the last frame
        # the robot's processing of the frame starts here (the sensors' simulation is done)
        self.t0 = time.perf_counter()
        region = self.fusion.integrate(depth, self.robot.camera_pose(q_map), shadow=SHADOW_DEPTH)
        self.result.timings.append({"fuse_s": time.perf_counter() - self.t0, "check_s": 0.0})
        self.check.update(region)
        self.heard = self.sonar.advance(traj, t, poses=poses)  # the readings, into the costmap
        if region.changed or self.heard:  # the planner's costmap, verifier and contexts are stale
            self.index.map_changed(self.check.costmap)
        return region

    def _presumed(self):
        return None if self.look is None else self.look.still_presumed()

    def presume_ahead(self, traj, i: int, horizon: float, limits, dt: float) -> float:
        """Presume occupied the unseen space ``traj`` enters over the next ``horizon`` s
        from sample ``i`` (:mod:`wbmp.run.lookahead`), but not what a stop from there
        enters or comes within :data:`PRESUME_MARGIN` of; returns the first time (s) it
        would enter it (inf: none, or no look-ahead rule)."""
        if self.look is None:
            return np.inf
        flat, t_first = self.look.ahead(traj, i, horizon)
        if len(flat):  # not what the stop from here enters anyway
            flat = self.look.away_from(flat, brake_along(traj, i, limits, dt)["q"], PRESUME_MARGIN)
        if not len(flat):
            return np.inf
        region = self.look.presume(flat)
        self.check.update(region)
        self.index.map_changed(self.check.costmap)
        log.debug("t = %.2f s: %d unseen voxels ahead presumed occupied", traj.t[i], len(flat))
        return t_first

    def look_target(self, traj, i: int, period: float):
        """The centroid (3,) m of unseen space ahead a turn should look at, or None."""
        return None if self.look is None else self.look.look_target(traj, i, period)

    def presumed_near(self, q, radius: float):
        """The centroid (3,) m of the voxels still presumed occupied within ``radius`` m
        of the base at ``q`` (9,), or None (none, or no look-ahead rule)."""
        if self.look is None:
            return None
        flat = np.flatnonzero(self.look.still_presumed())
        if not len(flat):
            return None
        c = self.fusion.world.grid.flat_centres(flat)
        near = np.hypot(c[:, 0] - q[0], c[:, 1] - q[1]) <= radius
        return c[near].mean(axis=0) if near.any() else None

    def finish(self, traj) -> None:
        """What the senses report at the end of the motion ``traj`` (``result.sensing``)."""
        self.unseen.advance(traj, len(traj.t) - 1, self._presumed())
        self.result.sensing = {**self.sonar.summary(), **self.unseen.summary()}
        if self.look is not None:
            self.result.sensing.update(self.look.summary())
        if self.odometry:  # the drift at the end of the motion
            self.odo.advance(traj, len(traj.t) - 1)
            self.result.sensing.update(self.odo.summary())
        self.result.record_knowledge(
            self.sonar.returns(), self.unseen.unseen_mask(), self.unseen.entered
        )


def look_and_replan(planner, problem, current, traj, i, looked, eyes, period, limits):
    """Take the frames of a look (``looked``: ``traj`` up to sample ``i``, a stop and a
    turn in place, :func:`wbmp.run.look.look_motion`) and replan at rest after it.

    Returns ``(traj, new, k)``: the stitched motion, the replan's Solution (or the last
    recovery try's) and the next frame's number."""
    robot, result = planner.robot_for(problem), eyes.result
    t_i, t_end = float(traj.t[i]), float(looked.t[-1])
    k = frames_along(looked, t_i, eyes, period)
    t0 = eyes.t0
    q = looked.q[-1]
    new = replan(
        planner,
        dataclasses.replace(current, trajectory=traj),
        eyes.check.world,
        t_i,
        q,
        np.zeros(9),
        problem=problem,
        index=eyes.index,
    )
    lat = time.perf_counter() - t0
    why = f"looked at unseen space ahead (turned in place to {q[2]:+.2f} rad)"
    log.info("t = %.2f s: %s; replan: %s", t_end, why, new.status)
    stages = replan_stages(new, **result.timings[-1], latency_s=lat)
    act = "taken" if new.success else "stopped"
    result.replans.append(ReplanRecord(t_end, why, lat, new.status, new, stages, act, "look"))
    if new.success:
        return join(looked, len(looked.t) - 1, new.trajectory, robot), new, k
    out, new = recover(
        planner, problem, current, traj, i, looked, eyes, period, limits, TRIGGER_CLEARANCE
    )
    k = next_frame(float(out.t[-1]) - (new.trajectory.duration if new.success else 0.0), period)
    if not new.success:
        result.replans[-1].action = "ended"
    return out, new, k


def run(
    problem,
    planner=None,
    progress=None,
    noise: bool = True,
    check_stride: int = 5,
    drive_on: bool = True,
    odometry: NoiseModel | None = WHEEL_NOISE,
    look: bool = False,
    take_over: bool = False,
):
    """Plan and execute ``problem`` while its scene changes (see the module docstring).

    Parameters
    ----------
    problem : wbmp.problem.Problem or path
    planner : wbmp.planning.Planner, optional
    progress : callable(stage, fraction, info), optional
    noise : bool
        Kinect noise on the robot's frames (seeded by ``options.seed``).
    check_stride : int
        Check every this many samples of the remaining motion (0.05 s at 0.01 s).
    drive_on : bool
        Keep following the old motion while a replan runs when there is room
        (:mod:`wbmp.run.handover`); False: brake at once.
    odometry : NoiseModel or None
        Wheel noise and slip of the simulated base (:mod:`wbmp.run.odometry`); the
        sensors see from its true pose and the map is built at its odometry estimate.
        None: both are the commanded pose (no drift).
    look : bool
        The look-ahead rule (:mod:`wbmp.run.lookahead`): the next stretch enters only
        observed space. False (default): unseen space is entered as free, and reported.
    take_over : bool
        A replan whose handover drives on takes over at speed (:mod:`wbmp.run.replan`,
        docs/take-over.md): the new motion starts from the moving state, no stop;
        it stops and plans from rest when that fails. False (default): it always stops.

    Returns
    -------
    RunResult
    """
    if not hasattr(problem, "world"):
        problem = load_problem(problem)
    planner = planner or Planner()
    robot = planner.robot_for(problem)
    t_wall = time.perf_counter()
    # one-off set-up, as a robot's start-up: the NLP of every knot count and the solvers of
    # a replan's rounds (else the first replan with a new knot count pays ~0.1-0.3 s)
    planner.prepare(problem, replans=True, take_over=take_over)
    arm_joint_limits(problem.robot_path)  # read once: each replan's start problem checks them
    # the planner decides from the map only: the run's world has no ground truth
    world = dataclasses.replace(build_world(problem, robot, progress=progress), primitives=[])
    _hit_dominant(world.grid)
    index = WorldIndex(world)  # the run's: told below whenever a frame changes the map
    sol = planner.plan(problem, progress=progress, index=index)
    scene = TrueScene(problem.world)
    result = RunResult(problem, sol)
    if not sol.success:
        result.finish(robot, scene, sol.status, sol.message, time.perf_counter() - t_wall)
        return result
    check = MotionCheck(robot, planner_kinematics(robot), world)
    index.use_costmap(check.costmap)
    eyes = _Senses(scene, robot, world, check, index, result, noise, odometry, look)
    period = 1.0 / float(problem.world.sensing.rate)
    limits = problem.options.limits.apply(robot.limits)
    dt = float(problem.options.sample_dt)
    current = sol
    traj = sol.trajectory
    status, message, k, triggers, looks = "solved", "", 0, 0, 0  # frame 0: at rest, before moving
    gate = TriggerGate()  # docs/replanning.md: only a lost free space triggers
    while k * period <= traj.duration + 1e-9:
        tk = k * period
        i = sample_index(traj, tk)
        region = eyes.frame(traj, i, tk, k)
        t0 = eyes.t0
        gate.observe(region, heard=eyes.heard)
        rows = np.arange(i, len(traj.t), check_stride)
        per, base = check.clearances_along(traj, rows)
        j = int(np.argmin(per))
        clr, part = float(per[j]), ("base" if base[j] else "arm")
        result.timings[-1]["check_s"] = time.perf_counter() - t0 - result.timings[-1]["fuse_s"]
        k += 1
        if clr >= TRIGGER_CLEARANCE:
            gate.clear()
            horizon = stop_time_bound(traj, i, limits) + LOOK_FRAMES * period
            t_look = eyes.presume_ahead(traj, i, horizon, limits, dt)
            if not np.isfinite(t_look):
                centroid = eyes.look_target(traj, i, period) if looks < MAX_LOOKS else None
                if centroid is None:
                    continue
                looked = look_motion(
                    traj, i, centroid, check, eyes.unseen, limits, dt, robot, TRIGGER_CLEARANCE
                )
                if looked is None:
                    continue
                looks += 1
                gate.clear()
                traj, new, k = look_and_replan(
                    planner, problem, current, traj, i, looked, eyes, period, limits
                )
                if not new.success:
                    status, message = new.status, f"replan after a look: {new.message}"
                    break
                current = new
                continue
            per, base = check.clearances_along(traj, rows)  # with the presumed voxels
            j = int(np.argmin(per))
            clr, part = float(per[j]), ("base" if base[j] else "arm")
            t_first = t_deep = t_look
            trigger = (
                f"the motion enters space no sensor has observed at t = {t_look:.2f} s "
                f"(presumed occupied; closest {clr:+.3f} m ({part}))"
            )
        else:
            if not gate.triggers(clr):
                log.debug("t = %.2f s: %+.3f m, but no new obstacle since it was judged", tk, clr)
                continue
            t_first, first_part = first_collision(traj.t[rows], per, base, TRIGGER_CLEARANCE)
            if clr > -GRAZE_DEPTH and t_first - traj.t[i] > GRAZE_HORIZON:
                log.debug("t = %.2f s: a graze (%+.3f m) at %.2f s; later frames", tk, clr, t_first)
                continue
            t_deep = traj.t[rows[j]]
            trigger = (
                f"remaining motion ({first_part or part}) closer than {TRIGGER_CLEARANCE:+.3f} m "
                f"to the map from t = {min(t_first, t_deep):.2f} s (deepest {clr:+.3f} m ({part}) "
                f"at t = {t_deep:.2f} s)"
            )
        if triggers >= MAX_REPLANS:
            status, message = "infeasible", f"gave up after {MAX_REPLANS} replans"
            break
        triggers += 1
        hand = Handover(i, 0.0)
        if drive_on:
            hand = handover(check, traj, i, min(t_first, t_deep), limits, dt)
        log.info("t = %.2f s: %s; replanning (driving on %.2f s)", tk, trigger, hand.drive_on_s)
        if progress is not None:
            progress("replan", None, f"t = {tk:.2f} s: {trigger}")
        h = hand.index
        current = dataclasses.replace(current, trajectory=traj)
        current.problem_spec = problem
        new = replan(
            planner,
            current,
            world,
            float(traj.t[h]),
            traj.q[h],
            traj.qd[h],
            stop=hand.stop,
            index=index,
            take_over=take_over and hand.drive_on_s > 0.0,
        )
        # docs/design.md §4.1: from the frame that revealed the change (its fusion and the check
        # included) to the new motion being ready
        lat = time.perf_counter() - t0
        stages = replan_stages(new, **result.timings[-1], latency_s=lat)
        new.metrics.extra["drive_on_s"] = hand.drive_on_s
        result.replans.append(
            ReplanRecord(float(traj.t[h]), trigger, lat, new.status, new, stages=stages)
        )
        if not new.success and old_motion_holds(
            clr, t_first, traj.t[i], stop_time_bound(traj, i, limits), GRAZE_DEPTH
        ):
            log.info("t = %.2f s: the replan failed (%s); the old motion goes on", tk, new.status)
            result.replans[-1].action = "kept_old"
            gate.judge(clr)
            continue
        gate.clear()  # the new motion is planned on this map
        old = traj
        traj = join(traj, h, new.trajectory, robot)
        if not new.success:  # at rest, clear of the map: try again (wbmp.run.recovery)
            result.replans[-1].action = "stopped"
            traj, new = recover(
                planner, problem, current, old, h, traj, eyes, period, limits, TRIGGER_CLEARANCE
            )
            if not new.success:
                result.replans[-1].action = "ended"
                status, message = new.status, f"replan at t = {old.t[h]:.2f} s: {new.message}"
                names = [tr.name for tr in tries_for(eyes)]
                message += f"; then {len(names)} tries at rest ({', '.join(names)})"
                break
            k = next_frame(float(traj.t[-1] - new.trajectory.duration), period)
        if new.metrics.extra.get("take_over") == "at_speed":
            result.replans[-1].action = "took_over_at_speed"
        current = new
    result.trajectory = traj
    result.world = world
    eyes.finish(traj)
    wall = time.perf_counter() - t_wall
    result.finish(robot, scene, status, message, wall, noise=odometry or WHEEL_NOISE)
    return result
