"""Field validators shared by :mod:`wbmp.problem` (and usable by other loaders).

Each validator takes the raw value and a field name, returns the clean value
and raises :class:`wbmp.errors.InputError` with ``field`` set when it is wrong.
:func:`prefixed` adds the enclosing path (``world.obstacles[3]``) to errors
raised inside it.
"""

from __future__ import annotations

import contextlib
import dataclasses
import difflib
import logging
import math
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from wbmp.errors import InputError, describe
from wbmp.paths import models_dir
from wbmp.schemas.yaml_io import read_yaml

log = logging.getLogger("wbmp")

_NUMBER = (int, float, np.integer, np.floating)
_SEQ = (list, tuple)
#: Arm joint limits of Table 2.1 in degrees, used when the model YAML has none.
TABLE_2_1_DEG = ((-95, 96), (-24, 88), (-2, 160), (-50, 107), (-73, 40), (-91, 91))
ARM_JOINTS = tuple(f"ulm_q{i}" for i in range(1, 7))
_NAME_RE = re.compile(r"^[A-Za-z0-9_\-]+$")


def join(path: str | None, name: str | None) -> str:
    """Join field paths: ``join("world", "obstacles[3]") == "world.obstacles[3]"``."""
    if not path:
        return name or ""
    if not name:
        return path
    return f"{path}{name}" if name.startswith("[") else f"{path}.{name}"


@contextlib.contextmanager
def prefixed(path: str):
    """Re-raise :class:`InputError` from the block with ``path`` prepended to its field."""
    try:
        yield
    except InputError as exc:
        raise InputError(exc.message, file=exc.file, field=join(path, exc.field)) from None


def number(value, name, positive=False, minimum=None) -> float:
    """A finite real number (not a bool); ``> 0`` when ``positive``, ``>= minimum``."""
    want = "a positive number" if positive else "a number"
    if minimum is not None:
        want = f"a number >= {minimum:g}"
    if isinstance(value, bool) or not isinstance(value, _NUMBER):
        raise InputError(f"expected {want}, got {describe(value)}", field=name)
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise InputError(f"expected {want} (finite), got {value!r}", field=name)
    if (positive and x <= 0) or (minimum is not None and x < minimum):
        raise InputError(f"expected {want}, got {x:g}", field=name)
    return x


def integer(value, name, minimum=None) -> int:
    """An integer (integral floats accepted), ``>= minimum``."""
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if isinstance(value, (float, np.floating)) and math.isfinite(value) and value.is_integer():
        value, ok = int(value), True
    want = "an integer" if minimum is None else f"an integer >= {minimum}"
    if not ok or (minimum is not None and value < minimum):
        raise InputError(f"expected {want}, got {describe(value)}", field=name)
    return int(value)


def choice(value, name, options):
    """One of the words ``options``."""
    if not isinstance(value, str) or value not in options:
        raise InputError(f"expected one of {', '.join(options)}; got {describe(value)}", field=name)
    return value


def sequence(value, name, length=None, what=None) -> list:
    """A list (or tuple / 1-D array); ``None`` is the empty list when ``length`` is None."""
    if value is None and length is None:
        return []
    if isinstance(value, np.ndarray):
        value = list(value)
    want = what or (f"a list of {length}" if length else "a list")
    if not isinstance(value, _SEQ):
        raise InputError(f"expected {want}, got {describe(value)}", field=name)
    if length is not None and len(value) != length:
        raise InputError(f"expected {want}, got {len(value)} items", field=name)
    return list(value)


def vector(value, n, name, positive=False, what=None) -> np.ndarray:
    """``n`` finite numbers as a read-only float array of shape (n,)."""
    items = sequence(value, name, length=n, what=what or f"a list of {n} numbers")
    arr = np.array([number(v, f"{name}[{i}]", positive=positive) for i, v in enumerate(items)])
    arr.flags.writeable = False
    return arr


def quaternion(value, name) -> np.ndarray:
    """A wxyz quaternion (4,), normalised; norm 0 is an error."""
    q = np.array(vector(value, 4, name, what="a wxyz quaternion [qw, qx, qy, qz]"))
    norm = float(np.linalg.norm(q))
    if norm < 1e-9:
        raise InputError(
            f"quaternion {q.tolist()} has norm 0; expected [qw, qx, qy, qz], e.g. [1, 0, 0, 0]",
            field=name,
        )
    q /= norm
    q.flags.writeable = False
    return q


def pose7(value, name) -> np.ndarray:
    """A pose ``[x, y, z, qw, qx, qy, qz]`` (7,) with the quaternion normalised."""
    p = np.array(vector(value, 7, name, what="a pose [x, y, z, qw, qx, qy, qz]"))
    p[3:] = quaternion(p[3:], name)
    p.flags.writeable = False
    return p


