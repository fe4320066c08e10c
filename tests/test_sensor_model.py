"""The run's range-dependent Kinect sensor model (wbmp.perception.sensor_model).

Real components: the project's simulated Kinect (rendered depth of real primitives with
the disparity noise model, seeded), the real MapFusion, build_world and the base's
costmap with the robot model's footprint circles.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbmp.perception import build_world
from wbmp.perception.camera import KinectIntrinsics, KinectNoise
from wbmp.perception.costmap import BaseCostmap, footprint_clearance
from wbmp.perception.incremental import MapFusion
from wbmp.perception.occupancy import logit
from wbmp.perception.primitives import primitive_from_spec, primitives_from_problem
from wbmp.perception.sensor_model import RangeSensorModel
from wbmp.perception.simulate import render_depth
from wbmp.perception.world_map import sdf_mask
from wbmp.problem import ObstacleSpec, Problem
from wbmp.robot import load_robot
from wbmp.run.loop import RUN_P_HIT, RUN_P_MISS, RUN_SENSOR, SHADOW_DEPTH

RES = 0.05
#: the run's clamps and occupancy threshold (the grid's defaults)
L_MIN, L_OCC = logit(0.12), logit(0.65)
#: door wall at x = WALL_X (0.1 m thick), door centred on y = DOOR_Y; the faces lie
#: mid-voxel, so the exact map and the Kinect agree on which voxels hold them
WALL_X, DOOR_Y = 5.025, 3.0


@pytest.fixture(scope="module")
def robot():
    return load_robot(_door_problem(1.05, "exact", 0.0).robot_path)


# --------------------------------------------------------------------------- the model
def test_p_in_voxel_is_the_simulated_kinects_rate_of_returns_in_the_true_voxel():
    """P_in(Z) (noise + quantisation, return uniform in its voxel) against the noise model.

    Over +-0.2 m round each depth: the quantised depth planes fall at every phase of the
    voxel grid there (at one depth alone they alias with it: 0.47 at 3.00 m, 0.90 at 2.50 m).
    """
    model, noise, rng = RangeSensorModel(), KinectNoise(), np.random.default_rng(5)
    for z in (1.0, 2.0, 3.0, 4.0):
        true = z + rng.uniform(-0.2, 0.2, 400_000)
        meas = noise.apply(true, rng)
        rate = np.mean(np.floor(meas / RES) == np.floor(true / RES))
        assert abs(rate - float(np.mean(model.p_in_voxel(true, RES)))) < 0.03, z
    assert float(model.p_in_voxel(1.0, RES)) > 0.95 > 0.65 > float(model.p_in_voxel(4.0, RES))


def test_one_hit_at_1_m_marks_a_known_free_voxel_one_from_3_or_4_m_does_not():
    m = RUN_SENSOR
    hit = {z: float(m.hit_logodds(z, RES)) for z in (1.0, 2.0, 2.5, 3.0, 4.0)}
    assert hit[1.0] >= hit[2.0] > hit[2.5] > hit[3.0] > hit[4.0] > 0.0
    assert L_MIN + hit[1.0] > L_OCC and L_MIN + hit[2.0] > L_OCC  # a box seen once
    for z in (2.5, 3.0):  # two consistent hits from 2.5-3 m, not one
        assert L_MIN + hit[z] < L_OCC < L_MIN + 2 * hit[z], z
    assert L_MIN + 2 * hit[4.0] < L_OCC < L_MIN + 3 * hit[4.0]  # three from 4 m
    # the likelihood ratio of the surface in the return's voxel against a neighbour's
    p = float(m.p_in_voxel(3.0, RES))
    assert hit[3.0] == pytest.approx(np.log(2 * p / (1 - p)), rel=1e-9)
    miss = [float(m.miss_logodds(z, RES)) for z in (1.0, 3.0, 4.0)]
    assert miss[0] < miss[1] < miss[2] < 0.0  # misses weaker far out
    assert miss[0] == pytest.approx(logit(RUN_P_MISS), abs=1e-6)


def test_bad_probabilities_are_refused():
    from wbmp.errors import InputError

    with pytest.raises(InputError, match="p_hit"):
        RangeSensorModel(p_hit=0.4)
    with pytest.raises(InputError, match="p_miss"):
        RangeSensorModel(p_miss=0.6)


# --------------------------------------------------------------------------- doors
def _door_pose(r, bearing_deg):
    """Base pose ``r`` m in front of the door centre at ``bearing_deg``, facing it."""
    a = np.radians(bearing_deg)
    return (WALL_X - 0.05 - r * np.cos(a), DOOR_Y + r * np.sin(a), -a)


def _door_problem(width, mode, bearing):
    lo, hi = DOOR_Y - width / 2, DOOR_Y + width / 2
    walls = [
        {"type": "box", "size": [0.1, lo, 2.0], "pose": [WALL_X, lo / 2, 1.0, 1, 0, 0, 0]},
        {"type": "box", "size": [0.1, 6 - hi, 2.0], "pose": [WALL_X, (6 + hi) / 2, 1, 1, 0, 0, 0]},
    ]
    sensing = {"mode": mode}
    if mode == "kinect":  # the map the run starts with: the start view, the mapping model
        sensing["views"] = [list(_door_pose(4.0, bearing))]
    return Problem.from_dict(
        {
            "start": {"base": list(_door_pose(4.0, bearing))},
            "goal": {"base": [8.0, DOOR_Y, 0.0]},
            "world": {
                "bounds": [[0, 0, 0], [10, 6, 2]],
                "resolution": RES,
                "obstacles": walls,
                "sensing": sensing,
                "unknown": "free",
            },
            "options": {"seed": 7},
        }
    )


def _door_clearance(world, robot) -> float:
    """Smallest footprint clearance (m) of the base driving straight through the door."""
    cm = BaseCostmap.from_mask3d(sdf_mask(world.grid, "free"), world.grid.origin, RES)
    poses = np.array([[x, DOOR_Y, 0.0] for x in np.arange(4.2, 5.6, 0.05)])
    return float(footprint_clearance(cm, robot.footprint_circles, poses).min())


def _approach(width, robot, sensor, bearing=35.0):
    """Door clearance of the true scene and of the fused map after each range (4 .. 1 m)."""
    problem = _door_problem(width, "kinect", bearing)
    truth = _door_clearance(build_world(_door_problem(width, "exact", bearing)), robot)
    world = build_world(problem, robot)
    world.grid.use_sensor_model(RUN_P_HIT, RUN_P_MISS)  # the run's grid (wbmp.run.loop)
    fusion = MapFusion(world, sensor=sensor)
    prims = primitives_from_problem(problem)
    seen, k = {}, 0
    for r in (4.0, 3.5, 3.0, 2.5, 2.0, 1.5, 1.0):
        T = robot.camera_pose(robot.home(base=_door_pose(r, bearing)))
        for _ in range(2):  # two frames from each range along the approach
            depth = render_depth(prims, T, KinectIntrinsics(), noise=KinectNoise(), seed=k)
            fusion.integrate(depth, T, shadow=SHADOW_DEPTH)
            k += 1
        seen[r] = _door_clearance(world, robot)
    return truth, seen


@pytest.mark.parametrize("width", [0.95, 1.05, 1.15])
def test_a_door_approached_obliquely_from_4_m_stays_passable(width, robot):
    """Seen at 35 deg from 4 m to 1 m, the fused door is never narrower than the true one
    by more than the voxel its jamb's face lies in, and the base always fits through.
    (The fixed hit rule with a shadow behind every return loses a second voxel per side
    from 3.5 m to 2 m: noise and the jamb's shadow grown into the opening.)"""
    truth, seen = _approach(width, robot, RUN_SENSOR)
    assert truth > 0.0
    for r, c in seen.items():
        assert c >= truth - RES - 1e-9, (width, r, c, truth)
        assert c >= -1e-9, (width, r, c)  # passable: the footprint clears both jambs


def test_a_door_seen_head_on_is_fused_as_wide_as_it_is(robot):
    truth, seen = _approach(1.05, robot, RUN_SENSOR, bearing=0.0)
    assert min(seen.values()) >= truth - 1e-9


# --------------------------------------------------------------------------- obstacles seen once
def _seen_once(robot, spec, r_cam):
    """An exact (all known-free) room; ``spec`` appears ``r_cam`` m in front of the camera
    (horizontally); one noisy frame is fused with the run's model. Returns the base band's
    blocked cells and the world."""
    problem = Problem.from_dict(
        {
            "start": {"base": [1.0, 2.0, 0.0]},
            "goal": {"base": [5.0, 2.0, 0.0]},
            "world": {
                "bounds": [[0, 0, 0], [6, 4, 2]],
                "resolution": RES,
                "sensing": {"mode": "exact"},
            },
            "options": {"seed": 3},
        }
    )
    world = build_world(problem)
    world.grid.use_sensor_model(RUN_P_HIT, RUN_P_MISS)
    q = robot.home(base=(1.0, 2.0, 0.0))
    T = robot.camera_pose(q)
    spec = dict(spec)
    x_face = T[0, 3] + r_cam
    spec["pose"] = [x_face + spec["size"][0] / 2, 2.0, spec["size"][2] / 2, 1, 0, 0, 0]
    prims = [*primitives_from_problem(problem), primitive_from_spec(ObstacleSpec(**spec))]
    fusion = MapFusion(world, sensor=RUN_SENSOR)
    return fusion, prims, T, x_face, world


def _blocked_at(world, x_face, half_width):
    cm = BaseCostmap.from_mask3d(sdf_mask(world.grid, "free"), world.grid.origin, RES)
    xs, ys = cm.cell_centres()
    ix = (xs > x_face - RES) & (xs < x_face + 0.15)
    iy = np.abs(ys - 2.0) < half_width + RES
    return cm.blocked[np.ix_(ix, iy)].any()


@pytest.mark.parametrize(
    "name, size",
    [
        ("low box 0.35 m", [0.12, 0.6, 0.35]),
        ("thin pole 3 cm", [0.03, 0.03, 1.2]),
        ("table leg 5 cm", [0.05, 0.05, 0.72]),
    ],
)
def test_a_low_or_thin_obstacle_seen_once_at_1_m_is_an_obstacle(robot, name, size):
    fusion, prims, T, x_face, world = _seen_once(robot, {"type": "box", "size": size}, 1.0)
    assert not _blocked_at(world, x_face, size[1] / 2)
    depth = render_depth(prims, T, KinectIntrinsics(), noise=KinectNoise(), seed=11)
    fusion.integrate(depth, T, shadow=SHADOW_DEPTH)
    assert _blocked_at(world, x_face, size[1] / 2), name
    # the base driving on towards it now collides in the map
    cm = BaseCostmap.from_mask3d(sdf_mask(world.grid, "free"), world.grid.origin, RES)
    front = robot.footprint_circles[:, 0].max()
    pose = np.array([[x_face - front + 0.02, 2.0, 0.0]])
    assert footprint_clearance(cm, robot.footprint_circles, pose)[0] < 0.0


def test_a_box_seen_from_3_m_needs_consistent_frames(robot):
    """One frame from 3 m does not mark a box in known-free space (nor its shadow);
    three consistent frames do."""
    size = [0.3, 0.5, 0.5]
    fusion, prims, T, x_face, world = _seen_once(robot, {"type": "box", "size": size}, 3.0)
    frames = [
        render_depth(prims, T, KinectIntrinsics(), noise=KinectNoise(), seed=s) for s in (1, 2, 3)
    ]
    fusion.integrate(frames[0], T, shadow=SHADOW_DEPTH)
    assert not _blocked_at(world, x_face, size[1] / 2)
    for d in frames[1:]:
        fusion.integrate(d, T, shadow=SHADOW_DEPTH)
    assert _blocked_at(world, x_face, size[1] / 2)


def test_a_new_box_casts_its_shadow_and_a_known_wall_none(robot):
    """The unseen back of a box that appeared 1 m ahead is occupied after one frame;
    a second frame adds no shadow behind the now known face, and the first one stays."""
    size = [0.4, 0.6, 0.6]
    fusion, prims, T, x_face, world = _seen_once(robot, {"type": "box", "size": size}, 1.0)
    g = world.grid
    back = g.flat_index(np.array([[x_face + 0.15, 2.0, 0.3]]))[0]  # inside, never seen
    frames = [
        render_depth(prims, T, KinectIntrinsics(), noise=KinectNoise(), seed=s) for s in (4, 5)
    ]
    fusion.integrate(frames[0], T, shadow=SHADOW_DEPTH)
    assert g.logodds.reshape(-1)[back][0] > g.l_occ  # the shadow: counted occupied
    from wbmp.perception.sensor_model import new_surface

    src = new_surface(g, world.sdf.values, frames[1], KinectIntrinsics(), T, 0.05, RUN_SENSOR)
    assert not src.any()  # every return of the second frame lies on the known box
    fusion.integrate(frames[1], T, shadow=SHADOW_DEPTH)
    assert g.logodds.reshape(-1)[back][0] > g.l_occ  # not seen free: still occupied
