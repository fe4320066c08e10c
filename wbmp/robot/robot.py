"""The RobuTER/ULM robot: pinocchio model, coal collision model, CasADi kinematics."""

from __future__ import annotations

import functools
import logging
import xml.etree.ElementTree as ET
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin
import yaml

from wbmp.errors import InputError
from wbmp.paths import models_dir
from wbmp.perception.camera import KinectIntrinsics
from wbmp.robot.casadi_kin import build_casadi_kinematics
from wbmp.robot.limits import RobotLimits

log = logging.getLogger("wbmp")

JOINT_NAMES = (
    "base_x",
    "base_y",
    "base_theta",
    "ulm_q1",
    "ulm_q2",
    "ulm_q3",
    "ulm_q4",
    "ulm_q5",
    "ulm_q6",
)


def _collision_names(urdf_path: Path) -> dict:
    """Map pinocchio's ``<link>_<k>`` geometry names to the URDF element names."""
    out = {}
    for link in ET.parse(urdf_path).getroot().iter("link"):
        for tag in ("collision", "visual"):
            for k, el in enumerate(link.findall(tag)):
                if el.get("name"):
                    out[(tag, f"{link.get('name')}_{k}")] = el.get("name")
    return out


def _capsulise(geom_model: pin.GeometryModel, names: dict, tag: str) -> None:
    """Rename geometries after the URDF, and load ``*_capsule`` cylinders as capsules."""
    for g in geom_model.geometryObjects:
        g.name = names.get((tag, g.name), g.name)
        if g.name.endswith("_capsule") and isinstance(g.geometry, coal.Cylinder):
            g.geometry = coal.Capsule(g.geometry.radius, 2.0 * g.geometry.halfLength)


def _group(name: str) -> str:
    return name.removesuffix("_capsule")


