"""``wbmp bench --fresh N --seed S [--dynamic] [--family F]``: draw a test split now and
benchmark it next to the dev split (:mod:`wbmp.bench.fresh`, :mod:`wbmp.bench.fresh_report`).

The dev split's figures: ``--dev-results JSON`` (a ``wbmp bench [--dynamic] -o`` file),
else the dev split (``problems/bench``, ``problems/bench_dynamic``) is run now with
the same planners; ``--no-dev`` skips it.
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

from wbmp.errors import InputError


def _check_seed(args) -> None:
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.fresh import DEV_SEEDS, dev_seed_note

    if args.seed is None:
        raise InputError(
            "--fresh needs --seed S, a seed never used for tuning "
            f"(dev seeds: {', '.join(map(str, DEV_SEEDS))})",
            field="--seed",
        )
    note = dev_seed_note(args.seed)
    if note is None:
        return
    if not args.allow_dev_seed:
        raise InputError(
            f"seed {args.seed} is a dev seed (it made {note}); a test split needs a seed "
            "never used for tuning (or --allow-dev-seed)",
            field="--seed",
        )
    print(f"WARNING: seed {args.seed} is a DEV seed ({note}): not a test split", file=sys.stderr)


def _static(args, paths, dev_paths):
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.fresh_report import read_dev_results, static_figures, static_table

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.runner import run_bench

    planners = [p.strip() for p in args.planners.split(",") if p.strip()]
    res = run_bench(paths, planners=planners, progress=not args.no_progress)
    test = static_figures(res.records)
    records = _labelled(res.records, f"test (seed {args.seed})")
    dev = None
    if args.dev_results:
        dev = static_figures(read_dev_results(args.dev_results, False))
    elif dev_paths is not None:
        dev_records = run_bench(dev_paths, planners, progress=not args.no_progress).records
        dev = static_figures(dev_records)
        records += _labelled(dev_records, "dev")
    print(static_table(test, dev, args.seed))
    return {"records": records, "test": test, "dev": dev}


def _labelled(records, split: str) -> list:
    """The records, each with its ``split`` (the label the report's plots group by)."""
    return [{**r, "split": split} for r in records]


def _dynamic(args, paths, dev_paths):
    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.dynamic import run_dynamic_bench

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.fresh_report import dynamic_figures, dynamic_table, read_dev_results

    workers = max(1, int(args.workers))

    def tell(rec):
        if not args.no_progress:
            print(f"  {rec['problem']}: {rec['status']}, {len(rec['replans'])} replans", flush=True)

    look = getattr(args, "look", False)
    res = run_dynamic_bench(paths, workers=workers, progress=tell, look=look)
    test = dynamic_figures(res["problems"])
    problems = _labelled(res["problems"], f"test (seed {args.seed})")
    dev = None
    if args.dev_results:
        dev = dynamic_figures(read_dev_results(args.dev_results, True))
    elif dev_paths is not None:
        dev_res = run_dynamic_bench(dev_paths, workers=workers, progress=tell, look=look)
        dev = dynamic_figures(dev_res["problems"])
        problems += _labelled(dev_res["problems"], "dev")
    print(dynamic_table(test, dev, args.seed))
    return {"problems": problems, "test": test, "dev": dev}


def run_fresh(args, targets) -> int:
    """Draw, witness, benchmark and print the test split next to the dev split."""

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.bench.fresh import draw_split

    # lazy: the CLI imports every command at start; this loads on use
    from wbmp.paths import problems_dir

    if targets:
        raise InputError(f"--fresh takes no problem paths, got {' '.join(targets)}")
    if args.fresh < 1:
        raise InputError(f"expected --fresh N >= 1, got {args.fresh}", field="--fresh")
    _check_seed(args)
    out = Path(args.fresh_dir or tempfile.mkdtemp(prefix=f"wbmp_fresh_s{args.seed}_"))
    witnesses = [p.strip() for p in args.witness.split(",") if p.strip()]
    kind = "changing" if args.dynamic else "static"
    print(f"drawing {args.fresh} {kind} problems, seed {args.seed}, into {out}", flush=True)
    quiet = getattr(args, "no_progress", False)
    draw = draw_split(
        args.fresh,
        args.seed,
        out,
        dynamic=args.dynamic,
        family=args.family,
        planners=witnesses,
        progress=None if quiet else (lambda line: print(line, flush=True)),
    )
    print(draw.summary())
    if not draw.kept:
        print("no witnessed problem: nothing to benchmark")
        return 0
    dev_dir = problems_dir() / ("bench_dynamic" if args.dynamic else "bench")
    dev_paths = None if args.no_dev or args.dev_results else [dev_dir]
    if args.dynamic:
        res = _dynamic(args, draw.kept, dev_paths)
    else:
        res = _static(args, draw.kept, dev_paths)
    if args.output:
        res["draw"] = json.loads((out / "manifest.json").read_text())
        Path(args.output).write_text(json.dumps(res, indent=1, default=float))
        print(f"results: {args.output}", file=sys.stderr)
    return 0
