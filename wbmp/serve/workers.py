"""The planner processes of ``wbmp serve`` (the child side).

Each worker is one process holding one :class:`wbmp.planning.Planner`, built
once, whose world cache keeps the worlds of recent map sources (as batch mode,
:mod:`wbmp.batch`). It reads jobs from its end of a socket pair and answers each
with one reply, in frames (:mod:`wbmp.serve.frames`). Only bytes cross: a job is
a JSON header and the raw request body, a reply is JSON (no pickles of request data).

A reply is one frame: a JSON object (``code``: the HTTP status; ``error``: one
line; for a plan ``parse_s``, ``plan_s`` and ``encode_s``: reading the problem, the
``plan`` call and writing the solution JSON, wall s, with ``*_cpu_s`` twins in CPU s
of this process; ``job_s`` / ``job_cpu_s``: the whole job) and the answer's body (the
solution JSON of §4, or the page's view JSON; empty on error), sent in one write.
"""

from __future__ import annotations

import gc
import json
import logging
import os
import signal
import time
import traceback

from wbmp.errors import InputError
from wbmp.planning import Planner
from wbmp.serve.encode import solution_bytes
from wbmp.serve.frames import pack, recv_blocking
from wbmp.serve.request import problem_from_body
from wbmp.serve.scene import view_job

log = logging.getLogger("wbmp")

#: test-only: a worker whose environment names this variable exits (as if killed) when a
#: problem of that name is planned; set on the server's command line, never by a request
DIE_ON_ENV = "WBMP_SERVE_TEST_DIE_ON"


def worker_main(sock, root: str, time_limit_cap: float) -> None:
    """Entry point of a worker process: build the planner, then serve jobs until EOF.

    Parameters
    ----------
    sock : socket.socket
        This worker's end of the socket pair (blocking).
    root : str
        Folder that request paths are confined to.
    time_limit_cap : float
        Largest planning time limit, s.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C stops the server, which stops us
    sock.setblocking(True)

    planner = Planner()
    # the imported modules and the planner live as long as the process: out of the
    # collector's sight, a full collection scans only what requests made (~1,500
    # objects, not ~65,000: one such pause of ~40 ms CPU every ~150 requests is gone)
    gc.collect()
    gc.freeze()
    state = {"planner": planner, "root": root, "cap": float(time_limit_cap)}
    sock.sendall(pack(json.dumps({"ready": True, "pid": os.getpid()}).encode()))
    while True:
        try:
            head, body = recv_blocking(sock)
        except (EOFError, OSError):
            return
        header = json.loads(head)
        t0, c0 = time.perf_counter(), time.process_time()
        meta, payload = handle(state, header, body)
        meta["job_s"], meta["job_cpu_s"] = time.perf_counter() - t0, time.process_time() - c0
        sock.sendall(pack(json.dumps(meta).encode(), payload))


def handle(state: dict, header: dict, body: bytes) -> tuple[dict, bytes]:
    """One job -> ``(reply, payload)``: bad input is a 400 reply, a bug a 500 reply (the
    worker lives on); the payload (the answer's body) is empty then."""
    kind = header.get("kind")
    try:
        if kind == "plan":
            return plan_job(state, body, header.get("content_type"))
        if kind == "view":
            reply = view_job(state, body, plan_with)
            return {"code": 200}, json.dumps(reply).encode()
        return {"code": 400, "error": f"unknown job kind {kind!r}"}, b""
    except InputError as exc:
        return {"code": 400, "error": str(exc)}, b""
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        return {"code": 400, "error": f"{exc.filename}: {exc.strerror}"}, b""
    except Exception as exc:  # a planner bug must not take the service down
        log.error("wbmp serve: %s job failed:\n%s", kind, traceback.format_exc())
        return {"code": 500, "error": f"internal error: {type(exc).__name__}: {exc}"[:300]}, b""


def plan_with(state: dict, problem):
    """``(solution, seconds)``: ``problem`` planned by this worker's planner."""
    die_on = os.environ.get(DIE_ON_ENV)
    if die_on and problem.name == die_on:
        os._exit(17)
    t0, c0 = time.perf_counter(), time.process_time()
    sol = state["planner"].plan(problem)
    state["plan_cpu_s"] = time.process_time() - c0
    return sol, time.perf_counter() - t0


def plan_job(state: dict, body: bytes, content_type: str | None) -> tuple[dict, bytes]:
    """``POST /v1/plan``: the solution JSON (compact) of the problem in ``body``, and the
    wall / CPU seconds of each stage (parse, plan, encode)."""
    t0, c0 = time.perf_counter(), time.process_time()
    problem = problem_from_body(body, content_type, state["root"], state["cap"])
    t1, c1 = time.perf_counter(), time.process_time()
    sol, dt = plan_with(state, problem)
    t2, c2 = time.perf_counter(), time.process_time()
    payload = solution_bytes(sol)
    t3, c3 = time.perf_counter(), time.process_time()
    meta = {
        "code": 200,
        "status": sol.status,
        "parse_s": t1 - t0,
        "parse_cpu_s": c1 - c0,
        "plan_s": dt,
        "plan_cpu_s": state["plan_cpu_s"],
        "encode_s": t3 - t2,
        "encode_cpu_s": c3 - c2,
    }
    return meta, payload
