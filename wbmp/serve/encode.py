"""The solution JSON of a served plan, fast: :func:`solution_bytes`.

``Solution.to_json`` writes every float with Python's ``repr`` (the shortest text
that reads back as the same double); for the ~11,000 floats of a typical answer
(``trajectory.q/qd/qdd`` and ``path.q``, (N, 9) each) that costs ~6 ms of CPU,
most of a served request's overhead. ``orjson`` writes the same document
(:meth:`wbmp.solution.Solution.to_dict`, keys in the same order) with the same
shortest round-trip floats in ~0.5 ms: every number reads back as the same
double, so the content and precision are those of ``wbmp solve -o``. Only the
text differs in spacing (no blank after ``,`` and ``:``) and in how some
exponents are spelt (``1e-05`` is written ``0.00001``).

Without ``orjson`` installed, or when an array holds a non-finite number (which
``to_json`` refuses and ``orjson`` would write as ``null``), the answer is
``to_json(indent=None)`` itself.
"""

from __future__ import annotations

import numpy as np

try:  # the serve extra installs it; the stdlib encoder is the fallback
    import orjson
except ImportError:  # pragma: no cover - depends on the installation
    orjson = None


def _finite(sol) -> bool:
    """Every number of the solution's arrays is finite (``to_json`` refuses the others)."""
    tr, cmd, ee = sol.trajectory, sol.trajectory.base_cmd, sol.end_effector
    arrays = [tr.t, tr.q, tr.qd, tr.qdd, cmd.v, cmd.omega, cmd.wheel_left, cmd.wheel_right]
    arrays += [sol.path.s, sol.path.q, *(a for a in (ee.target, ee.reached) if a is not None)]
    return all(bool(np.isfinite(np.asarray(a, dtype=float)).all()) for a in arrays)


def solution_bytes(sol) -> bytes:
    """The solution JSON (docs/design.md §4) of ``sol`` as compact UTF-8 bytes.

    Parameters
    ----------
    sol : wbmp.solution.Solution

    Returns
    -------
    bytes
        A document that parses to the same data as ``sol.to_json(indent=None)``.
    """
    if orjson is None or not _finite(sol):
        return sol.to_json(indent=None).encode()
    return orjson.dumps(sol.to_dict())
