"""`wbmp model info` and `wbmp model build [--check]`."""

import shutil

import pytest

from wbmp.cli import main
from wbmp.paths import models_dir
from wbmp.robot import model_gen

FILES = ("robuter_ulm.urdf", "robuter_ulm.yaml")


def test_committed_model_files_are_fresh():
    fresh = {
        "robuter_ulm.urdf": model_gen.build_urdf(),
        "robuter_ulm.yaml": model_gen.build_model_yaml(),
    }
    for name in FILES:
        assert (models_dir() / name).read_text() == fresh[name], f"{name} is stale"
    assert model_gen.stale_models(models_dir()) == []


def test_build_check_passes_on_the_repo(capsys):
    assert main(["model", "build", "--check"]) == 0
    assert "up to date" in capsys.readouterr().out


def test_build_check_fails_on_a_modified_copy(tmp_path, capsys):
    for name in FILES:
        shutil.copy(models_dir() / name, tmp_path / name)
    assert main(["model", "build", "--check", "-o", str(tmp_path)]) == 0
    yml = tmp_path / "robuter_ulm.yaml"
    yml.write_text(yml.read_text().replace("half_track: 0.28", "half_track: 0.30"))
    capsys.readouterr()
    assert main(["model", "build", "--check", "-o", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "robuter_ulm.yaml" in out and "robuter_ulm.urdf" not in out
    (tmp_path / "robuter_ulm.urdf").unlink()
    assert main(["model", "build", "--check", "-o", str(tmp_path)]) == 1


def test_build_writes_loadable_files(tmp_path):
    out = tmp_path / "m"
    assert main(["model", "build", "-o", str(out)]) == 0
    for name in FILES:
        assert (out / name).read_text() == (models_dir() / name).read_text()
    assert main(["model", "build", "--check", "-o", str(out)]) == 0


def test_info_prints_dof_limits_lengths_reach_sensors(capsys):
    assert main(["model", "info", "--samples", "3000"]) == 0
    out = capsys.readouterr().out
    assert "DoF: 9" in out
    for text in ("ulm_q1", "-95.0", "96.0", "-1.6581", "1.6755", "ulm_q3", "160.0", "2.7925"):
        assert text in out
    assert "a3 = 0.402 m" in out and "deff = 0.22 m" in out
    reach = float(out.split("reach: ")[1].split(" m")[0])
    # shoulder -> tool is at most |(a3, d3)| + d4 + deff = 1.0266 m
    assert 0.95 < reach <= 0.41758 + 0.389 + 0.220 + 1e-6
    assert "640x480" in out and "0.8-4.0 m" in out and "fx 525.0" in out
    assert "sonars: 24" in out


def test_model_without_subcommand_is_usage_error(capsys):
    assert main(["model"]) == 2


@pytest.mark.parametrize("robot", ["no_such_robot"])
def test_info_unknown_robot_is_input_error(robot, capsys):
    assert main(["model", "info", "--robot", robot]) == 2
    assert "unknown robot model" in capsys.readouterr().err