def planar_goal(value, name) -> tuple:
    """``[x, y, theta]`` with theta possibly null -> ``(x, y, theta or None)``."""
    items = sequence(value, name, length=3, what="[x, y, theta] (theta may be null)")
    x, y = (number(v, f"{name}[{i}]") for i, v in enumerate(items[:2]))
    theta = None if items[2] is None else number(items[2], f"{name}[2]")
    return (x, y, theta)


def existing_path(value, name, what: str = "file") -> tuple[Path, bool]:
    """A path (text or path-like) to something that exists, returned absolute, and
    whether it is a folder; ``what`` names it in the messages (``"file"``, ``"bag"``)."""
    if not isinstance(value, (str, os.PathLike)) or not str(value).strip():
        raise InputError(f"expected a {what} path, got {describe(value)}", field=name)
    try:
        path = Path(value).expanduser().absolute()
        ok, is_dir = path.exists(), path.is_dir()
    except (OSError, ValueError) as exc:
        raise InputError(f"invalid path {str(value)[:60]!r}: {exc}", field=name) from None
    if not ok:
        raise InputError(f"{what} not found: {path}", field=name)
    return path, is_dir


def existing_file(value, name) -> Path:
    """A path (text or path-like) to an existing file, returned absolute."""
    path, is_dir = existing_path(value, name)
    if is_dir or not path.is_file():
        raise InputError(f"not a file: {path}", field=name)
    return path


def as_path(value, what) -> Path:
    """The path of a file to read (``InputError`` naming it when missing)."""
    try:
        return existing_file(value, None)
    except InputError as exc:
        raise InputError(
            exc.message.replace("file", f"{what} file", 1),
            file=None if not isinstance(value, (str, os.PathLike)) else value,
        ) from None


def resolve_path(value, base_dir: Path, root=None, name: str | None = None):
    """Anchor a relative path text at ``base_dir``; anything else is returned unchanged.

    With ``root`` (a folder) the path must be relative and stay inside ``root``
    once ``..`` and symbolic links are resolved (:func:`confined`); ``name`` is the
    field named in the error.
    """
    if root is not None:
        return confined(value, base_dir, root, name)
    if isinstance(value, str) and value.strip() and "\x00" not in value:
        p = Path(value).expanduser()
        return p if p.is_absolute() else Path(base_dir) / p
    return value


def confined(value, base_dir: Path, root, name: str | None = None):
    """The path text ``value`` anchored at ``base_dir``, which must lie inside ``root``.

    For problems that come without a file (e.g. a request to ``wbmp serve``): an
    absolute path, ``~``, or a path that leaves ``root`` through ``..`` or a
    symbolic link is refused. Values that are not path texts are returned
    unchanged (the field's own validator reports them).

    Returns
    -------
    Path
        The resolved path (symbolic links followed), inside ``root``.

    Raises
    ------
    InputError
        Naming ``name`` when the path is absolute or leaves ``root``.
    """
    if not isinstance(value, str) or not value.strip() or "\x00" in value:
        return value
    if Path(value).is_absolute() or value.startswith("~"):
        raise InputError(
            f"expected a path relative to the server's root folder, got {value[:60]!r}",
            field=name,
        )
    top = Path(root).resolve()
    try:
        path = (Path(base_dir) / value).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # e.g. a symlink loop
        raise InputError(f"invalid path {value[:60]!r}: {exc}", field=name) from None
    if not path.is_relative_to(top):
        raise InputError(
            f"{value[:60]!r} leaves the server's root folder (after .. and links)", field=name
        )
    return path


def check_keys(d, path, names, required=()):
    """``d`` is a mapping whose keys are in ``names`` and include ``required``."""
    if not isinstance(d, Mapping):
        where = "" if path else " at the top level"
        raise InputError(
            f"expected a mapping{where} with keys {', '.join(names)}; got {describe(d)}",
            field=path or None,
        )
    for key in d:
        if key not in names:
            close = difflib.get_close_matches(str(key), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise InputError(
                f"unknown key {str(key)!r}{hint}; expected one of {', '.join(names)}",
                field=join(path, str(key)),
            )
    for key in required:
        if key not in d:
            raise InputError("missing; this field is required", field=join(path, key))


def is_required(f: dataclasses.Field) -> bool:
    """True when the dataclass field has no default."""
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def spec(value, name, cls):
    """An instance of the spec dataclass ``cls``, built from a mapping when needed."""
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        return cls.from_dict(value, name)
    raise InputError(f"expected a mapping, got {describe(value)}", field=name)


def specs(values, name, cls) -> tuple:
    """A tuple of ``cls`` instances from a list of mappings (``None`` is empty)."""
    items = sequence(values, name)
    return tuple(spec(v, f"{name}[{i}]", cls) for i, v in enumerate(items))


def plain(value):
    """Plain YAML/JSON data (lists, floats, str, dicts) of a spec value."""
    if hasattr(value, "to_dict"):
        return value.to_dict()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.integer, np.floating)):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, _SEQ):
        return [plain(v) for v in value]
    return value


