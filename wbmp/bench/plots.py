"""Benchmark reports as pictures: a markdown page and PNG plots from results JSON files.

``wbmp bench … --report DIR`` and ``wbmp bench report R1.json [R2.json …] -o DIR`` call
:func:`write_report`. It reads the documents ``wbmp bench -o`` writes, of two kinds:

* a **planner benchmark** (``records``: one per problem × planner × repeat; figures as
  defined in :mod:`wbmp.bench.report`), drawn as the planning-time distribution per
  planner, the per-problem motion-time ratios wbmp / other, and the median time per
  stage;
* a **dynamic benchmark** (``wbmp bench --dynamic``: ``problems`` with ``replans``),
  drawn as the distribution of replan latencies against the 0.3 s / 1 s targets.

Splits: a record's split is its own ``split`` field, else its document's ``split``
field, else the file's stem. When the records carry two or more splits (a dev run and
a test run, in one file or two), every figure is drawn per split and a dev-vs-test
figure compares success and median planning time. Matplotlib draws off-screen (Agg).
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbmp.bench.dynamic import summarise as dyn_summary
from wbmp.bench.report import STAGES, summarise
from wbmp.bench.runner import BenchResults
from wbmp.errors import InputError, require

log = logging.getLogger("wbmp")

#: replan latency targets (s): median, p95 (``wbmp bench --dynamic``)
LATENCY_TARGETS = (0.3, 1.0)
#: figure size (inches) and resolution: ~100 kB PNGs
FIGSIZE = (7.0, 3.6)
DPI = 90


@dataclass(frozen=True)
class Results:
    """Records of one or more results documents, each record labelled with its split.

    Attributes
    ----------
    planner_records : tuple of dict
        Planner-benchmark records (``wbmp bench -o``), each with a ``split`` key.
    dynamic_records : tuple of dict
        Dynamic-benchmark problem records (``wbmp bench --dynamic -o``), with ``split``.
    sources : tuple of str
        The files read, in order.
    machine : dict
        The machine of the first document that names one.
    versions : dict
        Package versions of that document.
    """

    planner_records: tuple = ()
    dynamic_records: tuple = ()
    sources: tuple = ()
    machine: dict | None = None
    versions: dict | None = None

    def splits(self) -> list:
        """Split labels in order of first appearance."""
        out = []
        for r in (*self.planner_records, *self.dynamic_records):
            if r["split"] not in out:
                out.append(r["split"])
        return out


def load_results(paths) -> Results:
    """Read results JSON files (planner or dynamic benchmark) into one :class:`Results`.

    Parameters
    ----------
    paths : sequence of str or Path
        Files written by ``wbmp bench -o`` or ``wbmp bench --dynamic -o``.

    Raises
    ------
    InputError
        A file is missing, is not JSON, or is neither kind of results document.
    """
    planner, dynamic, machine, versions = [], [], None, None
    for p in map(Path, paths):
        try:
            doc = json.loads(p.read_text())
        except FileNotFoundError:
            raise InputError("no such results file", file=str(p)) from None
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            raise InputError(f"not a JSON document ({e})", file=str(p)) from None
        if not isinstance(doc, dict):
            raise InputError("expected a JSON object (a wbmp bench results file)", file=str(p))
        default = str(doc.get("split") or p.stem)
        if isinstance(doc.get("records"), list):
            planner += [{**r, "split": str(r.get("split") or default)} for r in doc["records"]]
        elif isinstance(doc.get("problems"), list) and all(
            isinstance(r, dict) and "replans" in r for r in doc["problems"]
        ):
            dynamic += [{**r, "split": str(r.get("split") or default)} for r in doc["problems"]]
        else:
            raise InputError(
                "expected 'records' (wbmp bench -o) or 'problems' with 'replans' "
                "(wbmp bench --dynamic -o)",
                file=str(p),
            )
        if machine is None and isinstance(doc.get("machine"), dict):
            machine, versions = doc["machine"], doc.get("versions") or {}
    return Results(tuple(planner), tuple(dynamic), tuple(map(str, paths)), machine, versions)


def _bench(records) -> BenchResults:
    """A :class:`BenchResults` of ``records`` (planners and problems in order of appearance)."""
    planners = list(dict.fromkeys(r["planner"] for r in records))
    problems = list(dict.fromkeys(r["problem"] for r in records))
    return BenchResults(records=list(records), planners=planners, problems=problems)


def _by_split(records, splits) -> dict:
    return {s: [r for r in records if r["split"] == s] for s in splits}


def _pyplot():
    """matplotlib.pyplot on the off-screen Agg backend (an optional dependency: ``[bench]``)."""
    matplotlib = require("matplotlib", "bench", "benchmark reports (wbmp bench report)")
    matplotlib.use("Agg")
    # lazy: matplotlib loads only for plots
    import matplotlib.pyplot as plt

    return plt


def _figure():
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=FIGSIZE, dpi=DPI, layout="constrained")
    return plt, fig, ax


def _plain_log(axis) -> None:
    """Tick labels of a log axis as plain numbers (0.2, 0.3, 1, 2) instead of powers of ten."""
    # lazy: matplotlib loads only for plots
    from matplotlib.ticker import FuncFormatter

    def minor(x, _pos):
        mantissa = round(x / 10 ** np.floor(np.log10(x)), 6)
        return f"{x:g}" if mantissa in (2.0, 3.0, 5.0) else ""

    axis.set_major_formatter(FuncFormatter(lambda x, _pos: f"{x:g}"))
    axis.set_minor_formatter(FuncFormatter(minor))


def _save(plt, fig, path: Path) -> Path:
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_plan_times(records, splits, path: Path) -> Path:
    """Box plot and points of planning time (s, log scale) per planner, one box per split."""
    plt, fig, ax = _figure()
    planners = list(dict.fromkeys(r["planner"] for r in records))
    width = 0.8 / max(len(splits), 1)
    rng = np.random.default_rng(0)  # jitter of the points only
    for k, split in enumerate(splits):
        xs = np.arange(len(planners)) + (k - (len(splits) - 1) / 2) * width
        data = [
            [r["plan_time_s"] for r in records if r["planner"] == p and r["split"] == split]
            for p in planners
        ]
        keep = [i for i, d in enumerate(data) if d]
        color = f"C{k}"
        ax.boxplot(
            [data[i] for i in keep],
            positions=xs[keep],
            widths=width * 0.7,
            showfliers=False,
            patch_artist=True,
            boxprops={"facecolor": color, "alpha": 0.35},
            medianprops={"color": color},
        )
        for i in keep:
            jit = rng.uniform(-width * 0.25, width * 0.25, len(data[i]))
            ok = np.array(
                [
                    r["success"]
                    for r in records
                    if r["planner"] == planners[i] and r["split"] == split
                ]
            )
            y = np.asarray(data[i])
            ax.scatter(xs[i] + jit[ok], y[ok], s=9, color=color, alpha=0.8, zorder=3)
            ax.scatter(xs[i] + jit[~ok], y[~ok], s=24, color="red", marker="x", zorder=4)
        ax.plot([], [], color=color, lw=6, alpha=0.5, label=f"{split}")
    ax.set_xticks(np.arange(len(planners)), planners)
    ax.set_yscale("log")
    _plain_log(ax.yaxis)
    ax.set_ylabel("planning time (s)")
    ax.set_title("Planning time per planner (every run; failures: red x)")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    if len(splits) > 1:
        ax.legend(title="split", fontsize=8)
    return _save(plt, fig, path)


def plot_motion_ratios(records, splits, path: Path) -> Path | None:
    """Per-problem motion-time ratio wbmp / other (problems both solved); None without one."""
    series = []
    for split, recs in _by_split(records, splits).items():
        s = summarise(_bench(recs))
        for other, r in s["ratios"].items():
            if r["per_problem_motion_time"]:
                series.append((split, other, r["per_problem_motion_time"]))
    if not series:
        return None
    plt, fig, ax = _figure()
    names = list(dict.fromkeys(p for _, _, d in series for p in d))
    for k, (split, other, d) in enumerate(series):
        xs = [names.index(p) for p in d]
        label = other if len(splits) == 1 else f"{other} ({split})"
        ax.scatter(xs, list(d.values()), s=16, color=f"C{k}", label=f"wbmp / {label}", zorder=3)
        med = float(np.median(list(d.values())))
        ax.axhline(med, color=f"C{k}", ls="--", lw=1, alpha=0.7)
    ax.axhline(1.0, color="black", lw=0.8)
    ax.set_xticks(range(len(names)), names, rotation=90, fontsize=6)
    ax.set_ylabel("motion time ratio")
    ax.set_title("Motion time wbmp / other per problem (dashed: median)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    return _save(plt, fig, path)


def plot_stages(records, splits, path: Path) -> Path:
    """Stacked bars of the median time per stage (s) for each planner and split."""
    plt, fig, ax = _figure()
    rows = []
    for split, recs in _by_split(records, splits).items():
        for name, p in summarise(_bench(recs))["planners"].items():
            label = name if len(splits) == 1 else f"{name}\n{split}"
            rows.append((label, [p["stages_s"][s] or 0.0 for s in STAGES] + [p["other_s"] or 0.0]))
    left = np.zeros(len(rows))
    for j, stage in enumerate((*STAGES, "other")):
        vals = np.array([v[j] for _, v in rows])
        ax.barh(range(len(rows)), vals, left=left, color=f"C{j}", label=stage)
        left += vals
    ax.set_yticks(range(len(rows)), [n for n, _ in rows], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("median time per stage (s)")
    ax.set_title("Where planning time goes (median per stage)")
    ax.legend(fontsize=7, ncols=6, loc="upper center", bbox_to_anchor=(0.5, -0.18))
    return _save(plt, fig, path)


def plot_splits(records, splits, path: Path) -> Path:
    """Dev vs test: success rate and median planning time per planner, one bar per split."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=FIGSIZE, dpi=DPI, layout="constrained")
    planners = list(dict.fromkeys(r["planner"] for r in records))
    width = 0.8 / len(splits)
    for k, (split, recs) in enumerate(_by_split(records, splits).items()):
        summ = summarise(_bench(recs))["planners"]
        xs = np.arange(len(planners)) + (k - (len(splits) - 1) / 2) * width
        rate = [100 * (summ.get(p, {}).get("success_rate") or 0.0) for p in planners]
        med = [(summ.get(p, {}).get("plan_time_s") or {}).get("median") or 0.0 for p in planners]
        a1.bar(xs, rate, width, color=f"C{k}", label=split)
        a2.bar(xs, med, width, color=f"C{k}", label=split)
    for ax, title in ((a1, "success (%)"), (a2, "median planning time (s)")):
        ax.set_xticks(np.arange(len(planners)), planners, fontsize=8)
        ax.set_title(title)
        ax.grid(True, axis="y", alpha=0.3)
    a1.set_ylim(0, 105)
    a1.legend(title="split", fontsize=8, loc="lower left")
    return _save(plt, fig, path)


