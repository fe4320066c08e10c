"""The server side of the planner processes: :class:`WorkerPool`.

``W`` worker processes (:func:`wbmp.serve.workers.worker_main`, started with the
``spawn`` method: a clean interpreter, no state copied from the server) each
run one job at a time. Jobs wait in one bounded queue; a job that finds the
queue full is refused (:class:`QueueFull`, HTTP 429). A worker that dies while
it holds a job (killed, crashed, or over the request timeout) fails that job
with :class:`WorkerDied` (HTTP 500) and is replaced; a job that never reached
a worker (it died idle) is handed to the replacement.
"""

from __future__ import annotations

import asyncio
import json
import logging
import multiprocessing
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from wbmp.serve.workers import worker_main

log = logging.getLogger("wbmp")

#: seconds a new worker may take to import the planner and report ready
START_TIMEOUT = 180.0


class QueueFull(Exception):
    """Every planner is busy and the queue holds its maximum of waiting requests."""


class WorkerDied(Exception):
    """The worker planning a request died (it has been replaced)."""


class _NotDelivered(Exception):
    """The worker was already dead when the job was sent (the job is still unplanned)."""


@dataclass
class _Job:
    header: bytes
    body: bytes
    future: asyncio.Future
    queued_at: float = field(default_factory=time.perf_counter)
    dispatched_at: float | None = None


class _Worker:
    """One planner process and the server's end of its pipe."""

    def __init__(self, ctx, root: str, cap: float):
        self.conn, child = ctx.Pipe(duplex=True)
        self.proc = ctx.Process(
            target=worker_main, args=(child, root, cap), daemon=True, name="wbmp-planner"
        )
        self.proc.start()
        child.close()
        self.pid = self.proc.pid

    def wait_ready(self, timeout: float) -> None:
        """Block until the worker says it is ready (RuntimeError when it does not)."""
        if not self.conn.poll(timeout):
            self.kill()
            raise RuntimeError(f"planner process {self.pid} did not start in {timeout:.0f} s")
        try:
            json.loads(self.conn.recv_bytes())
        except (EOFError, OSError):
            raise RuntimeError(
                f"planner process {self.pid} exited at start (code {self.proc.exitcode})"
            ) from None

    def call(self, header: bytes, body: bytes, timeout: float) -> tuple[bytes, bytes]:
        """Send one job and block until its reply ``(meta JSON, payload)``; WorkerDied /
        _NotDelivered otherwise."""
        try:
            self.conn.send_bytes(header)
            self.conn.send_bytes(body)
        except (BrokenPipeError, ConnectionResetError, OSError):
            raise _NotDelivered() from None
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                self.kill()
                raise WorkerDied(f"the planner took more than {timeout:.0f} s and was stopped")
            try:
                if self.conn.poll(min(left, 1.0)):
                    return self.conn.recv_bytes(), self.conn.recv_bytes()
            except (EOFError, OSError):
                pass
            if not self.proc.is_alive():
                code = self.proc.exitcode
                raise WorkerDied(f"the planner process died (exit code {code})")

    def kill(self) -> None:
        """Stop the process now (SIGKILL) and reap it."""
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(timeout=5.0)
        self.conn.close()


