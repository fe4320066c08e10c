"""The HTTP API of ``wbmp serve`` (FastAPI): docs/design.md §4.4.

- ``POST /v1/plan``: a problem (YAML or JSON body) -> its solution JSON (§4), 200 for
  any planning outcome; 400 ``{"error": ...}`` for bad input, 413 for a body over
  the limit, 429 when the queue is full, 500 when the worker died (it is replaced).
- ``GET /v1/health``: ``{"status": "ok", "workers": W, "queued": n}``.
- Answers of a worker carry ``X-Wbmp-Plan-Seconds`` (the ``plan`` call, wall s),
  ``X-Wbmp-Job-Seconds`` (the worker's whole job: parse, plan, serialise) and their
  ``-CPU-Seconds`` twins (CPU time of the worker process), and a ``Server-Timing``
  header (W3C Server Timing, ms; shown by a browser's developer tools) that splits
  the server's time: ``read`` (the body), ``queue`` (waiting for a free planner),
  ``parse``, ``plan``, ``encode`` (in the planner), ``transfer`` (to the planner and
  back) and ``app`` (all of it, from the request's arrival in the handler).
- ``GET /``: the page (:mod:`wbmp.serve.page`) and what it calls: ``GET /v1/problems``,
  ``POST /v1/view``, ``GET /static/meshcat.js``.
"""

from __future__ import annotations

import contextlib
import logging
import time

from fastapi import FastAPI, Request
from fastapi.responses import HTMLResponse, JSONResponse, Response

from wbmp.serve.page import page_html
from wbmp.serve.pool import QueueFull, WorkerDied, WorkerPool
from wbmp.serve.scene import bundled_problems
from wbmp.viz.static import viewer_bundle

log = logging.getLogger("wbmp")


class BodyTooLarge(Exception):
    """The request body is over ``max_body`` bytes."""


async def read_body(request: Request, limit: int) -> bytes:
    """The request body, at most ``limit`` bytes (BodyTooLarge beyond; read no further)."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > limit:
        raise BodyTooLarge()
    chunks, size = [], 0
    async for chunk in request.stream():
        size += len(chunk)
        if size > limit:
            raise BodyTooLarge()
        chunks.append(chunk)
    return b"".join(chunks)


def _error(code: int, message: str) -> JSONResponse:
    return JSONResponse({"error": message}, status_code=code)


#: Server-Timing metrics: (name, the reply's key in s, description)
_STAGES = (
    ("read", "read_s", "request body"),
    ("queue", "queue_s", "wait for a planner"),
    ("parse", "parse_s", "problem"),
    ("plan", "plan_s", "planner"),
    ("encode", "encode_s", "solution JSON"),
    ("transfer", "transfer_s", "to the planner and back"),
    ("app", "app_s", "whole request in the server"),
)


def server_timing(reply: dict) -> str:
    """The ``Server-Timing`` header value (durations in ms) of a worker's reply."""
    return ", ".join(
        f'{name};dur={1e3 * reply[key]:.2f};desc="{desc}"'
        for name, key, desc in _STAGES
        if key in reply
    )


def _worker_headers(meta: dict) -> dict:
    headers = {
        "X-Wbmp-Job-Seconds": f"{meta['job_s']:.4f}",
        "X-Wbmp-Job-CPU-Seconds": f"{meta['job_cpu_s']:.4f}",
        "Server-Timing": server_timing(meta),
    }
    if "plan_s" in meta:
        headers["X-Wbmp-Plan-Seconds"] = f"{meta['plan_s']:.4f}"
        headers["X-Wbmp-Plan-CPU-Seconds"] = f"{meta['plan_cpu_s']:.4f}"
    return headers


def create_app(options, pool: WorkerPool | None = None, on_ready=None) -> FastAPI:
    """The FastAPI application of ``wbmp serve``.

    Parameters
    ----------
    options : wbmp.serve.limits.ServeOptions
    pool : WorkerPool, optional
        Started with the application (and stopped with it); one is made when None.
    on_ready : callable(), optional
        Called once every planner process is ready.
    """
    pool = pool or WorkerPool(options)

    @contextlib.asynccontextmanager
    async def lifespan(app):
        await pool.start()
        if on_ready is not None:
            on_ready()
        try:
            yield
        finally:
            await pool.stop()

    app = FastAPI(
        title="wbmp serve", lifespan=lifespan, docs_url=None, redoc_url=None, openapi_url=None
    )
    app.state.pool = pool

    async def run_job(request: Request, kind: str) -> Response:
        t0 = time.perf_counter()
        try:
            body = await read_body(request, options.max_body)
        except BodyTooLarge:
            return _error(
                413, f"the request body is over the server's limit of {options.max_body} bytes"
            )
        read_s = time.perf_counter() - t0
        try:
            reply = await pool.submit(kind, body, content_type=request.headers.get("content-type"))
        except QueueFull:
            return _error(
                429, f"every planner is busy and {options.queue} requests wait; try again later"
            )
        except WorkerDied as exc:
            return _error(500, f"{exc}; it has been replaced, send the request again")
        meta, payload = reply
        if meta["code"] != 200:
            return _error(meta["code"], meta["error"])
        meta["read_s"], meta["app_s"] = read_s, time.perf_counter() - t0
        return Response(payload, media_type="application/json", headers=_worker_headers(meta))

    @app.post("/v1/plan")
    async def plan(request: Request) -> Response:
        return await run_job(request, "plan")

    @app.post("/v1/view")
    async def view(request: Request) -> Response:
        return await run_job(request, "view")

    @app.get("/v1/health")
    async def health() -> dict:
        return {"status": "ok", "workers": options.workers, "queued": pool.queued}

    @app.get("/v1/problems")
    async def problems() -> dict:
        return {"problems": bundled_problems()}

    @app.get("/", response_class=HTMLResponse)
    async def page() -> HTMLResponse:
        return HTMLResponse(page_html())

    @app.get("/static/meshcat.js")
    async def meshcat_js() -> Response:
        return Response(
            viewer_bundle(),
            media_type="application/javascript",
            headers={"Cache-Control": "max-age=3600"},
        )

    return app
