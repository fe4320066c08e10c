"""The server side of the planner processes: :class:`WorkerPool`.

``W`` worker processes (:func:`wbmp.serve.workers.worker_main`, started with the
``spawn`` method: a clean interpreter, no state copied from the server) each
run one job at a time. Jobs wait in one bounded queue; a job that finds the
queue full is refused (:class:`QueueFull`, HTTP 429). A worker that dies while
it holds a job (killed, crashed, or over the request timeout) fails that job
with :class:`WorkerDied` (HTTP 500) and is replaced; a job that never reached
a worker (it died idle) is handed to the replacement.

Jobs and answers cross a Unix socket pair per worker (:mod:`wbmp.serve.frames`),
read and written from the event loop; threads only start and stop processes.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import multiprocessing
import socket
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from wbmp.serve.frames import pack, recv_async, recv_blocking
from wbmp.serve.workers import worker_main

log = logging.getLogger("wbmp")

#: seconds a new worker may take to import the planner and report ready
START_TIMEOUT = 180.0
#: socket buffer asked for at each end of a planner's socket pair, bytes: a whole answer
#: (~250 kB of solution JSON) fits, so the planner writes it in one go instead of
#: waiting, a few times per answer, for the server to be scheduled and read (Linux caps
#: it at twice net.core.wmem_max / rmem_max: >= 416 kB by default)
PIPE_BUFFER = 1 << 20


def _socket_pair() -> tuple[socket.socket, socket.socket]:
    """A Unix stream socket pair with PIPE_BUFFER bytes of buffer asked for (best effort)."""
    pair = socket.socketpair()
    for sock in pair:
        for opt in (socket.SO_SNDBUF, socket.SO_RCVBUF):
            with contextlib.suppress(OSError):
                sock.setsockopt(socket.SOL_SOCKET, opt, PIPE_BUFFER)
    return pair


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
    """One planner process and the server's end of its socket pair."""

    def __init__(self, ctx, root: str, cap: float):
        self.sock, child = _socket_pair()
        self.proc = ctx.Process(
            target=worker_main, args=(child, root, cap), daemon=True, name="wbmp-planner"
        )
        self.proc.start()
        child.close()  # the planner holds the only other end: its exit is our EOF
        self.pid = self.proc.pid

    def wait_ready(self, timeout: float) -> None:
        """Block until the worker says it is ready (RuntimeError when it does not), then
        make the socket non-blocking for the event loop."""
        self.sock.settimeout(timeout)
        try:
            json.loads(recv_blocking(self.sock)[0])
        except TimeoutError:
            self.kill()
            raise RuntimeError(
                f"planner process {self.pid} did not start in {timeout:.0f} s"
            ) from None
        except (EOFError, OSError):
            self.kill()
            raise RuntimeError(
                f"planner process {self.pid} exited at start (code {self.proc.exitcode})"
            ) from None
        self.sock.setblocking(False)

    async def call(self, header: bytes, body: bytes, timeout: float) -> tuple[bytes, bytes]:
        """Send one job and wait for its reply ``(meta JSON, payload)``; WorkerDied /
        _NotDelivered otherwise."""
        loop = asyncio.get_running_loop()
        try:
            await loop.sock_sendall(self.sock, pack(header, body))
        except OSError:  # BrokenPipeError, ConnectionResetError: it died idle
            raise _NotDelivered() from None
        try:
            return await asyncio.wait_for(recv_async(self.sock), timeout)
        except (asyncio.TimeoutError, TimeoutError):
            await loop.run_in_executor(None, self.kill)
            raise WorkerDied(
                f"the planner took more than {timeout:.0f} s and was stopped"
            ) from None
        except (EOFError, OSError):
            await loop.run_in_executor(None, self.proc.join, 5.0)
            code = self.proc.exitcode
            raise WorkerDied(f"the planner process died (exit code {code})") from None

    def kill(self) -> None:
        """Stop the process now (SIGKILL) and reap it."""
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join(timeout=5.0)
        self.sock.close()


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
        self._threads = ThreadPoolExecutor(  # starting (in parallel) and stopping planners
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
                    reply = await self._workers[i].call(
                        job.header, job.body, self.options.timeout_s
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
