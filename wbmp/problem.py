"""Reaching problems: the YAML schema of docs/design.md §3, its loader and validation.

Every spec is a frozen dataclass validated in ``__post_init__``, so a problem
built in Python is checked exactly like one read from a file. Any mistake raises
one :class:`wbmp.errors.InputError` naming the file, the field path (e.g.
``world.obstacles[3].size``) and what was expected.

Examples
--------
>>> problem = load_problem("problems/office_reach.yaml")          # doctest: +SKIP
>>> problem.with_options(clearance=0.1).options.clearance         # doctest: +SKIP
0.1
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.schemas import checks as io
from wbmp.schemas.checks import Spec, as_path, check_keys, choice, integer, number, prefixed, vector
from wbmp.schemas.checks import setattr_frozen as _setattr
from wbmp.schemas.obstacle import ObstacleSpec
from wbmp.schemas.world import (
    IDENTITY_POSE,
    KINECT_V1,
    CameraIntrinsics,
    DepthFrameSpec,
    PointCloudSpec,
    SensingSpec,
    WorldSpec,
)
from wbmp.schemas.yaml_io import read_yaml
from wbmp.solution import Status

__all__ = [
    "IDENTITY_POSE",
    "KINECT_V1",
    "CameraIntrinsics",
    "DepthFrameSpec",
    "EndEffectorGoal",
    "Goal",
    "LimitOverrides",
    "ObstacleSpec",
    "PlanOptions",
    "PointCloudSpec",
    "Problem",
    "SensingSpec",
    "Start",
    "WorldSpec",
    "arm_joint_limits",
    "load_problem",
    "resolve_robot",
]

_LIMIT_NAMES = (
    "base_speed",
    "base_yaw_rate",
    "base_accel",
    "base_yaw_accel",
    "wheel_rim_speed",
    "arm_speed",
    "arm_accel",
)
arm_joint_limits = io.arm_joint_limits
resolve_robot = io.resolve_robot


class LimitOverrides(Mapping):
    """Read-only mapping of :class:`wbmp.robot.limits.RobotLimits` overrides.

    Parameters
    ----------
    values : mapping, optional
        Field name of ``RobotLimits`` -> float (or 6 floats for ``arm_speed`` /
        ``arm_accel``), all positive.
    """

    def __init__(self, values=None):
        values = {} if values is None else values
        if not isinstance(values, Mapping):
            raise InputError(f"expected a mapping of limit names, got {io.describe(values)}")
        clean = {}
        for key, value in values.items():
            if key not in _LIMIT_NAMES:
                raise InputError(
                    f"unknown limit {key!r}; expected one of {', '.join(_LIMIT_NAMES)}",
                    field=str(key),
                )
            if key.startswith("arm_") and isinstance(value, (list, tuple, np.ndarray)):
                clean[key] = tuple(vector(value, 6, key, positive=True).tolist())
            else:
                clean[key] = number(value, key, positive=True)
        self._d = clean

    def __getitem__(self, key):
        return self._d[key]

    def __iter__(self):
        return iter(self._d)

    def __len__(self):
        return len(self._d)

    def __repr__(self):
        return f"LimitOverrides({self._d!r})"

    def __eq__(self, other):
        return isinstance(other, Mapping) and dict(self) == dict(other)

    def __hash__(self):
        return hash(tuple(sorted(self._d.items())))

    def apply(self, limits):
        """Return ``limits`` (a ``RobotLimits``) with these overrides applied."""
        return limits.replace(**self._d)


@dataclass(frozen=True, eq=False)
class PlanOptions(Spec):
    """Planner options (all optional in the file).

    Attributes
    ----------
    knots : int or None
        Trajectory-optimisation knots, >= 4; None (default): 40, 60 or 80 by the
        route length and arm travel (:mod:`wbmp.planning.seed.knots`).
    clearance : float
        Distance in m kept between robot geometry and the map, >= 0.
    time_limit : float
        Planning time budget in s, > 0.
    sample_dt : float
        Output trajectory sampling period in s, > 0.
    limits : LimitOverrides
        Overrides of the robot's kinematic limits.
    seed : int
        Seed of every random generator, >= 0.
    """

    knots: int | None = None
    clearance: float = 0.05
    time_limit: float = 10.0
    sample_dt: float = 0.01
    limits: object = field(default_factory=LimitOverrides)
    seed: int = 0

    def __post_init__(self):
        if self.knots is not None:
            _setattr(self, "knots", integer(self.knots, "knots", minimum=4))
        _setattr(self, "clearance", number(self.clearance, "clearance", minimum=0.0))
        _setattr(self, "time_limit", number(self.time_limit, "time_limit", positive=True))
        _setattr(self, "sample_dt", number(self.sample_dt, "sample_dt", positive=True))
        if not isinstance(self.limits, LimitOverrides):
            with prefixed("limits"):
                _setattr(self, "limits", LimitOverrides(self.limits))
        _setattr(self, "seed", integer(self.seed, "seed", minimum=0))

    def to_dict(self) -> dict:
        d = super().to_dict()
        d["limits"] = {k: io.plain(v) for k, v in self.limits.items()}
        return d


@dataclass(frozen=True, eq=False)
class Start(Spec):
    """Start configuration: planar base pose ``[x, y, theta]`` and ``"home"`` or six arm angles."""

    base: object
    arm: object = "home"

    def __post_init__(self):
        _setattr(self, "base", vector(self.base, 3, "base"))
        if isinstance(self.arm, str) and self.arm != "home":
            raise InputError(
                f'expected "home" or 6 angles in rad, got {io.describe(self.arm)}', field="arm"
            )
        if not isinstance(self.arm, str):
            _setattr(self, "arm", vector(self.arm, 6, "arm", what='"home" or 6 angles in rad'))


@dataclass(frozen=True, eq=False)
class EndEffectorGoal(Spec):
    """Tool-frame target: position (3,) in m, optional wxyz orientation (4,), tolerances."""

    position: object
    orientation: object = None
    position_tolerance: float = 0.005
    orientation_tolerance: float = 0.05

    def __post_init__(self):
        _setattr(self, "position", vector(self.position, 3, "position"))
        if self.orientation is not None:
            _setattr(self, "orientation", io.quaternion(self.orientation, "orientation"))
        _setattr(
            self,
            "position_tolerance",
            number(self.position_tolerance, "position_tolerance", positive=True),
        )
        _setattr(
            self,
            "orientation_tolerance",
            number(self.orientation_tolerance, "orientation_tolerance", positive=True),
        )


@dataclass(frozen=True, eq=False)
class Goal(Spec):
    """At least one of ``end_effector`` and ``base`` ``(x, y, theta or None)``."""

    end_effector: object = None
    base: object = None

    def __post_init__(self):
        if self.end_effector is None and self.base is None:
            raise InputError("expected at least one of base / end_effector", field="")
        if self.end_effector is not None:
            _setattr(
                self, "end_effector", io.spec(self.end_effector, "end_effector", EndEffectorGoal)
            )
        if self.base is not None:
            _setattr(self, "base", io.planar_goal(self.base, "base"))


@dataclass(frozen=True, eq=False)
class Problem(Spec):
    """A reaching problem (docs/design.md §3).

    Attributes
    ----------
    name : str
    robot : str
        Model name (``models/NAME.yaml``) or the absolute path of a model YAML.
    start : Start
    goal : Goal
    world : WorldSpec
    options : PlanOptions
    source : Path or None
        The problem file, when read from one.
    base_dir : Path
        Folder relative paths were resolved against.
    expect : str or None
        The outcome ``wbmp run`` is expected to end with when it is not reaching the
        goal: a status word (e.g. ``unreachable_goal`` for a door that closes, the
        robot stopping safely); None: the goal is to be reached.
    """

    start: object
    goal: object
    world: object
    name: str = "problem"
    robot: str = "robuter_ulm"
    options: object = field(default_factory=PlanOptions)
    source: object = None
    base_dir: object = None
    expect: str | None = None

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.strip():
            raise InputError(
                f"expected a non-empty text, got {io.describe(self.name)}", field="name"
            )
        base_dir = Path(self.base_dir) if self.base_dir is not None else Path.cwd()
        _setattr(self, "base_dir", base_dir)
        if self.source is not None:
            _setattr(self, "source", Path(self.source))
        _setattr(self, "robot", str(resolve_robot(self.robot, base_dir, as_name=True)))
        for name, cls in (
            ("start", Start),
            ("goal", Goal),
            ("world", WorldSpec),
            ("options", PlanOptions),
        ):
            _setattr(self, name, io.spec(getattr(self, name), name, cls))
        self._check_inside()
        self._check_arm()
        if self.expect is not None:
            choice(self.expect, "expect", tuple(s for s in Status.ALL if s != Status.SOLVED))

    def _check_inside(self):
        w = self.world
        checks = [("start.base", self.start.base, True)]
        if self.goal.base is not None:
            checks.append(("goal.base", self.goal.base[:2], True))
        if self.goal.end_effector is not None:
            checks.append(("goal.end_effector.position", self.goal.end_effector.position, False))
        checks += [(f"world.sensing.views[{i}]", v, True) for i, v in enumerate(w.sensing.views)]
        for name, p, planar in checks:
            if not w.contains(p, planar=planar):
                n = 2 if planar else 3
                raise InputError(
                    f"{np.asarray(p, dtype=float)[:n].tolist()} lies outside world.bounds "
                    f"{w.bounds[0][:n].tolist()} .. {w.bounds[1][:n].tolist()}",
                    field=name,
                )

    def _check_arm(self):
        if isinstance(self.start.arm, str):
            return
        lower, upper = arm_joint_limits(self.robot_path)
        for i, (q, lo, hi) in enumerate(zip(self.start.arm, lower, upper, strict=True)):
            if not lo - 1e-9 <= q <= hi + 1e-9:
                raise InputError(
                    f"q{i + 1} = {q:.4g} rad is outside the joint limits [{lo:.4g}, {hi:.4g}] rad",
                    field=f"start.arm[{i}]",
                )

    @property
    def robot_path(self) -> Path:
        """Path of the robot model YAML."""
        return resolve_robot(self.robot, self.base_dir)

    @classmethod
    def from_dict(cls, d, source=None, path: str = "", root=None) -> Problem:
        """Build a problem from plain data (as read from YAML).

        Parameters
        ----------
        d : mapping
            Top-level mapping of docs/design.md §3.
        source : path-like, optional
            The file ``d`` came from: names the problem by default, anchors relative
            paths and is named in errors.
        root : path-like, optional
            Confine every file the problem names to this folder: relative paths
            resolve inside it (against ``root`` itself when there is no ``source``)
            and an absolute path or one leaving it (``..``, a symbolic link out) is an
            :class:`InputError`. For problems from an untrusted source (``wbmp serve``).
        """
        source = None if source is None else Path(source)
        try:
            return _problem_from_mapping(cls, d, source, root)
        except InputError as exc:
            raise InputError(exc.message, file=exc.file or source, field=exc.field) from None

    def with_options(self, **changes) -> Problem:
        """Return a copy with some :class:`PlanOptions` fields changed."""
        return dataclasses.replace(self, options=dataclasses.replace(self.options, **changes))

    def with_start(self, **changes) -> Problem:
        """Return a copy with some :class:`Start` fields changed (``base``, ``arm``)."""
        return dataclasses.replace(self, start=dataclasses.replace(self.start, **changes))

    def with_goal(self, **changes) -> Problem:
        """Return a copy with some :class:`Goal` fields changed."""
        return dataclasses.replace(self, goal=dataclasses.replace(self.goal, **changes))

    def with_world(self, **changes) -> Problem:
        """Return a copy with some :class:`WorldSpec` fields changed."""
        return dataclasses.replace(self, world=dataclasses.replace(self.world, **changes))

    def to_dict(self) -> dict:
        """Plain data that :meth:`from_dict` reads back (paths made absolute)."""
        d = super().to_dict()
        for key in ("source", "base_dir"):
            d.pop(key)
        return d

    def summary(self) -> str:
        """Several lines describing robot, world, start, goal and options."""
        return _summary(self)


def _or_empty(value):
    return {} if value is None else value


def _problem_from_mapping(cls, d, source, root=None) -> Problem:
    names = ("name", "robot", "start", "goal", "world", "options", "expect")
    check_keys(d, "", names, ("start", "goal", "world"))
    if source is not None:
        base_dir = source.resolve().parent
    else:
        base_dir = Path(root).resolve() if root is not None else Path.cwd()
    robot = d.get("robot", "robuter_ulm")
    if root is not None and isinstance(robot, str) and not io.is_model_name(robot):
        robot = str(io.confined(robot, base_dir, root, "robot"))
    kw = {
        "start": Start.from_dict(d["start"], "start"),
        "goal": Goal.from_dict(d["goal"], "goal"),
        "world": io.world_from_dict(d["world"], base_dir, WorldSpec, root),
        "options": PlanOptions.from_dict(_or_empty(d.get("options")), "options"),
    }
    default_name = source.stem if source is not None else "problem"
    return cls(
        name=d.get("name", default_name),
        robot=robot,
        expect=d.get("expect"),
        source=source,
        base_dir=base_dir,
        **kw,
    )


def load_problem(path) -> Problem:
    """Read and validate a problem YAML file.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Problem

    Raises
    ------
    InputError
        Naming the file, the field and what was expected.
    """
    path = as_path(path, "problem")
    data = read_yaml(path)
    return Problem.from_dict(data, source=path)


def _fmt(values, digits=3) -> str:
    return "[" + ", ".join(f"{float(v):.{digits}g}" for v in values) + "]"


def _goal_text(goal: Goal) -> str:
    parts = []
    ee = goal.end_effector
    if ee is not None:
        orient = (
            "any orientation"
            if ee.orientation is None
            else f"orientation wxyz {_fmt(ee.orientation)} ±{ee.orientation_tolerance:g} rad"
        )
        parts.append(f"tool at {_fmt(ee.position)} m ±{ee.position_tolerance * 1e3:g} mm, {orient}")
    if goal.base is not None:
        x, y, th = goal.base
        parts.append(
            f"base at x={x:g} y={y:g} " + ("any heading" if th is None else f"θ={th:g} rad")
        )
    return "; ".join(parts)


def _world_text(w: WorldSpec) -> list[str]:
    lo, hi = w.bounds
    ext = hi - lo
    cells = np.ceil(ext / w.resolution).astype(int)
    kinds = {k: sum(o.type == k for o in w.obstacles) for k in ("box", "cylinder", "sphere")}
    obstacles = ", ".join(
        f"{n} {k}" + ("es" if k == "box" and n != 1 else "s" * (n != 1)) for k, n in kinds.items()
    )
    views = f"{len(w.sensing.views)} views" if w.sensing.views else "the start pose"
    sensing = (
        "exact (voxelised primitives)"
        if w.sensing.mode == "exact"
        else f"simulated Kinect from {views}"
    )
    omap = "none" if w.occupancy_map is None else f"{w.occupancy_map} (walls {w.wall_height:g} m)"
    return [
        f"world     {ext[0]:g} × {ext[1]:g} × {ext[2]:g} m from {_fmt(lo)} at "
        f"{w.resolution:g} m ({cells[0]} × {cells[1]} × {cells[2]} voxels); "
        f"unseen voxels count as {_unknown_text(w.unknown)}",
        f"          obstacles: {obstacles}; occupancy map: {omap}",
        f"          depth frames: {len(w.depth_frames)}; point clouds: {len(w.point_clouds)}; "
        f"sensing: {sensing}",
    ] + _rosbag_text(w)


def _unknown_text(mode: str) -> str:
    if mode == "observe":
        return "free (observe: the arm's final approach only in observed space)"
    return mode


def _rosbag_text(w: WorldSpec) -> list[str]:
    b = getattr(w, "rosbag", None)
    if b is None:
        return []
    return [f"          rosbag: {b.path} ({b.depth_topic} in {b.world_frame}, every {b.every})"]


def _summary(p: Problem) -> str:
    start_arm = "home" if isinstance(p.start.arm, str) else f"{_fmt(p.start.arm)} rad"
    o = p.options
    limits = ", ".join(f"{k}={v}" for k, v in o.limits.items()) or "model defaults"
    lines = [
        f"problem   {p.name}" + (f"  ({p.source})" if p.source else ""),
        f"robot     {p.robot}  ({p.robot_path})",
        f"start     base x={p.start.base[0]:g} y={p.start.base[1]:g} "
        f"θ={p.start.base[2]:g} rad; arm {start_arm}",
        f"goal      {_goal_text(p.goal)}",
        *_world_text(p.world),
        f"options   knots {o.knots or 'auto'}, clearance {o.clearance:g} m, "
        f"time limit {o.time_limit:g} s, sample dt {o.sample_dt:g} s, seed {o.seed}; "
        f"limits: {limits}",
    ]
    return "\n".join(lines)
