"""``wbmp bench report`` draws real plots from real benchmark results.

The inputs are excerpts of real runs (``tests/data/bench/``: 8 problems of
``wbmp bench problems/bench --planners wbmp,sequential`` and 6 of ``wbmp bench
--dynamic``). The PNGs must be PNG files of the stated size with drawn content
(many colours, not one flat fill), every plot must be linked from the page, the
tables must give the figures of the records, and two splits must give the
dev-vs-test plot.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from wbmp.bench.plots import DPI, FIGSIZE, load_results, write_report
from wbmp.cli import main
from wbmp.errors import InputError

DATA = Path(__file__).parent / "data" / "bench"
PLANNER = DATA / "results_small.json"
DYNAMIC = DATA / "dynamic_small.json"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _check_png(path: Path) -> None:
    assert path.read_bytes()[:8] == PNG_MAGIC, path
    assert 5_000 < path.stat().st_size < 150_000, (path, path.stat().st_size)
    img = np.asarray(Image.open(path).convert("RGB"))
    assert img.shape[:2] == (round(FIGSIZE[1] * DPI), round(FIGSIZE[0] * DPI)), img.shape
    colours = np.unique(img.reshape(-1, 3), axis=0)
    assert len(colours) > 50, f"{path.name}: only {len(colours)} colours"
    not_white = np.any(img < 250, axis=2).mean()
    assert 0.03 < not_white < 0.9, f"{path.name}: {not_white:.1%} of pixels drawn"


def _linked(page: Path) -> list:
    return re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", page.read_text())


def test_report_from_planner_and_dynamic_results(tmp_path):
    page = write_report([PLANNER, DYNAMIC], tmp_path / "rep")
    links = _linked(page)
    assert set(links) == {
        "plan_time.png",
        "motion_ratio.png",
        "stages.png",
        "replan_latency.png",
    }
    for name in links:
        _check_png(page.parent / name)
    assert sorted(p.name for p in page.parent.glob("*.png")) == sorted(links)
    # the tables give the records' figures: planning-time median per planner, the replans
    doc = json.loads(PLANNER.read_text())
    text = page.read_text()
    for planner in ("wbmp", "sequential"):
        times = [r["plan_time_s"] for r in doc["records"] if r["planner"] == planner]
        n_ok = sum(r["success"] for r in doc["records"] if r["planner"] == planner)
        assert f"| {planner} | {n_ok}/{len(times)} | {np.median(times):.3f} /" in text
    dyn = json.loads(DYNAMIC.read_text())
    lat = [x["latency_s"] for r in dyn["problems"] for x in r["replans"]]
    assert f"| {len(lat)} | {np.median(lat):.2f} / " in text
    assert "splits.png" not in text  # one split per kind: no dev-vs-test figure


def test_two_splits_give_the_dev_vs_test_plot(tmp_path):
    doc = json.loads(PLANNER.read_text())
    dev = tmp_path / "dev.json"  # no split field: the file's stem names the split
    dev.write_text(json.dumps(doc))
    test = tmp_path / "other.json"
    doc["split"] = "test"
    for r in doc["records"]:
        r["plan_time_s"] *= 2.0
    bad = doc["records"][1]  # one run refused by the check in the test split
    bad.update(success=False, check_ok=False, check_failures=["wheel rim speed 1.31 m/s"])
    test.write_text(json.dumps(doc))
    assert load_results([dev, test]).splits() == ["dev", "test"]
    page = write_report([dev, test], tmp_path / "rep")
    assert "splits.png" in _linked(page)
    _check_png(page.parent / "splits.png")
    rows = re.findall(r"^\| (dev|test) \| wbmp \| \d+/\d+ \| ([0-9.]+) /", page.read_text(), re.M)
    med = dict(rows)
    assert float(med["test"]) == pytest.approx(2 * float(med["dev"]), abs=2e-3)
    row = f"| test | {bad['problem']} | {bad['planner']} | solved | wheel rim speed 1.31 m/s |"
    assert row in page.read_text()


def test_record_split_field_wins_over_the_file(tmp_path):
    doc = json.loads(PLANNER.read_text())
    for k, r in enumerate(doc["records"]):
        r["split"] = "dev" if k % 2 else "test"
    one = tmp_path / "mixed.json"
    one.write_text(json.dumps(doc))
    assert sorted(load_results([one]).splits()) == ["dev", "test"]


def test_cli_report_and_bad_input(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["bench", "report", str(PLANNER), "-o", str(out)]) == 0
    assert (out / "report.md").is_file() and (out / "plan_time.png").is_file()
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"something": 1}))
    with pytest.raises(InputError, match="bad.json"):
        load_results([bad])
    assert main(["bench", "report", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.json" in err[0], err


def test_bench_report_flag_runs_then_draws(tmp_path):
    """``wbmp bench P --report DIR``: a real one-problem run, its JSON and its page."""
    problem = Path(__file__).parents[1] / "problems" / "bench" / "bench_s1_000.yaml"
    out = tmp_path / "rep"
    args = ["bench", str(problem), "--planners", "wbmp", "--no-progress", "--report", str(out)]
    assert main(args) == 0
    rec = json.loads((out / "results.json").read_text())["records"][0]
    assert rec["success"], rec["check_failures"]
    text = (out / "report.md").read_text()
    assert f"| wbmp | 1/1 | {rec['plan_time_s']:.3f} /" in text
    assert "plan_time.png" in _linked(out / "report.md")
    _check_png(out / "plan_time.png")
