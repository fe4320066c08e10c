"""Exceptions raised by wbmp.

Bad user input raises :class:`InputError`, which always names the file (when
there is one), the field path and what was expected. The CLI turns it into one
line on stderr and exit code 2. Planning failures are *not* exceptions: they are
a ``status`` in the :class:`wbmp.solution.Solution`.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping


class WbmpError(Exception):
    """Base class of every wbmp exception."""


class InputError(WbmpError, ValueError):
    """A problem, model or data file (or a Python argument) is invalid.

    Parameters
    ----------
    message : str
        What was expected and what was found, e.g. ``"expected 3 numbers, got 2"``.
    file : str or path-like, optional
        The file being read.
    field : str, optional
        Dotted field path, e.g. ``"world.obstacles[3].size"``.
    """

    def __init__(self, message: str, file=None, field: str | None = None):
        self.message = str(message)
        self.file = None if file is None else str(file)
        self.field = field
        super().__init__(self.__str__())

    def __str__(self) -> str:
        parts = [p for p in (self.file, self.field) if p]
        prefix = ": ".join(parts)
        return f"{prefix}: {self.message}" if prefix else self.message


#: optional module -> (extra that installs it, what needs it)
OPTIONAL = {
    "ompl": ("bench", "the ompl and sequential baselines"),
    "distributed": ("dask", "--executor dask"),
    "dask": ("dask", "--executor dask"),
    "IPython": ("dev", "notebook views (wbmp.viz.show)"),
}


class MissingDependency(InputError):
    """An optional package that a requested feature needs is not installed.

    Parameters
    ----------
    module : str
        The module that failed to import, e.g. ``"ompl"``.
    extra : str
        The extra of wbmp that installs it, e.g. ``"bench"``.
    purpose : str, optional
        What needs it (plural verb), e.g. ``"the ompl and sequential baselines"``.
    """

    def __init__(self, module: str, extra: str, purpose: str | None = None):
        self.module, self.extra, self.purpose = str(module), str(extra), purpose
        why = f" ({purpose} need it)" if purpose else ""
        super().__init__(
            f"the optional package '{module}' is not installed{why}; install it with: "
            f'pip install "wbmp[{extra}]" (from a clone: pip install -e ".[{extra}]")'
        )

    def __reduce__(self):  # picklable across process and Dask boundaries
        return (MissingDependency, (self.module, self.extra, self.purpose))


def require(module: str, extra: str | None = None, purpose: str | None = None):
    """Import and return ``module``, or raise :class:`MissingDependency` naming the extra.

    Parameters
    ----------
    module : str
        Dotted module name; its top-level package is looked up in :data:`OPTIONAL`
        when ``extra`` / ``purpose`` are not given.
    extra, purpose : str, optional

    Raises
    ------
    MissingDependency
        When the import fails (the package is absent or hidden).
    """

    top = module.split(".")[0]
    known_extra, known_purpose = OPTIONAL.get(top, ("dev", None))
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependency(top, extra or known_extra, purpose or known_purpose) from exc


def describe(value) -> str:
    """Short words for a wrong value in an error message."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, str):
        return f"text {value[:40]!r}" + ("..." if len(value) > 40 else "")
    if isinstance(value, Mapping):
        return f"a mapping with keys {[str(k) for k in list(value)[:6]]}"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} items"
    text = repr(value)
    return text if len(text) <= 40 else text[:40] + "..."
