"""``wbmp solve P1.yaml P2.yaml … -o OUTDIR/``: a batch (:func:`wbmp.batch.solve_batch`).

One planner per process, each world built once per process (problems implying
the same world share it), one ``OUTDIR/<stem>.json`` per problem, a summary
table. ``--executor process|dask`` (``--workers``, ``--scheduler``) fans the
problems out. Exit codes: 0 when every problem is solved, 1 otherwise, 2 for
bad input (naming the file; nothing is planned then).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from wbmp.errors import InputError


def is_batch(args) -> bool:
    """Several problems, or ``-o`` naming a folder (existing, or written with a trailing /)."""
    out = args.output
    return len(args.problem) > 1 or (
        out is not None and (str(out).endswith(("/", "\\")) or Path(out).is_dir())
    )


def run_batch(args) -> int:
    """Plan every problem of ``args.problem``; returns the exit code."""
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.batch import solve_batch

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.executor import options_from_args

    for flag in ("csv", "html", "view"):
        if getattr(args, flag, None):
            raise InputError(f"--{flag} takes one problem; a batch writes solution JSON files")
    overrides = {}
    if args.time_limit is not None:
        overrides["time_limit"] = args.time_limit
    if args.seed is not None:
        overrides["seed"] = args.seed
    options = options_from_args(args)
    quiet = getattr(args, "quiet", False)
    err = Console(stderr=True, highlight=False)

    def progress(item):
        if not quiet:
            status = item.record["status"] if item.record else f"error: {item.error}"
            err.print(f"{Path(item.file).stem}: {status}")

    t0 = time.perf_counter()
    items = solve_batch(args.problem, args.output, overrides or None, options, progress)
    wall = time.perf_counter() - t0
    if args.json:
        doc = [_summary(i) for i in items]
        sys.stdout.write(json.dumps(doc, indent=2) + "\n")
    if not quiet:
        Console(stderr=args.json, highlight=False).print(
            batch_table(items, wall, options.kind, args.output)
        )
    return 0 if all(i.success for i in items) else 1


def _summary(item) -> dict:
    rec = {k: v for k, v in (item.record or {}).items() if k != "solution"}
    return {"file": item.file, "written": item.written, "retried": item.retried,
            "error": item.error, **rec}  # fmt: skip


def batch_table(items, wall_s: float, executor: str, out_dir=None) -> Table:
    """One row per problem: status, motion time, planning time, world built or reused, file."""
    n_ok = sum(i.success for i in items)
    where = f", into {out_dir}" if out_dir else ""
    table = Table(
        title=f"wbmp solve: {n_ok}/{len(items)} solved ({executor}, wall {wall_s:.1f} s{where})",
        title_justify="left",
    )
    for col in ("problem", "status", "motion (s)", "plan (s)", "world", "wrote"):
        table.add_column(col)
    for i in items:
        r = i.record
        if r is None:
            table.add_row(Path(i.file).stem, f"[red]error[/red] {i.error}", "—", "—", "—", "—")
            continue
        style = "green" if r["success"] else "red"
        world = "reused" if r["world_reused"] else f"built ({r['map_time_s']:.2f} s)"
        motion = "—" if r["motion_time_s"] is None else f"{r['motion_time_s']:.2f}"
        status = f"[{style}]{r['status']}[/{style}]" + (
            f" (run again {i.retried}x: worker died)" if i.retried else ""
        )
        wrote = Path(i.written).name if i.written else "—"
        table.add_row(r["problem"], status, motion, f"{r['plan_time_s']:.2f}", world, wrote)
    return table
