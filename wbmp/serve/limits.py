"""The limits of ``wbmp serve``: :class:`ServeOptions`, validated once at start-up.

Safe by default (docs/design.md §4.4): it listens on 127.0.0.1, problem files are
confined to ``root``, a problem's ``time_limit`` is capped, request bodies are
bounded and at most ``queue`` requests wait for a planner.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from wbmp.errors import InputError

#: default port of ``wbmp serve``
DEFAULT_PORT = 8765


@dataclass(frozen=True)
class ServeOptions:
    """Options of the planning service.

    Attributes
    ----------
    host : str
        Interface to listen on; ``127.0.0.1`` (this machine only) unless told otherwise.
    port : int
        TCP port, 0..65535 (0: any free port, printed at start-up).
    workers : int
        Warm planner processes, >= 1.
    root : Path
        Folder that relative paths in a request's problem resolve in; nothing outside
        it is read (absolute, ``..`` and symbolic links out are bad input).
    time_limit_cap : float
        Largest planning ``time_limit`` a request gets, s (> 0); larger ones are cut.
    max_body : int
        Largest request body, bytes (> 0); more is answered with 413.
    queue : int
        Requests that may wait for a free planner, >= 0; one more is answered with 429.
    request_timeout : float or None
        Wall time a worker may spend on one request, s; beyond it the worker is killed,
        replaced and the request answered with 500. None: ``2 * time_limit_cap + 30``.
    """

    host: str = "127.0.0.1"
    port: int = DEFAULT_PORT
    workers: int = 1
    root: Path = field(default_factory=Path.cwd)
    time_limit_cap: float = 30.0
    max_body: int = 1 << 20
    queue: int = 16
    request_timeout: float | None = None

    def __post_init__(self):
        if not isinstance(self.host, str) or not self.host:
            raise InputError(f"expected a host name or address, got {self.host!r}", field="--host")
        _int_at_least(self.port, 0, "--port", 65535)
        _int_at_least(self.workers, 1, "--workers")
        _int_at_least(self.max_body, 1, "--max-body")
        _int_at_least(self.queue, 0, "--queue")
        if not self.time_limit_cap > 0:
            raise InputError(
                f"expected a positive number, got {self.time_limit_cap}", field="--time-limit-cap"
            )
        root = Path(self.root).expanduser()
        if not root.is_dir():
            raise InputError(f"not a folder: {root}", field="--root")
        object.__setattr__(self, "root", root.resolve())
        if self.request_timeout is not None and not self.request_timeout > 0:
            raise InputError(
                f"expected a positive number, got {self.request_timeout}", field="request_timeout"
            )

    @property
    def timeout_s(self) -> float:
        """Wall time a worker may spend on one request, s."""
        if self.request_timeout is not None:
            return float(self.request_timeout)
        return 2.0 * self.time_limit_cap + 30.0

    @property
    def url(self) -> str:
        """``http://host:port`` (a wildcard host is shown as 127.0.0.1)."""
        host = "127.0.0.1" if self.host in ("0.0.0.0", "") else self.host
        host = f"[{host}]" if ":" in host else host
        return f"http://{host}:{self.port}"


def _int_at_least(value, lo: int, name: str, hi: int | None = None) -> None:
    ok = isinstance(value, int) and not isinstance(value, bool) and value >= lo
    if not ok or (hi is not None and value > hi):
        top = f"..{hi}" if hi is not None else " or more"
        raise InputError(f"expected an integer {lo}{top}, got {value!r}", field=name)


def cap_time_limit(problem, cap: float):
    """``problem`` with ``options.time_limit`` at most ``cap`` s (the same object if below)."""
    if problem.options.time_limit <= cap:
        return problem
    return problem.with_options(time_limit=float(cap))
