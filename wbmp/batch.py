"""Batch planning: many problem files, one planner per process, each world built once.

:func:`solve_file` is the unit of work (a plain function of a path and plain
overrides, returning a plain record that carries the solution JSON), so it runs
unchanged in this process, in worker processes or on Dask workers
(:func:`wbmp.bench.executor.run_tasks`). Each process keeps one
:class:`wbmp.planning.Planner`, whose world cache
(:class:`wbmp.planning.index.IndexedWorlds`, keyed by
:func:`~wbmp.perception.world_cache.world_key`) builds each world once: problems
that imply the same world (same ``world:`` section and data-file contents)
reuse it and its index.
:func:`solve_batch` validates every file first (bad input stops the batch
before any planning, naming the file), fans out and writes one solution JSON
per problem.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

from wbmp.bench.executor import run_tasks
from wbmp.errors import InputError
from wbmp.perception.world_cache import world_key
from wbmp.planning import Planner
from wbmp.problem import load_problem

log = logging.getLogger("wbmp")

_STATE: dict = {"planner": None}


def _load(path, overrides: dict | None):
    problem = load_problem(path)
    if overrides:
        try:
            problem = problem.with_options(**overrides)
        except InputError as exc:
            flag = "--" + exc.field.replace("_", "-") if exc.field else "option"
            raise InputError(exc.message, file=path, field=flag) from None
    return problem


def solve_file(path, overrides: dict | None = None) -> dict:
    """Plan one problem file with this process's planner; a plain record.

    Parameters
    ----------
    path : str
        Problem YAML file.
    overrides : dict, optional
        ``options`` to replace (e.g. ``{"time_limit": 5.0, "seed": 1}``).

    Returns
    -------
    dict
        ``file``, ``problem``, ``status``, ``success``, ``message``,
        ``motion_time_s``, ``plan_time_s`` (the ``plan`` call, s), ``map_time_s``
        (the planner's map stage: world build unless reused, and its index),
        ``world_key``, ``world_reused`` and
        ``solution`` (the solution JSON text).
    """

    problem = _load(path, overrides)
    if _STATE["planner"] is None:
        _STATE["planner"] = Planner()
    planner = _STATE["planner"]
    builds = planner.worlds.builds
    t0 = time.perf_counter()
    sol = planner.plan(problem)  # the world comes from the planner's cache
    dt = time.perf_counter() - t0
    reused = planner.worlds.builds == builds
    return {
        "file": str(path),
        "problem": problem.name,
        "status": sol.status,
        "success": bool(sol.success),
        "message": sol.message,
        "motion_time_s": sol.metrics.motion_time_s,
        "plan_time_s": dt,
        "map_time_s": float(sol.timing_s.map or 0.0),
        "world_key": world_key(problem),
        "world_reused": reused,
        "solution": sol.to_json(),
    }


@dataclass(frozen=True)
class BatchItem:
    """One problem of a batch: its record (None when the task failed) and where it went."""

    file: str
    record: dict | None
    error: str | None
    retried: int
    written: str | None

    @property
    def success(self) -> bool:
        return self.record is not None and self.record["success"]


def output_names(paths) -> list:
    """``<stem>.json`` per problem file; InputError when two files share a stem."""
    seen: dict = {}
    for p in paths:
        stem = Path(p).stem
        if stem in seen:
            raise InputError(
                f"two problems would write {stem}.json (also {seen[stem]}); rename one",
                file=str(p),
            )
        seen[stem] = str(p)
    return [f"{Path(p).stem}.json" for p in paths]


def solve_batch(paths, out_dir=None, overrides=None, executor=None, on_done=None) -> list:
    """Plan every problem file; write ``out_dir/<stem>.json`` per problem.

    A problem whose task fails (an exception, or its worker died more often than
    the executor retries) gets no file; its :class:`BatchItem` carries the error.

    Parameters
    ----------
    paths : sequence of str or Path
    out_dir : str or Path, optional
        Created when missing; nothing is written when None.
    overrides : dict, optional
        See :func:`solve_file`.
    executor : wbmp.bench.executor.ExecutorOptions, optional
        Serial when None.
    on_done : callable(BatchItem), optional

    Returns
    -------
    list of BatchItem
        In the order of ``paths``.

    Raises
    ------
    InputError
        A problem file is invalid (before anything is planned).
    """

    paths = [str(p) for p in paths]
    names = output_names(paths)
    for p in paths:
        _load(p, overrides)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    items = {}

    def done(o):
        rec, written = o.value, None
        if out is not None and rec is not None:  # a failed task has no solution to write
            target = out / names[o.index]
            target.write_text(rec["solution"] + "\n")
            written = str(target)
        item = BatchItem(paths[o.index], rec, o.error, o.retried, written)
        items[o.index] = item
        if on_done is not None:
            on_done(item)

    run_tasks(solve_file, [(p, overrides) for p in paths], executor, done)
    return [items[i] for i in range(len(paths))]