def plot_replan_latency(records, splits, path: Path) -> Path | None:
    """Empirical CDF of replan latency (s) per split, with the targets; None without replans."""
    lat = {
        s: sorted(x["latency_s"] for r in recs for x in r["replans"])
        for s, recs in _by_split(records, splits).items()
    }
    lat = {s: v for s, v in lat.items() if v}
    if not lat:
        return None
    plt, fig, ax = _figure()
    for k, (split, v) in enumerate(lat.items()):
        y = np.arange(1, len(v) + 1) / len(v)
        label = f"{split}: {len(v)} replans" if len(lat) > 1 else f"{len(v)} replans"
        ax.step(v, y, where="post", color=f"C{k}", label=label)
    for t, name in zip(LATENCY_TARGETS, ("median target", "p95 target"), strict=True):
        ax.axvline(t, color="grey", ls="--", lw=1)
        ax.text(t, 0.02, f" {name} {t:g} s", fontsize=7, color="grey", rotation=90, va="bottom")
    ax.axhline(0.5, color="grey", lw=0.5)
    ax.axhline(0.95, color="grey", lw=0.5)
    ax.set_xscale("log")
    _plain_log(ax.xaxis)
    ax.set_xlabel("replan latency (s): frame that showed the change to the new motion")
    ax.set_ylabel("fraction of replans")
    ax.set_title("Replan latency (wbmp bench --dynamic)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return _save(plt, fig, path)


def _fmt(x, fmt="{:.3f}", scale=1.0) -> str:
    return "–" if x is None else fmt.format(x * scale)


def _planner_tables(records, splits) -> list:
    lines = [
        "| split | planner | success | plan median / p95 / max (s) | motion (s) "
        "| min clearance (mm) |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    ratio_lines = [
        "| split | wbmp / other | planning time | motion time | problems |",
        "| --- | --- | --- | --- | --- |",
    ]
    for split, recs in _by_split(records, splits).items():
        s = summarise(_bench(recs))
        for name, p in s["planners"].items():
            pt = p["plan_time_s"]
            lines.append(
                f"| {split} | {name} | {p['successes']}/{p['runs']} | {_fmt(pt['median'])} / "
                f"{_fmt(pt['p95'])} / {_fmt(pt['max'])} | {_fmt(p['motion_time_s'], '{:.2f}')} "
                f"| {_fmt(p['min_clearance_m'], '{:.0f}', 1000)} |"
            )
        for other, r in s["ratios"].items():
            ratio_lines.append(
                f"| {split} | {other} | {_fmt(r['plan_time_ratio'], '{:.2f}')} | "
                f"{_fmt(r['motion_time_ratio'], '{:.2f}')} | {r['n_problems']} |"
            )
    return lines + [""] + (ratio_lines if len(ratio_lines) > 2 else []) + _failures(records)


def _failures(records) -> list:
    """A table of the runs that did not succeed (status, or why the check refused them)."""
    fails = [r for r in records if not r["success"]]
    if not fails:
        return []
    out = ["", "Runs that did not succeed:", "", "| split | problem | planner | status | why |"]
    out.append("| --- | --- | --- | --- | --- |")
    for r in fails:
        why = "; ".join(r.get("check_failures") or []) if r["status"] == "solved" else ""
        why = (why or r.get("message") or "").replace("|", "/").replace("\n", " ")[:120]
        out.append(f"| {r['split']} | {r['problem']} | {r['planner']} | {r['status']} | {why} |")
    return out


def _dynamic_table(records, splits) -> list:
    lines = [
        "| split | problems | success | replans | replan latency median / p95 (s) "
        "| fuse median (ms) | contacts |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for split, recs in _by_split(records, splits).items():
        if not recs:
            continue
        s = dyn_summary(recs)
        lines.append(
            f"| {split} | {s['problems']} | {100 * s['success_rate']:.0f} % | {s['replans']} | "
            f"{_fmt(s['replan_latency_median_s'], '{:.2f}')} / "
            f"{_fmt(s['replan_latency_p95_s'], '{:.2f}')} | {_fmt(s['fuse_median_ms'], '{:.1f}')} "
            f"| {s['contacts']} |"
        )
    return lines


def _problem_sets(records) -> str:
    """'Problems: `problems/bench` (30, dev)' from the records' ``file`` and ``split``."""
    sets = {}
    for r in records:
        key = (str(Path(r.get("file", "?")).parent), r["split"])
        sets.setdefault(key, set()).add(r["problem"])
    return "Problems: " + ", ".join(f"`{d}` ({len(n)}, {s})" for (d, s), n in sets.items()) + "."


def _images(drawn) -> list:
    out = [""]
    for name, path in drawn:
        if path is not None:
            out += [f"### {name}", "", f"![{name}]({path.name})", ""]
    return out


def write_report(paths, out_dir, title: str = "Benchmark report") -> Path:
    """Write ``out_dir/report.md`` and its PNG plots from results JSON files.

    Parameters
    ----------
    paths : sequence of str or Path
        Results of ``wbmp bench -o`` and/or ``wbmp bench --dynamic -o`` (see the module
        docstring for how splits are labelled).
    out_dir : str or Path
        Folder for ``report.md`` and the ``*.png`` it links (created when missing).
    title : str
        The page's heading.

    Returns
    -------
    Path
        The markdown page.
    """
    res = load_results(paths)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    splits = res.splits()
    p_splits = [s for s in splits if any(r["split"] == s for r in res.planner_records)]
    d_splits = [s for s in splits if any(r["split"] == s for r in res.dynamic_records)]
    lines = [f"# {title}", ""]
    lines += [
        "Generated by `wbmp bench report` from "
        + ", ".join(f"`{Path(s).name}`" for s in res.sources)
        + ". Figures as defined by `wbmp bench` (success = claimed `solved` and passed the "
        "independent check; planning time over every run, failures included).",
        "",
    ]
    if res.machine:
        m, v = res.machine, res.versions or {}
        vers = ", ".join(f"{k} {x}" for k, x in v.items() if x)
        lines += [
            f"Machine: {m.get('cpu_model', '?')} ({m.get('cpu_count', '?')} cores), "
            f"Python {m.get('python', '?')}; {vers}. Times are wall-clock seconds: compare "
            "runs from one machine under the same load only.",
            "",
        ]
    plots = []
    if res.planner_records:
        recs = res.planner_records
        lines += [
            "## Planner benchmark",
            "",
            _problem_sets(recs),
            "",
            *_planner_tables(recs, p_splits),
        ]
        drawn = [
            ("Planning time", plot_plan_times(recs, p_splits, out / "plan_time.png")),
            ("Motion time ratios", plot_motion_ratios(recs, p_splits, out / "motion_ratio.png")),
            ("Time per stage", plot_stages(recs, p_splits, out / "stages.png")),
        ]
        if len(p_splits) > 1:
            drawn.append(("Dev vs test", plot_splits(recs, p_splits, out / "splits.png")))
        lines += _images(drawn)
        plots += drawn
    if res.dynamic_records:
        recs = res.dynamic_records
        lines += ["## Dynamic benchmark (`wbmp run` with scene changes)", "", _problem_sets(recs)]
        lines += ["", *_dynamic_table(recs, d_splits)]
        drawn = [
            ("Replan latency", plot_replan_latency(recs, d_splits, out / "replan_latency.png"))
        ]
        lines += _images(drawn)
        plots += drawn
    page = out / "report.md"
    page.write_text("\n".join(lines))
    log.info("benchmark report: %s (%d plots)", page, sum(p is not None for _, p in plots))
    return page
