"""The compiled, cached optimiser: same motion as the virtual machine, bad entries rebuilt,
no compiler still plans.

The session's private ``WBMP_CACHE_DIR`` (``conftest.py``) holds the one compiled entry;
tests that damage an entry work on a copy in their own cache folder.
"""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from wbmp import cache
from wbmp.paths import problems_dir
from wbmp.planning import Planner, PlannerOptions
from wbmp.planning.optimise import nlp as nlp_mod
from wbmp.planning.optimise import pieces
from wbmp.planning.optimise.trajopt import TrajoptOptions
from wbmp.problem import load_problem
from wbmp.robot import load_robot


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def point_layout(robot):
    n = nlp_mod.compiled_nlp(robot, 12)  # compiles into the session cache when missing
    assert n.is_compiled, "a C compiler is on this machine: the session must compile"
    return n.point, n.self_slots


def _entry(robot, layout):
    return cache.entry_dir("solver", "pieces", pieces.cache_key(robot, layout))


@pytest.fixture
def own_cache(tmp_path, monkeypatch, robot, point_layout):
    """A private cache folder holding a copy of the session's compiled entry."""
    layout, _ = point_layout
    src = _entry(robot, layout)
    monkeypatch.setenv("WBMP_CACHE_DIR", str(tmp_path))
    dst = _entry(robot, layout)
    shutil.copytree(src, dst)
    return dst


def _plan(robot, compiled: bool):
    problem = load_problem(problems_dir() / "open_room.yaml").with_options(time_limit=60.0)
    opts = PlannerOptions(trajopt=TrajoptOptions(compiled=compiled), execution_check=False)
    return Planner(robot, opts).plan(problem)


def test_compiled_and_virtual_machine_give_the_same_motion(robot, point_layout):
    a, b = _plan(robot, True), _plan(robot, False)
    assert a.status == b.status == "solved"
    assert a.path.q.shape == b.path.q.shape
    np.testing.assert_allclose(a.path.q, b.path.q, atol=1e-6)
    np.testing.assert_allclose(a.trajectory.q, b.trajectory.q, atol=1e-6)


def test_pieces_match_their_symbolic_form(robot, point_layout):
    """Every compiled piece evaluates like the SX expression it was generated from."""
    layout, pairs = point_layout
    compiled, ok = pieces.load_pieces(robot, layout, pairs, compiled=True)
    symbolic, _ = pieces.load_pieces(robot, layout, pairs, compiled=False)
    assert ok
    rng = np.random.default_rng(3)
    for kind in pieces.KINDS:
        for fc, fs in zip(compiled[kind], symbolic[kind], strict=True):
            args = [rng.normal(size=fs.size1_in(i)) for i in range(fs.n_in())]
            for u, v in zip(fc.call(args), fs.call(args), strict=True):
                np.testing.assert_allclose(np.asarray(u), np.asarray(v), rtol=1e-12, atol=1e-12)


def test_corrupted_library_is_detected(robot, point_layout, own_cache):
    layout, _ = point_layout
    so = own_cache / "wbmp_pieces.so"
    data = bytearray(so.read_bytes())
    data[len(data) // 2] ^= 0xFF
    so.write_bytes(bytes(data))
    assert cache.load_entry("solver", "pieces", pieces.cache_key(robot, layout), so.name) is None
    assert not own_cache.exists(), "a corrupted entry is removed, never trusted"


def test_stale_metadata_is_detected(robot, point_layout, own_cache):
    layout, _ = point_layout
    meta = json.loads((own_cache / "meta.json").read_text())
    meta["key"]["casadi"] = "0.0.0"
    (own_cache / "meta.json").write_text(json.dumps(meta))
    assert cache.load_entry("solver", "pieces", pieces.cache_key(robot, layout), "x") is None
    assert not own_cache.exists()


def test_failed_self_test_is_detected_and_rebuilt(robot, point_layout, own_cache):
    """A library that loads but computes something else (its recorded outputs disagree)
    is thrown away; loading the pieces again compiles a fresh, working entry."""
    layout, pairs = point_layout
    meta = json.loads((own_cache / "meta.json").read_text())
    meta["self_test"]["wbmp_knot"]["outputs"][0][0] += 1.0
    (own_cache / "meta.json").write_text(json.dumps(meta))
    names = [f"wbmp_{k}{s}" for k in pieces.KINDS for s in ("", "_h")]
    assert pieces._load_library(pieces.cache_key(robot, layout), names) is None
    assert not own_cache.exists()
    funs, ok = pieces.load_pieces(robot, layout, pairs, compiled=True)
    assert ok and (own_cache / "meta.json").exists()
    again = pieces._load_library(pieces.cache_key(robot, layout), names)
    assert again is not None


def test_no_compiler_still_plans(robot, point_layout, tmp_path, monkeypatch, caplog):
    monkeypatch.setenv("WBMP_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("CC", str(tmp_path / "no-such-compiler"))
    nlp_mod.clear_nlp_cache()
    try:
        with caplog.at_level("WARNING", logger="wbmp"):
            sol = _plan(robot, True)
    finally:
        nlp_mod.clear_nlp_cache()
    assert sol.status == "solved"
    assert "no C compiler" in caplog.text
    assert not any(tmp_path.rglob("*.so")), "nothing is compiled without a compiler"


def test_model_build_solver_cache_and_clear(point_layout, tmp_path, monkeypatch, capsys):
    from wbmp.cli import main

    assert main(["model", "build", "--solver-cache"]) == 0  # present: loads in the session
    assert "trajectory optimiser ready" in capsys.readouterr().out
    monkeypatch.setenv("WBMP_CACHE_DIR", str(tmp_path / "c"))
    (tmp_path / "c" / "solver").mkdir(parents=True)
    assert main(["model", "build", "--clear-cache"]) == 0
    assert not (tmp_path / "c").exists()
