"""Read a solution (docs/design.md §4) or run (§4.1) document into arrays, checking its shapes."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from wbmp.errors import InputError
from wbmp.robot.robot import JOINT_NAMES

#: the joint order of every trajectory (docs/design.md §2)
JOINTS = JOINT_NAMES


@dataclass(frozen=True)
class Motion:
    """A document's claim: its status and its sampled motion.

    Attributes
    ----------
    status : str
    is_run : bool
        The document has ``replans`` (a run, §4.1).
    t : ndarray (N,)
    q, qd : ndarray (N, 9)
    qdd : ndarray (N, 9) or None
    wheels : ndarray (N, 2) or None
        Commanded wheel speeds (left, right), rad/s.
    replan_times : tuple of float
        ``replans[].t``, s.
    """

    status: str
    is_run: bool
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray | None
    wheels: np.ndarray | None
    replan_times: tuple = ()


def _array(value, field, file, shape):
    """``value`` as a float array of ``shape`` (None entries: any size, same for all)."""
    try:
        a = np.asarray(value, float)
    except (TypeError, ValueError):
        raise InputError(
            f"expected numbers of shape {_fmt(shape)}", file=file, field=field
        ) from None
    if a.ndim != len(shape) or any(s is not None and a.shape[i] != s for i, s in enumerate(shape)):
        raise InputError(
            f"expected an array of shape {_fmt(shape)}, got shape {a.shape}", file=file, field=field
        )
    if not np.all(np.isfinite(a)):
        raise InputError("expected finite numbers (found null, nan or inf)", file=file, field=field)
    return a


def _fmt(shape):
    return "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"


def read_motion(doc, file=None) -> Motion:
    """The :class:`Motion` of a parsed JSON document; :class:`InputError` naming ``file``
    and the field on a wrong shape."""
    if not isinstance(doc, Mapping):
        raise InputError(f"expected a JSON object, got {type(doc).__name__}", file=file)
    status = doc.get("status")
    if not isinstance(status, str) or not status:
        raise InputError("expected a status (text)", file=file, field="status")
    names = doc.get("joint_names")
    if names is not None and tuple(names) != JOINTS:
        raise InputError(f"expected {list(JOINTS)}, got {names}", file=file, field="joint_names")
    replans = doc.get("replans")
    is_run = replans is not None
    times = ()
    if is_run:
        if not isinstance(replans, list):
            raise InputError("expected a list", file=file, field="replans")
        for i, r in enumerate(replans):
            if not isinstance(r, Mapping) or not isinstance(r.get("t"), (int, float)):
                raise InputError("expected {t: s, ...}", file=file, field=f"replans[{i}].t")
        times = tuple(float(r["t"]) for r in replans)
    tr = doc.get("trajectory")
    if tr is None:
        tr = {}
    if not isinstance(tr, Mapping):
        raise InputError("expected an object", file=file, field="trajectory")
    t = _array(tr.get("t", []), "trajectory.t", file, (None,))
    n = len(t)
    if n == 0:
        empty = np.zeros((0, 9))
        return Motion(status, is_run, t, empty, empty, None, None, times)
    q = _array(tr.get("q"), "trajectory.q", file, (n, 9))
    qd = _array(tr.get("qd"), "trajectory.qd", file, (n, 9))
    qdd = tr.get("qdd")
    qdd = None if qdd is None or len(qdd) == 0 else _array(qdd, "trajectory.qdd", file, (n, 9))
    wheels = None
    cmd = tr.get("base_cmd")
    if isinstance(cmd, Mapping) and cmd.get("wheel_left") is not None:
        left = _array(cmd.get("wheel_left"), "trajectory.base_cmd.wheel_left", file, (n,))
        right = _array(cmd.get("wheel_right"), "trajectory.base_cmd.wheel_right", file, (n,))
        wheels = np.stack([left, right], axis=1)
    return Motion(status, is_run, t, q, qd, qdd, wheels, times)
