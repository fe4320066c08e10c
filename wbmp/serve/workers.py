"""The planner processes of ``wbmp serve`` (the child side).

Each worker is one process holding one :class:`wbmp.planning.Planner`, built
once, whose world cache keeps the worlds of recent map sources (as batch mode,
:mod:`wbmp.batch`). It reads jobs from its end of a pipe and answers each with
one reply. Only bytes cross the pipe: a job is a JSON header and the raw
request body, a reply is JSON (no pickles of request data).

Reply (a JSON object): ``code`` (HTTP status), and ``solution`` (the solution
JSON text, §4) or ``error`` (one line), ``plan_s`` (the ``plan`` call, s),
plus ``commands`` / ``problem`` for the page's ``view`` jobs.
"""

from __future__ import annotations

import json
import logging
import os
import signal
import time
import traceback

from wbmp.errors import InputError

log = logging.getLogger("wbmp")

#: test-only: a worker whose environment names this variable exits (as if killed) when a
#: problem of that name is planned; set on the server's command line, never by a request
DIE_ON_ENV = "WBMP_SERVE_TEST_DIE_ON"


def worker_main(conn, root: str, time_limit_cap: float) -> None:
    """Entry point of a worker process: build the planner, then serve jobs until EOF.

    Parameters
    ----------
    conn : multiprocessing.connection.Connection
        This worker's end of the pipe (bytes only).
    root : str
        Folder that request paths are confined to.
    time_limit_cap : float
        Largest planning time limit, s.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C stops the server, which stops us
    from wbmp.planning import Planner

    planner = Planner()
    state = {"planner": planner, "root": root, "cap": float(time_limit_cap)}
    conn.send_bytes(json.dumps({"ready": True, "pid": os.getpid()}).encode())
    while True:
        try:
            header = json.loads(conn.recv_bytes())
            body = conn.recv_bytes()
        except (EOFError, OSError):
            return
        conn.send_bytes(json.dumps(handle(state, header, body)).encode())


def handle(state: dict, header: dict, body: bytes) -> dict:
    """One job -> its reply; bad input is a 400 reply, a bug a 500 reply (the worker lives on)."""
    kind = header.get("kind")
    try:
        if kind == "plan":
            return plan_job(state, body, header.get("content_type"))
        if kind == "view":
            from wbmp.serve.scene import view_job

            return view_job(state, body)
        return {"code": 400, "error": f"unknown job kind {kind!r}"}
    except InputError as exc:
        return {"code": 400, "error": str(exc)}
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        return {"code": 400, "error": f"{exc.filename}: {exc.strerror}"}
    except Exception as exc:  # a planner bug must not take the service down
        log.error("wbmp serve: %s job failed:\n%s", kind, traceback.format_exc())
        return {"code": 500, "error": f"internal error: {type(exc).__name__}: {exc}"[:300]}


def plan_with(state: dict, problem):
    """``(solution, seconds)``: ``problem`` planned by this worker's planner."""
    die_on = os.environ.get(DIE_ON_ENV)
    if die_on and problem.name == die_on:
        os._exit(17)
    t0 = time.perf_counter()
    sol = state["planner"].plan(problem)
    return sol, time.perf_counter() - t0


def plan_job(state: dict, body: bytes, content_type: str | None) -> dict:
    """``POST /v1/plan``: the solution JSON of the problem in ``body``."""
    from wbmp.serve.request import problem_from_body

    problem = problem_from_body(body, content_type, state["root"], state["cap"])
    sol, dt = plan_with(state, problem)
    return {"code": 200, "solution": sol.to_json(), "plan_s": dt, "status": sol.status}
