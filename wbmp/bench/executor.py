"""One function that fans a plain-data task out: serially, in processes, or on Dask.

``run_tasks(fn, args, options)`` calls ``fn(*a)`` for every ``a`` in ``args``
and returns one :class:`Outcome` per task, in input order, whatever happened:
a task that raises becomes an outcome with ``error`` set and never stops the
others (docs/design.md §5). ``fn`` must be a module-level function taking and
returning picklable plain data (paths, names, numbers, dicts): e.g.
:func:`wbmp.bench.runner.run_problem` or :func:`wbmp.batch.solve_file`.

Backends (:class:`ExecutorOptions` ``kind``):

``serial``
    In this process, in order.
``process``
    ``concurrent.futures.ProcessPoolExecutor`` (``spawn``), ``workers``
    processes. A worker that dies breaks the pool; the unfinished tasks run
    again in a new pool, up to ``retries`` times, the last time each in a
    process of its own (so only a task that kills its process fails).
``dask``
    ``distributed``: a ``LocalCluster`` of ``workers`` single-threaded worker
    processes bound to 127.0.0.1 when ``scheduler`` is None, else the cluster
    at ``scheduler`` (``tcp://HOST:PORT``; start one with ``dask scheduler``
    and ``dask worker tcp://HOST:PORT --nthreads 1`` on machines that have wbmp
    installed and the problem files at the same paths). A task whose worker
    dies is rescheduled by the scheduler (up to its ``allowed-failures``,
    default 3) and counted in :attr:`Outcome.retried`; a task that raises is
    retried ``retries`` times (not counted: the error is the same each time).

Each worker process keeps its planners between tasks (module-level caches of
the task function), so the first task per worker is slower (warm-up).
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import multiprocessing as mp
import uuid
from dataclasses import dataclass

from wbmp.errors import InputError, require

log = logging.getLogger("wbmp")

KINDS = ("serial", "process", "dask")


@dataclass(frozen=True)
class ExecutorOptions:
    """Where tasks run.

    Attributes
    ----------
    kind : str
        ``serial``, ``process`` or ``dask``.
    workers : int
        Processes (``process``) or LocalCluster workers (``dask`` without scheduler).
    scheduler : str or None
        Address of a running Dask scheduler (``dask`` only).
    retries : int
        Re-runs of a task after a crash (``process``: its worker died; ``dask``: it raised).
    """

    kind: str = "serial"
    workers: int = 1
    scheduler: str | None = None
    retries: int = 1

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(
                f"expected one of {', '.join(KINDS)}, got {self.kind!r}", field="--executor"
            )
        if int(self.workers) < 1:
            raise InputError(f"expected >= 1, got {self.workers}", field="--workers")
        if int(self.retries) < 0:
            raise InputError(f"expected >= 0, got {self.retries}", field="retries")
        if self.scheduler is not None and self.kind != "dask":
            raise InputError("--scheduler needs --executor dask", field="--scheduler")

    @classmethod
    def from_flags(cls, executor=None, workers=1, scheduler=None, retries=1) -> ExecutorOptions:
        """The CLI's choice: ``executor`` if given, else ``dask`` with a scheduler,
        ``process`` with several workers, ``serial`` otherwise."""
        kind = executor or ("dask" if scheduler else "process" if int(workers) > 1 else "serial")
        return cls(kind, int(workers), scheduler, int(retries))


@dataclass(frozen=True)
class Outcome:
    """What became of one task.

    Attributes
    ----------
    index : int
        Position of the task in the input.
    value : object
        ``fn``'s return value (None when it failed).
    error : str or None
        ``"ExceptionType: message"`` when the task failed for good.
    retried : int
        Times the task was started again because its worker died.
    """

    index: int
    value: object = None
    error: str | None = None
    retried: int = 0

    @property
    def ok(self) -> bool:
        return self.error is None


def _describe(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"


def run_tasks(fn, args, options: ExecutorOptions | None = None, on_done=None) -> list:
    """Run ``fn(*a)`` for each ``a`` in ``args``; one :class:`Outcome` each, in input order.

    Parameters
    ----------
    fn : callable
        Module-level function of picklable arguments.
    args : sequence of tuple
        Positional arguments per task.
    options : ExecutorOptions, optional
        Serial when None.
    on_done : callable(Outcome), optional
        Called in this process as each task finishes (any order).

    Returns
    -------
    list of Outcome
    """
    options = options or ExecutorOptions()
    args = [tuple(a) for a in args]
    on_done = on_done or (lambda o: None)
    run = {"serial": _serial, "process": _processes, "dask": _dask}[options.kind]
    out = run(fn, args, options, on_done)
    return sorted(out, key=lambda o: o.index)


def _serial(fn, args, options, on_done):
    out = []
    for i, a in enumerate(args):
        try:
            o = Outcome(i, fn(*a))
        except Exception as exc:  # a failing task never stops the others
            log.exception("task %d failed", i)
            o = Outcome(i, error=_describe(exc))
        out.append(o)
        on_done(o)
    return out


def _processes(fn, args, options, on_done):
    """Pool rounds: the tasks a dead worker took down run again; the last retry round runs
    each alone in its own process, so a task that kills its process fails only itself."""
    ctx = mp.get_context("spawn")
    pending, retried, out = list(range(len(args))), {}, []
    for round_ in range(options.retries + 1):
        last = round_ == options.retries
        alone = round_ > 0 and last
        groups = [[i] for i in pending] if alone else [pending]
        broken = []
        for group in groups:
            workers = 1 if alone else options.workers
            with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
                futs = {ex.submit(fn, *args[i]): i for i in group}
                for fut in cf.as_completed(futs):
                    i, n = futs[fut], retried.get(futs[fut], 0)
                    try:
                        o = Outcome(i, fut.result(), retried=n)
                    except cf.process.BrokenProcessPool as exc:
                        if not last:
                            broken.append(i)
                            continue
                        o = Outcome(
                            i, error=f"its worker process died ({_describe(exc)})", retried=n
                        )
                    except Exception as exc:
                        o = Outcome(i, error=_describe(exc), retried=n)
                    out.append(o)
                    on_done(o)
        for i in broken:
            retried[i] = retried.get(i, 0) + 1
            log.warning("task %d: its worker process died; running it again", i)
        pending = broken
        if not pending:
            break
    return out


def _suspicious(dask_scheduler=None, keys=()):
    """Scheduler side: how often each task's worker died under it."""
    return {k: dask_scheduler.tasks[k].suspicious for k in keys if k in dask_scheduler.tasks}