def world_from_dict(d, base_dir: Path, cls, root=None):
    """Build a ``WorldSpec`` from YAML data, anchoring its file paths at ``base_dir``.

    ``root``: every file path must stay inside this folder (see :func:`confined`).
    """
    if isinstance(d, Mapping):
        d = dict(d)
        d["occupancy_map"] = resolve_path(
            d.get("occupancy_map"), base_dir, root, "world.occupancy_map"
        )
        if d.get("map") is not None:
            d["map"] = resolve_path(d["map"], base_dir, root, "world.map")
        if isinstance(d.get("rosbag"), Mapping):
            d["rosbag"] = _anchor(d["rosbag"], "path", base_dir, root, "world.rosbag.path")
        for key, file_key in (("depth_frames", "depth"), ("point_clouds", "file")):
            if isinstance(d.get(key), _SEQ):
                d[key] = [
                    _anchor(item, file_key, base_dir, root, f"world.{key}[{i}].{file_key}")
                    for i, item in enumerate(d[key])
                ]
        if d["occupancy_map"] is None:
            d.pop("occupancy_map")
    return cls.from_dict(d, "world")


def _anchor(item, key, base_dir, root=None, name=None):
    if isinstance(item, Mapping) and key in item:
        item = dict(item)
        item[key] = resolve_path(item[key], base_dir, root, name)
    return item


def is_model_name(robot) -> bool:
    """True when ``robot`` is a model name (letters, digits, ``_``, ``-``), not a path."""
    return isinstance(robot, str) and bool(_NAME_RE.match(robot))


def resolve_robot(robot, base_dir, as_name=False):
    """The model YAML of ``robot`` (a name under ``models_dir()`` or a path).

    Returns the :class:`Path`; with ``as_name`` the name itself for a model name and
    the absolute path text for a path.
    """
    if not isinstance(robot, str) or not robot.strip():
        raise InputError(
            f"expected a model name or a model YAML path, got {describe(robot)}", field="robot"
        )
    if _NAME_RE.match(robot):
        path = models_dir() / f"{robot}.yaml"
        if not path.is_file():
            names = sorted(p.stem for p in models_dir().glob("*.yaml"))
            raise InputError(
                f"unknown robot model {robot!r} ({path} not found); expected one "
                f"of {names} or a path to a model YAML",
                field="robot",
            )
        return robot if as_name else path
    path = existing_file(resolve_path(robot, base_dir), "robot")
    return str(path) if as_name else path


_LIMITS_CACHE: dict = {}


def arm_joint_limits(model_path) -> tuple[np.ndarray, np.ndarray]:
    """Arm joint limits ``(lower (6,), upper (6,))`` in rad from a model YAML.

    Read from ``joints: {ulm_qi: {lower, upper}}`` (or a list of ``{name, lower,
    upper}``); joints the file does not give fall back to Table 2.1.
    """
    path = Path(model_path)
    key = (str(path), path.stat().st_mtime_ns if path.exists() else None)
    if key not in _LIMITS_CACHE:
        _LIMITS_CACHE[key] = _read_arm_limits(path)
    lo, hi = _LIMITS_CACHE[key]
    return lo.copy(), hi.copy()


def _has_numbers(d, *keys) -> bool:
    return all(isinstance(d.get(k), _NUMBER) and not isinstance(d.get(k), bool) for k in keys)


def _read_arm_limits(path: Path):
    lo = np.radians([a for a, _ in TABLE_2_1_DEG]).astype(float)
    hi = np.radians([b for _, b in TABLE_2_1_DEG]).astype(float)
    joints = read_yaml(path, what="robot model").get("joints") if path.exists() else None
    if isinstance(joints, _SEQ):
        joints = {j.get("name"): j for j in joints if isinstance(j, Mapping)}
    if not isinstance(joints, Mapping):
        log.debug("%s: no joints section; using Table 2.1 arm limits", path)
        return lo, hi
    for i, name in enumerate(ARM_JOINTS):
        j = joints.get(name)
        if isinstance(j, Mapping) and _has_numbers(j, "lower", "upper"):
            lo[i], hi[i] = float(j["lower"]), float(j["upper"])
    return lo, hi


class Spec:
    """Mixin: value equality through :meth:`to_dict` and a ``replace`` helper."""

    def __eq__(self, other):
        return type(self) is type(other) and self.to_dict() == other.to_dict()

    def __hash__(self):
        return hash(repr(self.to_dict()))

    def replace(self, **changes):
        """Return a validated copy with some fields changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain data (lists, floats, str) as in the YAML file."""
        return {f.name: plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d, path: str = ""):
        """Build from a mapping as read from YAML; ``path`` prefixes error fields."""
        names = [f.name for f in dataclasses.fields(cls)]
        required = [f.name for f in dataclasses.fields(cls) if is_required(f)]
        check_keys(d, path, names, required)
        with prefixed(path):
            return cls(**dict(d))


def setattr_frozen(obj, name, value):
    """Set a field of a frozen dataclass (inside ``__post_init__``)."""
    object.__setattr__(obj, name, value)
