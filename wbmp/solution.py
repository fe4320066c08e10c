"""The planning result (docs/design.md §4) and its JSON / CSV forms.

A :class:`Solution` holds NumPy arrays (``q`` of shape (N, 9)); ``to_json``
writes exactly the document of docs/design.md §4, ``from_json`` reads it back and
checks it against ``wbmp/schemas/solution.schema.json``. Runtime attributes
(``world``, ``problem_spec`` or anything else you attach) never go to JSON.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.version import __version__

__all__ = [
    "JOINT_NAMES",
    "BaseCommand",
    "EndEffectorResult",
    "JointPath",
    "Metrics",
    "Solution",
    "Status",
    "StageTiming",
    "Trajectory",
    "VerifiedMotion",
    "read_csv",
    "validate_solution_json",
]

#: The 9-vector order of docs/design.md §2.
JOINT_NAMES = ("base_x", "base_y", "base_theta", *(f"ulm_q{i}" for i in range(1, 7)))
SCHEMA_PATH = Path(__file__).resolve().parent / "schemas" / "solution.schema.json"
_CMD = ("v", "omega", "wheel_left", "wheel_right")


class Status:
    """Words of ``Solution.status``."""

    SOLVED = "solved"
    INFEASIBLE = "infeasible"
    UNREACHABLE_GOAL = "unreachable_goal"
    START_IN_COLLISION = "start_in_collision"
    GOAL_IN_COLLISION = "goal_in_collision"
    TIMEOUT = "timeout"
    INVALID_PROBLEM = "invalid_problem"
    ALL = (
        SOLVED,
        INFEASIBLE,
        UNREACHABLE_GOAL,
        START_IN_COLLISION,
        GOAL_IN_COLLISION,
        TIMEOUT,
        INVALID_PROBLEM,
    )


def _vec(value) -> np.ndarray:
    return np.asarray(value if value is not None else [], dtype=float).reshape(-1)


def _mat(value, name, ncols=9) -> np.ndarray:
    arr = np.asarray(value if value is not None else np.zeros((0, ncols)), dtype=float)
    if arr.size == 0:
        return np.zeros((0, ncols))
    if arr.ndim != 2 or arr.shape[1] != ncols:
        raise InputError(f"expected shape (N, {ncols}), got {arr.shape}", field=name)
    return arr


def _num(x):
    """JSON-safe float: non-finite numbers become null."""
    if x is None:
        return None
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        return int(x)
    x = float(x)
    return x if math.isfinite(x) else None


def _list(arr):
    return np.asarray(arr, dtype=float).tolist()


def _opt_list(arr):
    return None if arr is None else _list(arr)


@dataclass
class JointPath:
    """Geometric path: parameter ``s`` (K,) in [0, 1] and configurations ``q`` (K, 9)."""

    s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))

    def __post_init__(self):
        self.s, self.q = _vec(self.s), _mat(self.q, "path.q")
        if len(self.s) != len(self.q):
            raise InputError(f"{len(self.s)} values of s for {len(self.q)} rows of q", field="path")

    def to_dict(self) -> dict:
        return {"s": _list(self.s), "q": _list(self.q)}


@dataclass
class BaseCommand:
    """Base commands per sample (M,): ``v`` m/s, ``omega`` rad/s, wheel speeds rad/s."""

    v: np.ndarray = field(default_factory=lambda: np.zeros(0))
    omega: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wheel_left: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wheel_right: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self):
        for name in _CMD:
            setattr(self, name, _vec(getattr(self, name)))

    def to_dict(self) -> dict:
        return {name: _list(getattr(self, name)) for name in _CMD}


@dataclass
class Trajectory:
    """Time-sampled motion.

    Attributes
    ----------
    t : ndarray, shape (M,)
        Sample times in s, from 0 every ``sample_dt``.
    q, qd, qdd : ndarray, shape (M, 9)
        Positions (m, rad), velocities and accelerations in the order of docs/design.md §2.
    base_cmd : BaseCommand
    """

    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))
    qd: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))
    qdd: np.ndarray = field(default_factory=lambda: np.zeros((0, 9)))
    base_cmd: BaseCommand = field(default_factory=BaseCommand)

    def __post_init__(self):
        self.t = _vec(self.t)
        for name in ("q", "qd", "qdd"):
            setattr(self, name, _mat(getattr(self, name), f"trajectory.{name}"))
        if isinstance(self.base_cmd, dict):
            self.base_cmd = BaseCommand(**self.base_cmd)
        m = len(self.t)
        arrays = {
            "q": self.q,
            "qd": self.qd,
            "qdd": self.qdd,
            **{f"base_cmd.{k}": getattr(self.base_cmd, k) for k in _CMD},
        }
        for name, arr in arrays.items():
            if len(arr) != m:
                raise InputError(f"{len(arr)} samples for {m} times", field=f"trajectory.{name}")

    def __len__(self) -> int:
        return len(self.t)

    @property
    def duration(self) -> float:
        """Motion time in s (0 for an empty trajectory)."""
        return float(self.t[-1]) if len(self.t) else 0.0

    def to_dict(self) -> dict:
        return {
            "t": _list(self.t),
            "q": _list(self.q),
            "qd": _list(self.qd),
            "qdd": _list(self.qdd),
            "base_cmd": self.base_cmd.to_dict(),
        }

    def to_csv(self, path, joint_names=JOINT_NAMES) -> Path:
        """Write one row per sample: ``t``, 9 positions, 9 velocities, base commands."""
        path = Path(path)
        header = ["t", *(f"q_{n}" for n in joint_names), *(f"qd_{n}" for n in joint_names), *_CMD]
        cmd = (
            np.column_stack([getattr(self.base_cmd, k) for k in _CMD])
            if len(self)
            else np.zeros((0, 4))
        )
        rows = np.column_stack([self.t, self.q, self.qd, cmd]) if len(self) else []
        with path.open("w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows([[repr(float(x)) for x in row] for row in rows])
        return path


def read_csv(path) -> Trajectory:
    """Read a trajectory written by :meth:`Trajectory.to_csv` (``qdd`` comes back as zeros).

    Raises
    ------
    InputError
        When the header or a row is not what :meth:`Trajectory.to_csv` writes.
    """
    path = Path(path)
    try:
        with path.open(newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the trajectory CSV: {exc}", file=path) from None
    if not rows or len(rows[0]) != 23 or rows[0][0] != "t":
        raise InputError(
            "expected a header t, 9 q_*, 9 qd_*, v, omega, wheel_left, wheel_right",
            file=path,
            field="header",
        )
    try:
        data = np.array([[float(x) for x in r] for r in rows[1:]], dtype=float).reshape(-1, 23)
    except ValueError as exc:
        raise InputError(f"expected 23 numbers per row: {exc}", file=path) from None
    cmd = BaseCommand(*(data[:, 19 + i] for i in range(4)))
    return Trajectory(
        t=data[:, 0], q=data[:, 1:10], qd=data[:, 10:19], qdd=np.zeros((len(data), 9)), base_cmd=cmd
    )


@dataclass
class EndEffectorResult:
    """Target and reached tool pose: ``[x, y, z]`` or ``[x, y, z, qw, qx, qy, qz]``, errors."""

    target: list | None = None
    reached: list | None = None
    position_error_m: float | None = None
    orientation_error_rad: float | None = None

    def to_dict(self) -> dict:
        return {
            "target": _opt_list(self.target),
            "reached": _opt_list(self.reached),
            "position_error_m": _num(self.position_error_m),
            "orientation_error_rad": _num(self.orientation_error_rad),
        }


class _WithExtra:
    """Named float fields plus an ``extra`` dict, flattened in JSON."""

    def to_dict(self) -> dict:
        d = {
            f.name: _num(getattr(self, f.name))
            for f in dataclasses.fields(self)
            if f.name != "extra"
        }
        d.update({str(k): _num(v) for k, v in self.extra.items()})
        return d

    @classmethod
    def from_dict(cls, d: dict):
        names = {f.name for f in dataclasses.fields(cls)} - {"extra"}
        known = {k: v for k, v in d.items() if k in names}
        return cls(**known, extra={k: v for k, v in d.items() if k not in names})

    def __getitem__(self, key):
        """JSON value of a named or extra entry (``metrics["min_clearance_m"]``)."""
        return self.to_dict()[key]


@dataclass
class Metrics(_WithExtra):
    """Quality figures; ``None`` when not measured (e.g. no motion)."""

    motion_time_s: float | None = None
    base_path_length_m: float | None = None
    arm_path_length_rad: float | None = None
    min_clearance_m: float | None = None
    max_lateral_speed_mps: float | None = None
    extra: dict = field(default_factory=dict)


@dataclass
class StageTiming(_WithExtra):
    """Wall-clock seconds per stage; ``extra`` for further stages (e.g. ``goal``)."""

    map: float = 0.0
    seed: float = 0.0
    optimise: float = 0.0
    time_parameterise: float = 0.0
    verify: float = 0.0
    total: float = 0.0
    extra: dict = field(default_factory=dict)


@dataclass(frozen=True)
class VerifiedMotion:
    """The samples the planner's exact check went through (runtime only, never in JSON):
    ``q`` (N, 9) the checked ``Solution.trajectory.q`` (that very array), ``step`` (m) the
    largest travel of any robot point between samples, ``samples`` (S, 9) ``q`` resampled
    at ``step`` (the truth report reuses them; ``metrics.verified_samples`` is S)."""

    q: np.ndarray
    step: float
    samples: np.ndarray


@dataclass(slots=True)
class Solution:
    """Result of :func:`wbmp.planning.plan` (docs/design.md §4).

    Attributes
    ----------
    problem : str
        Problem name.
    status : str
        One of :attr:`Status.ALL`; ``success`` is ``status == "solved"``.
    path : JointPath
    trajectory : Trajectory
    end_effector : EndEffectorResult
    metrics : Metrics
    timing_s : StageTiming
    warnings : list of str
        Things the user must know about a result, e.g. that the motion enters a true
        obstacle the map missed (:mod:`wbmp.planning.verify.truth`); written only when any.
    problem_file : str or None
        The problem's YAML file, when it came from one (in the JSON).
    world, problem_spec : object
        Runtime only (the World planned in and the Problem object whose name is
        ``problem``), never serialised.
    penetration : float
        Runtime only: depth (m, >= 0) of the contact the exact check found when it
        rejected the motion (0 otherwise); the planner re-optimises a small one.
    verified : VerifiedMotion or None
        Runtime only: the samples the exact check went through (see VerifiedMotion).
    """

    problem: str
    status: str
    success: bool | None = None
    message: str = ""
    joint_names: tuple = JOINT_NAMES
    path: JointPath = field(default_factory=JointPath)
    trajectory: Trajectory = field(default_factory=Trajectory)
    end_effector: EndEffectorResult = field(default_factory=EndEffectorResult)
    metrics: Metrics = field(default_factory=Metrics)
    timing_s: StageTiming = field(default_factory=StageTiming)
    wbmp_version: str = __version__
    problem_file: str | None = None
    warnings: list = field(default_factory=list)
    world: object = field(default=None, repr=False, compare=False)
    problem_spec: object = field(default=None, repr=False, compare=False)
    penetration: float = field(default=0.0, repr=False, compare=False)
    verified: VerifiedMotion | None = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        if self.status not in Status.ALL:
            raise InputError(
                f"expected one of {', '.join(Status.ALL)}, got {self.status!r}", field="status"
            )
        if self.success is None:
            self.success = self.status == Status.SOLVED
        if bool(self.success) != (self.status == Status.SOLVED):
            raise InputError(
                f"success={self.success} contradicts status {self.status!r}", field="success"
            )
        self.joint_names = tuple(self.joint_names)
        if isinstance(self.metrics, dict):
            self.metrics = Metrics.from_dict(self.metrics)
        if isinstance(self.timing_s, dict):
            self.timing_s = StageTiming.from_dict(self.timing_s)

    @classmethod
    def failure(
        cls, problem_name: str, status: str, message: str, timing=None, **kwargs
    ) -> Solution:
        """A result without motion.

        Parameters
        ----------
        problem_name : str
        status : str
            Any of :attr:`Status.ALL` except ``solved``.
        message : str
            Why, in words for the user.
        timing : dict or StageTiming, optional
            Seconds spent per stage.
        """
        if status == Status.SOLVED:
            raise InputError("a failure cannot have status 'solved'", field="status")
        timing = StageTiming() if timing is None else timing
        return cls(problem=problem_name, status=status, message=message, timing_s=timing, **kwargs)

    def to_dict(self) -> dict:
        """The JSON document of docs/design.md §4 as plain data."""
        return {
            "wbmp_version": self.wbmp_version,
            "problem": self.problem,
            "success": bool(self.success),
            "status": self.status,
            "message": self.message,
            "joint_names": list(self.joint_names),
            "path": self.path.to_dict(),
            "trajectory": self.trajectory.to_dict(),
            "end_effector": self.end_effector.to_dict(),
            "metrics": self.metrics.to_dict(),
            "timing_s": self.timing_s.to_dict(),
            **({} if self.problem_file is None else {"problem_file": str(self.problem_file)}),
            **({"warnings": [str(w) for w in self.warnings]} if self.warnings else {}),
        }

    def to_json(self, indent: int | None = 2) -> str:
        """The solution as a JSON text (non-finite numbers written as null)."""
        return json.dumps(self.to_dict(), indent=indent, allow_nan=False)

    @classmethod
    def from_dict(cls, d: dict, validate: bool = True) -> Solution:
        """Rebuild from :meth:`to_dict` data (checked against the JSON Schema)."""
        if validate:
            validate_solution_json(d)
        tr = dict(d["trajectory"])
        return cls(
            problem=d["problem"],
            status=d["status"],
            success=d["success"],
            message=d["message"],
            joint_names=d["joint_names"],
            path=JointPath(**d["path"]),
            trajectory=Trajectory(**tr),
            end_effector=EndEffectorResult(**d["end_effector"]),
            metrics=Metrics.from_dict(d["metrics"]),
            timing_s=StageTiming.from_dict(d["timing_s"]),
            wbmp_version=d["wbmp_version"],
            problem_file=d.get("problem_file"),
            warnings=list(d.get("warnings", [])),
        )

    @classmethod
    def from_json(cls, text: str, validate: bool = True) -> Solution:
        """Parse :meth:`to_json` output."""
        try:
            data = json.loads(text)
        except (json.JSONDecodeError, TypeError) as exc:
            raise InputError(f"not a JSON document: {exc}") from None
        return cls.from_dict(data, validate=validate)

    def save(self, path) -> Path:
        """Write :meth:`to_json` to ``path``."""
        path = Path(path)
        path.write_text(self.to_json() + "\n")
        return path

    @classmethod
    def load(cls, path) -> Solution:
        """Read a solution JSON file (InputError naming the file when invalid)."""
        path = Path(path)
        try:
            return cls.from_json(path.read_text())
        except InputError as exc:
            raise InputError(exc.message, file=path, field=exc.field) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read the solution file: {exc}", file=path) from None

    def to_csv(self, path) -> Path:
        """Write the trajectory as CSV (see :meth:`Trajectory.to_csv`)."""
        return self.trajectory.to_csv(path, self.joint_names)

    read_csv = staticmethod(read_csv)
    from_csv = staticmethod(read_csv)


@functools.lru_cache(maxsize=1)
def _validator():
    # lazy: jsonschema loads only when a document is validated
    import jsonschema

    schema = json.loads(SCHEMA_PATH.read_text())
    return jsonschema.Draft202012Validator(schema)


def validate_solution_json(obj) -> None:
    """Check plain data against ``solution.schema.json`` (draft 2020-12).

    Raises
    ------
    InputError
        With the JSON path of the first error (e.g. ``trajectory.q[3]``).
    """
    # lazy: jsonschema loads only when a document is validated
    import jsonschema

    errors = list(_validator().iter_errors(obj))
    if errors:
        err = jsonschema.exceptions.best_match(errors)  # the most specific error
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in err.absolute_path)
        raise InputError(err.message[:300], field=where.lstrip(".") or None)