def _dask(fn, args, options, on_done):
    require("dask", "dask", "--executor dask")
    distributed = require("distributed", "dask", "--executor dask")
    if not log.isEnabledFor(logging.DEBUG):  # the scheduler's INFO chatter, unless --debug
        logging.getLogger("distributed").setLevel(logging.WARNING)
    cluster = None
    if options.scheduler is None:
        cluster = distributed.LocalCluster(
            n_workers=options.workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    try:
        with distributed.Client(cluster or options.scheduler) as client:
            return _dask_run(client, distributed, fn, args, options, on_done)
    finally:
        if cluster is not None:
            cluster.close()


def _dask_run(client, distributed, fn, args, options, on_done):
    tag = uuid.uuid4().hex[:8]  # keys unique on a shared cluster
    futs = [
        client.submit(fn, *a, key=f"{fn.__name__}-{tag}-{i}", pure=False, retries=options.retries)
        for i, a in enumerate(args)
    ]
    index = {f.key: i for i, f in enumerate(futs)}
    out = []
    for fut in distributed.as_completed(futs):
        i = index[fut.key]
        n = int(client.run_on_scheduler(_suspicious, keys=[fut.key]).get(fut.key, 0))
        if n:
            log.warning("task %d: its worker died %d time(s); it was run again", i, n)
        try:
            o = Outcome(i, fut.result(), retried=n)
        except Exception as exc:  # includes KilledWorker (died more than allowed-failures)
            o = Outcome(i, error=_describe(exc), retried=n)
        out.append(o)
        on_done(o)
        fut.release()
    return out


def add_executor_arguments(parser, workers: bool = True) -> None:
    """Register ``--executor``, ``--scheduler`` (and ``--workers``) on an argparse parser."""
    parser.add_argument(
        "--executor",
        choices=KINDS,
        default=None,
        help="where problems run: serial, process (--workers W) or dask "
        "(a local cluster of W workers, or --scheduler); default process when W > 1",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="Dask scheduler address (tcp://HOST:PORT) of a running cluster",
    )
    if workers:
        parser.add_argument("--workers", type=int, default=1, help="parallel worker processes")


def options_from_args(args) -> ExecutorOptions:
    """:class:`ExecutorOptions` from parsed ``--executor``/``--scheduler``/``--workers``."""
    return ExecutorOptions.from_flags(
        getattr(args, "executor", None),
        getattr(args, "workers", 1),
        getattr(args, "scheduler", None),
    )
