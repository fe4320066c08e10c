"""A map built once (`wbmp map build`, world.map): equal to a fresh build, refused when stale."""

import json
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
from wbmp.perception.world_cache import world_key
from wbmp.perception.world_map import sdf_mask
from wbmp.planning.index import IndexedWorlds
from wbmp.problem import load_problem
from wbmp.robot import load_robot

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
    assert loaded.sdf.values.dtype == fresh.sdf.values.dtype
    assert loaded.grid.logodds.dtype == fresh.grid.logodds.dtype
    # uncompressed: the SDF once, the log-odds as their distinct layers (few in an extruded map)
    n_layers = len({fresh.grid.logodds[:, :, k].tobytes() for k in range(g.shape[2])})
    assert n_layers < g.shape[2]
    raw = fresh.sdf.values.nbytes + n_layers * fresh.grid.logodds[:, :, 0].nbytes
    assert raw < npz.stat().st_size < raw + cm.dist.nbytes + cm.blocked.nbytes + 20_000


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
    cache = IndexedWorlds()
    robot = load_robot(p1.robot_path)
    w1, built1 = cache.get(p1, robot)
    w2, built2 = cache.get(p2, robot)
    assert built1 and not built2 and w1 is w2 and cache.builds == 1
    # another resolution is another world
    assert world_key(p1.with_world(resolution=0.1)) != world_key(p1)
    # an edited map file is another source: rebuilt, not served stale
    pgm = house.parent / "maps/tb3_world/map.pgm"
    data = bytearray(pgm.read_bytes())
    data[-10] = 255 - data[-10]
    pgm.write_bytes(bytes(data))
    w3, built3 = cache.get(p1, robot)
    assert built3 and w3 is not w1


def test_map_arrays_are_mapped_copy_on_write(house):
    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    before = npz.read_bytes()
    w = load_map(npz)
    v = w.sdf.values
    assert not v.flags.owndata and v.flags.writeable  # a view of the file's mapping
    assert v.ctypes.data % 64 == 0 and w.costmap.dist.ctypes.data % 64 == 0
    v0 = float(v[3, 4, 5])
    v[3, 4, 5] = 42.0  # a replan's map update: private to this process
    w.grid.logodds[...] = 1.0
    assert npz.read_bytes() == before
    again = load_map(npz)
    assert float(again.sdf.values[3, 4, 5]) == v0 and float(again.grid.logodds.max()) != 1.0
    # an ordinary .npz for any zip reader: numpy reads the same arrays
    with np.load(npz) as f:
        assert np.array_equal(f["sdf_layers"], again.sdf.values)
        assert np.array_equal(f["costmap_dist"], again.costmap.dist)


def test_old_format_and_truncated_files_are_refused(house, tmp_path):
    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    with np.load(npz) as f:
        arrays = {k: f[k] for k in f.files}
    meta = json.loads(str(arrays["meta"]))
    old = tmp_path / "old.npz"
    np.savez_compressed(old, **{**arrays, "meta": np.array(json.dumps({**meta, "version": 1}))})
    with pytest.raises(InputError, match="format version 1") as err:
        load_map(old)
    assert str(old) in str(err.value) and "rebuild it with `wbmp map build" in str(err.value)
    cut = tmp_path / "cut.npz"
    data = npz.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputError) as err:
        load_map(cut)
    assert str(cut) in str(err.value)


def test_world_key_of_a_map_file_reads_its_header_and_follows_rewrites(house):
    """The key of a problem using a map file comes from the content hash in its header (no
    hashing of the ~MB of arrays at every process start); the hash matches the arrays, and a
    rewritten file (new content or only a new modification time) gives another key."""
    import hashlib
    import os

    from wbmp.perception.mapfile import read_meta

    npz = house.parent / "house.npz"
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    uses = load_problem(with_map(house, npz, "uses_map.yaml"))
    other_goal = uses.with_goal(base=(1.5, 0.5, None))
    assert world_key(other_goal) == world_key(uses)
    meta = read_meta(npz)
    h = hashlib.sha256()
    with np.load(npz) as f:
        for name in [n for n in f.files if n != "meta"]:
            a = np.ascontiguousarray(f[name])
            h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
            h.update(a.tobytes())
    assert meta["content_sha256"] == h.hexdigest()
    key = world_key(uses)
    st = npz.stat()
    os.utime(npz, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))  # same bytes, rewritten later
    assert world_key(load_problem(house.parent / "uses_map.yaml")) != key
    # another map (an edited source rebuilt) is another world
    d = yaml.safe_load(house.read_text())
    d["world"]["wall_height"] = 0.6
    house.write_text(yaml.safe_dump(d))
    assert main(["map", "build", str(house), "-o", str(npz)]) == 0
    assert read_meta(npz)["content_sha256"] != meta["content_sha256"]