class Robot:
    """The 9-DoF RobuTER/ULM (docs/design.md §2).

    Parameters
    ----------
    model_yaml : str or Path
        Model YAML (``models/robuter_ulm.yaml``); its ``urdf`` entry is relative to it.

    Notes
    -----
    ``q`` is always ``[base_x, base_y, base_theta, ulm_q1..ulm_q6]`` (m, m, rad, rad...).
    """

    def __init__(self, model_yaml):
        self.model_yaml = Path(model_yaml)
        try:
            spec = yaml.safe_load(self.model_yaml.read_text())
        except (OSError, yaml.YAMLError) as exc:
            raise InputError(f"cannot read the robot model: {exc}", file=model_yaml) from exc
        self.spec = spec
        self.name = spec["name"]
        self.urdf_path = self.model_yaml.parent / spec["urdf"]
        self.model, self.collision_model, self.visual_model = pin.buildModelsFromUrdf(
            str(self.urdf_path)
        )
        names = _collision_names(self.urdf_path)
        _capsulise(self.collision_model, names, "collision")
        _capsulise(self.visual_model, names, "visual")
        self.data = self.model.createData()
        self.joint_names = tuple(spec["joint_names"])
        if tuple(n for n in self.model.names[1:]) != self.joint_names:
            raise InputError("URDF joints are not in the docs/design.md order", file=self.urdf_path)
        self.nq = self.model.nq
        self._init_limits(spec)
        self._init_spheres(spec)
        base = spec["base"]
        self.wheel_radius = float(base["wheel_radius"])
        self.half_track = float(base["half_track"])
        self.base_box = (np.array(base["box_lo"], float), np.array(base["box_hi"], float))
        self.footprint_circles = np.array(base["footprint_circles"], float)
        self.encoder_counts_per_rev = int(base["encoder_points_per_rev"]) * int(
            base.get("encoder_quadrature", 4)
        )
        k = spec["kinect"]
        self.kinect = KinectIntrinsics(**{f: k[f] for f in KinectIntrinsics.__dataclass_fields__})
        self.kinect_frame = k["frame"]
        self.sonars = np.array([[*s["xyz"], s["yaw"]] for s in spec["sonars"]], float)
        self.tool_frame = spec["tool_frame"]
        self.q_home_arm = np.array(spec["home_arm"], float)
        self._fid = {f.name: i for i, f in enumerate(self.model.frames)}
        self._init_self_collision(spec)
        self._casadi = None

    # ------------------------------------------------------------------ setup
    def _init_limits(self, spec) -> None:
        lo = np.full(self.nq, -np.inf)
        hi = np.full(self.nq, np.inf)
        for i, name in enumerate(self.joint_names[3:], start=3):
            lo[i], hi[i] = spec["joints"][name]["lower"], spec["joints"][name]["upper"]
        self.lower, self.upper = lo, hi
        lim = dict(spec["limits"])
        self.limits = RobotLimits(**lim)

    def _init_spheres(self, spec) -> None:
        sph = spec["spheres"]
        self.sphere_frames = [s["frame"] for s in sph]
        self.sphere_local = np.array([s["centre"] for s in sph], float)
        self.sphere_radii = np.array([s["radius"] for s in sph], float)
        self.sphere_groups = [s["group"] for s in sph]
        arm = {"ulm_column", "ulm_link1", "ulm_link2", "ulm_link3", "ulm_wrist", "ulm_tool"}
        self.arm_sphere_mask = np.array([g in arm for g in self.sphere_groups])

    def _init_self_collision(self, spec) -> None:
        pairs, geom_pairs = [], []
        gidx = {_group(g.name): i for i, g in enumerate(self.collision_model.geometryObjects)}
        groups = np.array(self.sphere_groups)
        for entry in spec["self_collision"]:
            for b in entry["b"]:
                ia = np.flatnonzero(groups == entry["a"])
                ib = np.flatnonzero(groups == b)
                pairs += [(int(i), int(j)) for i in ia for j in ib]
                if entry["a"] in gidx and b in gidx:
                    geom_pairs.append((gidx[entry["a"]], gidx[b]))
        self.self_collision_pairs = pairs
        #: group names of the self-collision pairs that use the base box itself
        self.box_pairs = [
            b for entry in spec["self_collision"] if entry["a"] == "base_box" for b in entry["b"]
        ]
        for i, j in geom_pairs:
            self.collision_model.addCollisionPair(pin.CollisionPair(i, j))
        self.collision_data = pin.GeometryData(self.collision_model)

    # ------------------------------------------------------------ kinematics
    def _check_q(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float).reshape(-1)
        if q.shape != (self.nq,):
            raise InputError(f"expected a configuration of {self.nq} numbers, got {q.size}")
        return q

    def frame_id(self, frame: str) -> int:
        """Pinocchio frame index of ``frame`` (InputError when unknown)."""
        if frame not in self._fid:
            raise InputError(f"unknown frame {frame!r}; expected one of {sorted(self._fid)}")
        return self._fid[frame]

    def fk(self, q, frame: str = "ulm_tool") -> np.ndarray:
        """World pose (4, 4) of ``frame`` at configuration ``q`` (9,)."""
        return frame_pose(self.model, self.data, self._check_q(q), self.frame_id(frame))

    def tool_pose(self, q) -> np.ndarray:
        """World pose (4, 4) of ``ulm_tool`` (R_E)."""
        return self.fk(q, self.tool_frame)

    def camera_pose(self, q) -> np.ndarray:
        """World pose (4, 4) of the Kinect optical frame (x right, y down, z forward)."""
        return self.fk(q, self.kinect_frame)

    def sphere_centres(self, q) -> np.ndarray:
        """World centres (S, 3) of the collision spheres at ``q`` (9,), m."""
        q = self._check_q(q)
        pin.framesForwardKinematics(self.model, self.data, q)
        out = np.empty((len(self.sphere_frames), 3))
        for k, (f, c) in enumerate(zip(self.sphere_frames, self.sphere_local, strict=True)):
            M = self.data.oMf[self._fid[f]]
            out[k] = M.rotation @ c + M.translation
        return out

    def tool_jacobian(self, q) -> np.ndarray:
        """World-aligned Jacobian (6, 9) of ``ulm_tool`` (linear rows first)."""
        q = self._check_q(q)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.framesForwardKinematics(self.model, self.data, q)
        return pin.getFrameJacobian(
            self.model, self.data, self.frame_id(self.tool_frame), pin.LOCAL_WORLD_ALIGNED
        )

    @property
    def casadi(self):
        """:class:`wbmp.robot.casadi_kin.CasadiKinematics`, built on first use."""
        if self._casadi is None:
            self._casadi = build_casadi_kinematics(
                self.model,
                self.tool_frame,
                self.sphere_frames,
                self.sphere_local,
                extra_frames=(self.kinect_frame,),
            )
        return self._casadi

    # --------------------------------------------------------- configurations
    def home(self, base=(0.0, 0.0, 0.0)) -> np.ndarray:
        """Configuration (9,) with the base at ``(x, y, theta)`` and the arm tucked."""
        return np.concatenate([np.asarray(base, float).reshape(3), self.q_home_arm])

    def within_limits(self, q, tol: float = 1e-9) -> bool:
        """True when every joint of ``q`` is inside its limits (± ``tol``)."""
        q = self._check_q(q)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    def self_collision(self, q) -> bool:
        """True when any self-collision pair of the URDF collision geometry touches (coal)."""
        q = self._check_q(q)
        return bool(
            pin.computeCollisions(
                self.model, self.data, self.collision_model, self.collision_data, q, True
            )
        )

    def random_configuration(
        self, rng: np.random.Generator, base_bounds=None, max_tries: int = 1000
    ) -> np.ndarray:
        """A random configuration (9,) within the joint limits and free of self-collision.

        Parameters
        ----------
        rng : numpy.random.Generator
            Seeded generator (results are reproducible).
        base_bounds : ((xmin, ymin), (xmax, ymax)), optional
            Range of the base position, m; default ±5 m. θ is uniform in [-π, π).
        """
        lo, hi = (
            (np.array([-5.0, -5.0]), np.array([5.0, 5.0]))
            if base_bounds is None
            else (np.asarray(base_bounds[0], float), np.asarray(base_bounds[1], float))
        )
        for _ in range(max_tries):
            base = np.concatenate([rng.uniform(lo, hi), rng.uniform(-np.pi, np.pi, 1)])
            arm = rng.uniform(self.lower[3:], self.upper[3:])
            q = np.concatenate([base, arm])
            if not self.self_collision(q):
                return q
        raise RuntimeError("no self-collision-free configuration found")


@functools.lru_cache(maxsize=8)
def _load_cached(path: str) -> Robot:
    return Robot(path)


def resolve_model(name_or_path) -> Path:
    """Path of a model YAML from a model name (under ``models/``) or a path."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.exists():
            raise InputError("robot model file not found", file=p)
        return p.resolve()
    cand = models_dir() / f"{name_or_path}.yaml"
    if not cand.exists():
        raise InputError(
            f"unknown robot model {name_or_path!r}; expected a name under "
            f"{models_dir()} or a path to a model YAML",
            field="robot",
        )
    return cand.resolve()


def load_robot(name_or_path="robuter_ulm") -> Robot:
    """Load (and cache) a robot by model name or model YAML path."""
    return _load_cached(str(resolve_model(name_or_path)))


def frame_pose(model, data, q, frame_id: int) -> np.ndarray:
    """World pose (4, 4) of frame ``frame_id`` at ``q`` (9,), computed in pinocchio ``data``
    (the one forward-kinematics pass every numeric pose of the robot goes through)."""
    pin.framesForwardKinematics(model, data, q)
    return data.oMf[frame_id].homogeneous.copy()
