"""``wbmp serve``: warm planners behind HTTP (docs/design.md §4.4), see :mod:`wbmp.serve`.

Listens on 127.0.0.1 unless ``--host`` says otherwise; prints the URL once
every planner process is ready; runs until Ctrl-C. Needs the ``serve`` extra
(``pip install "wbmp[serve]"``: fastapi, uvicorn).
"""

from __future__ import annotations

import dataclasses
import socket
import sys
from pathlib import Path

from wbmp.errors import InputError, require

NAME = "serve"
HELP = "serve warm planners over HTTP (POST /v1/plan) with a page at / (127.0.0.1 by default)"

_PURPOSE = "wbmp serve and its page"


def add_arguments(parser) -> None:
    """Register the options of ``wbmp serve``."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.serve.limits import DEFAULT_PORT, ServeOptions

    d = ServeOptions.__dataclass_fields__
    parser.add_argument(
        "--host",
        default=d["host"].default,
        help="interface to listen on (default 127.0.0.1: this machine only; "
        "0.0.0.0 opens it to the network)",
    )
    parser.add_argument(
        "--port",
        type=int,
        default=DEFAULT_PORT,
        help=f"TCP port (default {DEFAULT_PORT}; 0: any free port)",
    )
    parser.add_argument(
        "--workers", type=int, default=d["workers"].default, help="planner processes (default 1)"
    )
    parser.add_argument(
        "--root",
        type=Path,
        default=None,
        help="folder that paths in posted problems resolve in; nothing "
        "outside it is read (default: the current folder)",
    )
    parser.add_argument(
        "--time-limit-cap",
        type=float,
        default=d["time_limit_cap"].default,
        help="largest planning time limit a request gets, s (default 30)",
    )
    parser.add_argument(
        "--max-body",
        type=int,
        default=d["max_body"].default,
        help="largest request body, bytes (default 1 MiB)",
    )
    parser.add_argument(
        "--queue",
        type=int,
        default=d["queue"].default,
        help="requests that may wait for a busy planner (default 16)",
    )


def options_from_args(args):
    """The :class:`wbmp.serve.limits.ServeOptions` of the command line."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.serve.limits import ServeOptions

    kw = {
        "host": args.host,
        "port": args.port,
        "workers": args.workers,
        "time_limit_cap": args.time_limit_cap,
        "max_body": args.max_body,
        "queue": args.queue,
    }
    if args.root is not None:
        kw["root"] = args.root
    return ServeOptions(**kw)


def bind(host: str, port: int) -> socket.socket:
    """A listening TCP socket on ``host:port`` (InputError naming the flag when it fails)."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise InputError(f"cannot resolve {host!r}: {exc.strerror}", field="--host") from None
    family, _, _, _, addr = infos[0]
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(addr)
    except OSError as exc:
        sock.close()
        raise InputError(
            f"cannot listen on {host}:{port}: {exc.strerror}", field="--port"
        ) from None
    sock.listen(2048)
    sock.set_inheritable(True)
    return sock


def run(args) -> int:
    """Start the planners and the HTTP server; returns the exit code after Ctrl-C."""
    require("fastapi", "serve", _PURPOSE)
    uvicorn = require("uvicorn", "serve", _PURPOSE)

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.serve.app import create_app

    options = options_from_args(args)
    sock = bind(options.host, options.port)
    options = dataclasses.replace(options, port=sock.getsockname()[1])
    quiet = getattr(args, "quiet", False)

    def ready():
        print(
            f"wbmp serve: listening on {options.url} ({options.workers} planner process"
            f"{'es' if options.workers != 1 else ''}, root {options.root}); Ctrl-C stops it",
            file=sys.stderr,
            flush=True,
        )

    app = create_app(options, on_ready=ready)
    level = "warning" if quiet or not getattr(args, "debug", False) else "info"
    config = uvicorn.Config(
        app, log_level=level, access_log=getattr(args, "debug", False), timeout_graceful_shutdown=5
    )
    if not quiet:
        print(
            f"wbmp serve: starting {options.workers} planner process"
            f"{'es' if options.workers != 1 else ''} ...",
            file=sys.stderr,
            flush=True,
        )
    uvicorn.Server(config).run(sockets=[sock])
    return 0