class WorkerPool:
    """``workers`` planner processes behind one bounded queue (use from one event loop).

    Parameters
    ----------
    options : wbmp.serve.limits.ServeOptions
    """

    def __init__(self, options):
        self.options = options
        self._ctx = multiprocessing.get_context("spawn")
        self._workers: list[_Worker | None] = [None] * options.workers
        self._threads = ThreadPoolExecutor(
            max_workers=options.workers + 1, thread_name_prefix="wbmp-pool"
        )
        self._jobs: asyncio.Queue | None = None
        self._tasks: list[asyncio.Task] = []
        self._idle = 0
        self.restarts = 0

    def _spawn(self) -> _Worker:
        w = _Worker(self._ctx, str(self.options.root), self.options.time_limit_cap)
        w.wait_ready(START_TIMEOUT)
        return w

    async def start(self) -> None:
        """Start every worker (in parallel) and wait until all are ready."""
        loop = asyncio.get_running_loop()
        self._jobs = asyncio.Queue()
        spawned = await asyncio.gather(
            *(loop.run_in_executor(self._threads, self._spawn) for _ in self._workers)
        )
        self._workers = list(spawned)
        self._tasks = [asyncio.create_task(self._serve(i)) for i in range(len(self._workers))]
        log.info("wbmp serve: %d planner processes ready", len(self._workers))

    async def stop(self) -> None:
        """Cancel the dispatchers and kill every worker."""
        for t in self._tasks:
            t.cancel()
        for w in self._workers:
            if w is not None:
                w.kill()
        self._threads.shutdown(wait=False, cancel_futures=True)

    @property
    def queued(self) -> int:
        """Requests waiting for a planner."""
        return 0 if self._jobs is None else self._jobs.qsize()

    @property
    def pids(self) -> list[int]:
        """Process ids of the current workers."""
        return [w.pid for w in self._workers if w is not None]

    async def submit(self, kind: str, body: bytes, **header) -> tuple[dict, bytes]:
        """Run one job on the next free worker; ``(reply, payload)`` (see :mod:`workers`).

        The reply also holds ``queue_s`` (s waiting for a free worker) and ``transfer_s``
        (s from dispatch to the reply back here, less the worker's ``job_s``: the pipe
        both ways and the hand-overs between threads).

        Raises
        ------
        QueueFull
            No worker is free and ``options.queue`` jobs already wait.
        WorkerDied
            The worker died while it held the job (it has been replaced).
        """
        if self.queued >= self._idle + self.options.queue:
            raise QueueFull()
        head = json.dumps({"kind": kind, **header}).encode()
        fut = asyncio.get_running_loop().create_future()
        job = _Job(head, body, fut)
        self._jobs.put_nowait(job)
        meta, payload = await fut
        reply = json.loads(meta)
        if job.dispatched_at is not None:
            reply["queue_s"] = job.dispatched_at - job.queued_at
            held = time.perf_counter() - job.dispatched_at
            reply["transfer_s"] = max(held - reply.get("job_s", 0.0), 0.0)
        return reply, payload

    async def _serve(self, i: int) -> None:
        """Dispatcher of worker ``i``: take a job, run it there, replace the worker if it died."""
        loop = asyncio.get_running_loop()
        while True:
            self._idle += 1
            try:
                job = await self._jobs.get()
            finally:
                self._idle -= 1
            if job.future.done():  # the client went away
                continue
            job.dispatched_at = time.perf_counter()
            for attempt in range(2):
                try:
                    reply = await loop.run_in_executor(
                        self._threads,
                        self._workers[i].call,
                        job.header,
                        job.body,
                        self.options.timeout_s,
                    )
                except _NotDelivered:
                    await self._replace(i, "was found dead")
                    if attempt == 1:
                        _fail(job, WorkerDied("the planner process died before planning"))
                    continue
                except WorkerDied as exc:
                    _fail(job, exc)
                    await self._replace(i, str(exc))
                else:
                    if not job.future.done():
                        job.future.set_result(reply)
                break

    async def _replace(self, i: int, why: str) -> None:
        loop = asyncio.get_running_loop()
        old = self._workers[i]
        log.warning("wbmp serve: planner process %s %s; starting a new one", old.pid, why)
        await loop.run_in_executor(self._threads, old.kill)
        while True:
            try:
                self._workers[i] = await loop.run_in_executor(self._threads, self._spawn)
                break
            except RuntimeError as exc:
                log.error("wbmp serve: %s; retrying in 5 s", exc)
                await asyncio.sleep(5.0)
        self.restarts += 1


def _fail(job: _Job, exc: Exception) -> None:
    if not job.future.done():
        job.future.set_exception(exc)
