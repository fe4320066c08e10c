"""Exceptions raised by wbmp.

Bad user input raises :class:`InputError`, which always names the file (when
there is one), the field path and what was expected. The CLI turns it into one
line on stderr and exit code 2. Planning failures are *not* exceptions: they are
a ``status`` in the :class:`wbmp.solution.Solution`.
"""

from __future__ import annotations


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
