"""A map built once (`wbmp map build`, world.map): equal to a fresh build, refused when stale."""

import shutil
from pathlib import Path

import numpy as np
import pytest
import yaml

from wbmp.cli import main
from wbmp.errors import InputError
from wbmp.perception import build_world
from wbmp.perception.costmap import BaseCostmap
from wbmp.perception.mapfile import load_map
from wbmp.perception.world_cache import WorldCache, world_key
from wbmp.perception.world_map import sdf_mask
from wbmp.problem import load_problem

DATA = Path(__file__).parent / "data"


@pytest.fixture()
def house(tmp_path):
    """A ROS-map problem with its map copied to tmp (so tests may edit the map)."""
    shutil.copytree(DATA / "maps/tb3_world", tmp_path / "maps/tb3_world")
    d = yaml.safe_load((DATA / "perception_problems/ros_map.yaml").read_text())
    d["world"]["occupancy_map"] = "maps/tb3_world/map.yaml"
    p = tmp_path / "house.yaml"
    p.write_text(yaml.safe_dump(d))
    return p


def with_map(src: Path, npz: Path, name: str, **world) -> Path:
    """A copy of problem ``src`` that uses the prebuilt ``npz`` (and optional world fields)."""
    d = yaml.safe_load(src.read_text())
    w = {"map": npz.name, **world}
    w.update({k: d["world"][k] for k in ("obstacles",) if k in d["world"]})
    d["world"] = w
    out = src.parent / name
    out.write_text(yaml.safe_dump(d))
    return out


def test_world_from_npz_equals_the_fresh_build(house, capsys):
    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    assert "world.map" in capsys.readouterr().out
    fresh = build_world(load_problem(house))
    p2 = load_problem(with_map(house, npz, "uses_map.yaml"))
    assert np.allclose(p2.world.bounds[0], fresh.bounds[0])
    assert np.allclose(p2.world.bounds[1], fresh.bounds[1])
    assert p2.world.resolution == fresh.resolution
    loaded = build_world(p2)
    assert loaded.grid.shape == fresh.grid.shape
    assert np.array_equal(loaded.grid.logodds, fresh.grid.logodds)
    assert np.array_equal(loaded.sdf.values, fresh.sdf.values)
    assert np.array_equal(loaded.sdf.origin, fresh.sdf.origin)
    assert loaded.unknown_as == fresh.unknown_as == "occupied"
    g = fresh.grid
    cm = BaseCostmap.from_mask3d(sdf_mask(g, fresh.unknown_as), g.origin, g.resolution)
    assert np.array_equal(loaded.costmap.dist, cm.dist)
    assert np.array_equal(loaded.costmap.blocked, cm.blocked)
    # the file stores distinct z-layers: far smaller than the raw arrays
    assert npz.stat().st_size < 0.1 * fresh.sdf.values.nbytes


def test_stale_map_is_refused_naming_the_file(house):
    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    uses = with_map(house, npz, "uses_map.yaml")
    pgm = house.parent / "maps/tb3_world/map.pgm"
    data = bytearray(pgm.read_bytes())
    data[-10] = 255 - data[-10]  # one pixel changed
    pgm.write_bytes(bytes(data))
    with pytest.raises(InputError, match="stale map") as err:
        build_world(load_problem(uses))
    assert str(npz) in str(err.value) and "map.pgm" in str(err.value)
    # and the CLI says it in one line with exit code 2
    assert main(["solve", str(uses), "-o", str(house.parent / "s.json")]) == 2


def test_bounds_or_resolution_unlike_the_file_are_refused(house):
    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    bad = with_map(house, npz, "bad_bounds.yaml", bounds=[[-4, -5, 0], [5, 5, 2]])
    with pytest.raises(InputError, match="differ from the map file") as err:
        load_problem(bad)
    assert "world.bounds" in str(err.value) and str(npz) in str(err.value)
    bad = with_map(house, npz, "bad_res.yaml", resolution=0.1)
    with pytest.raises(InputError, match="differs from the map file"):
        load_problem(bad)
    ok = with_map(house, npz, "same.yaml", bounds=[[-5, -5, 0], [5, 5, 2]], resolution=0.05)
    assert load_problem(ok).world.map == npz
    both = with_map(house, npz, "both.yaml", occupancy_map="maps/tb3_world/map.yaml")
    with pytest.raises(InputError, match="replaces occupancy_map"):
        load_problem(both)


def test_not_a_map_file_is_refused(house, tmp_path):
    junk = tmp_path / "junk.npz"
    np.savez(junk, a=np.zeros(3))
    with pytest.raises(InputError, match="not a wbmp map file") as err:
        load_map(junk)
    assert str(junk) in str(err.value)


def test_one_world_per_map_source(house):
    p1 = load_problem(house)
    p2 = p1.with_goal(base=(1.5, 0.5, None))  # another goal in the same map
    assert world_key(p1) == world_key(p2)
    cache = WorldCache()
    w1, built1 = cache.get(p1)
    w2, built2 = cache.get(p2)
    assert built1 and not built2 and w1 is w2 and cache.builds == 1
    # another resolution is another world
    assert world_key(p1.with_world(resolution=0.1)) != world_key(p1)
    # an edited map file is another source: rebuilt, not served stale
    pgm = house.parent / "maps/tb3_world/map.pgm"
    data = bytearray(pgm.read_bytes())
    data[-10] = 255 - data[-10]
    pgm.write_bytes(bytes(data))
    w3, built3 = cache.get(p1)
    assert built3 and w3 is not w1
