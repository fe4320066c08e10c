"""A client of ``wbmp serve`` (standard library only): :func:`plan`.

Examples
--------
>>> from wbmp.client import plan
>>> sol = plan("http://127.0.0.1:8765", "problems/open_room.yaml")    # doctest: +SKIP
>>> sol["status"], len(sol["trajectory"]["q"])                        # doctest: +SKIP
('solved', 316)
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from collections.abc import Mapping
from pathlib import Path

from wbmp.errors import InputError, WbmpError


class ServerError(WbmpError):
    """The server answered with an error code (429 busy, 500 a planner died, 413 too large).

    Attributes
    ----------
    status : int
        The HTTP status code.
    message : str
        The server's ``error`` text.
    """

    def __init__(self, status: int, message: str):
        self.status, self.message = int(status), str(message)
        super().__init__(f"HTTP {self.status}: {self.message}")


def _is_path(problem) -> bool:
    if isinstance(problem, os.PathLike):
        return True
    return isinstance(problem, str) and "\n" not in problem and Path(problem).is_file()


def _body(problem) -> tuple[bytes, str]:
    """``(bytes, content type)`` of a problem given as a path, a mapping or YAML text."""
    if isinstance(problem, Mapping):
        return json.dumps(problem).encode("utf-8"), "application/json"
    if _is_path(problem):
        path = Path(problem)
        kind = "application/json" if path.suffix.lower() == ".json" else "application/yaml"
        return path.read_bytes(), kind
    if isinstance(problem, str):
        return problem.encode("utf-8"), "application/yaml"
    if isinstance(problem, bytes):
        return problem, "application/yaml"
    raise TypeError(f"problem: expected a path, a mapping or YAML text, got {type(problem)}")


def plan(url: str, problem, timeout: float = 120.0) -> dict:
    """Plan ``problem`` on the server at ``url``; the solution (docs/design.md §4) as a dict.

    Parameters
    ----------
    url : str
        The server, e.g. ``"http://127.0.0.1:8765"`` (``/v1/plan`` is appended).
    problem : str, path-like, mapping or bytes
        A problem file (a path-like, or a one-line text naming an existing file; read
        here and sent as its text, so relative paths inside it resolve in the server's
        ``--root``, not next to the file), a problem mapping, or YAML text.
    timeout : float
        Seconds to wait for the answer.

    Returns
    -------
    dict
        The solution; ``status`` says whether and why not it was solved.

    Raises
    ------
    InputError
        The server found the problem invalid (400); the message is what ``wbmp solve``
        prints for it.
    ServerError
        Any other error status (413, 429, 500).
    """
    body, kind = _body(problem)
    endpoint = url.rstrip("/") + "/v1/plan"
    req = urllib.request.Request(endpoint, data=body, method="POST", headers={"Content-Type": kind})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            return json.loads(resp.read())
    except urllib.error.HTTPError as exc:
        try:
            message = json.loads(exc.read()).get("error", exc.reason)
        except (ValueError, AttributeError):
            message = str(exc.reason)
        if exc.code == 400:
            raise InputError(message) from None
        raise ServerError(exc.code, message) from None
