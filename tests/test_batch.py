"""``wbmp solve P1 P2 … -o DIR/``: bad input stops the batch before planning, naming the file."""

from __future__ import annotations

import shutil
from pathlib import Path

from wbmp.cli import main

DATA = Path(__file__).parent / "data"
GOOD = DATA / "problems" / "minimal.yaml"
BAD = DATA / "bad_problems" / "bounds_flat.yaml"


def _err(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_a_bad_file_is_named_and_nothing_is_planned(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["solve", str(GOOD), str(BAD), "-o", f"{out}/"]) == 2
    err = _err(capsys)
    assert str(BAD) in err and "world.bounds" in err
    assert not out.exists() or not list(out.iterdir())


def test_two_problems_writing_one_file_is_bad_input(tmp_path, capsys):
    other = tmp_path / "x" / GOOD.name
    other.parent.mkdir()
    shutil.copy(GOOD, other)
    assert main(["solve", str(GOOD), str(other), "-o", f"{tmp_path}/out/"]) == 2
    assert "minimal.json" in _err(capsys)


def test_single_file_options_are_refused_in_a_batch(tmp_path, capsys):
    argv = ["solve", str(GOOD), str(BAD), "-o", f"{tmp_path}/", "--csv", "t.csv"]
    assert main(argv) == 2
    assert "--csv" in _err(capsys)
