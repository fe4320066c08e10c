"""ROS map_server maps: decoding, row flip, extrusion, map_saver writing (item 5)."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

from wbmp.perception.occupancy import OccupancyGrid
from wbmp.perception.rosmap import extrude_into, read_map, slice_grid, write_map

ROOT = Path(__file__).parents[1]
MAPS = [
    ROOT / "problems" / "maps" / "aws_small_house" / "map.yaml",
    ROOT / "tests" / "data" / "maps" / "tb3_world" / "map.yaml",
    ROOT / "tests" / "data" / "maps" / "nav2_depot" / "depot.yaml",
    ROOT / "tests" / "data" / "maps" / "willow_2010" / "willow-2010-02-18-0.10.yaml",
]


def expected_counts(yaml_path, negate=None):
    """Counts straight from the pixel values (Pillow decode), map_server trinary rule."""
    meta = yaml.safe_load(Path(yaml_path).read_text())
    v = np.array(Image.open(Path(yaml_path).parent / meta["image"]).convert("L"), float)
    neg = meta.get("negate", 0) if negate is None else negate
    p = v / 255.0 if neg else (255.0 - v) / 255.0
    occ = int((p > meta["occupied_thresh"]).sum())
    free = int((p < meta["free_thresh"]).sum())
    return {"occupied": occ, "free": free, "unknown": v.size - occ - free}


@pytest.mark.parametrize("path", MAPS, ids=lambda p: p.parent.name)
def test_shared_maps_decode_with_their_thresholds(path):
    m = read_map(path)
    assert m.counts() == expected_counts(path)
    img = np.array(Image.open(path.parent / m.meta["image"]).convert("L"))
    assert m.data.shape == (img.shape[1], img.shape[0])


def test_willow_grey_walls_are_unknown():
    m = read_map(MAPS[3])
    c = m.counts()
    assert c["unknown"] > 100 * c["occupied"]  # as the data README warns


def test_negate_and_scale_modes(tmp_path):
    src = MAPS[1]
    meta = yaml.safe_load(src.read_text())
    (tmp_path / "map.pgm").write_bytes((src.parent / meta["image"]).read_bytes())
    neg = dict(meta, negate=1)
    (tmp_path / "neg.yaml").write_text(yaml.safe_dump(neg))
    assert read_map(tmp_path / "neg.yaml").counts() == expected_counts(src, negate=1)
    sc = dict(meta, mode="scale")
    (tmp_path / "sc.yaml").write_text(yaml.safe_dump(sc))
    m = read_map(tmp_path / "sc.yaml")
    mid = (m.data > 0) & (m.data < 100)
    assert mid.sum() == expected_counts(src)["unknown"]  # 205-grey cells get 1..99 values


def test_row_flip_and_origin(tmp_path):
    img = np.full((3, 4), 254, np.uint8)
    img[0, 0] = 0  # top-left pixel occupied
    Image.fromarray(img).save(tmp_path / "m.pgm")
    meta = {
        "image": "m.pgm",
        "resolution": 0.5,
        "origin": [1.0, 2.0, 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(meta))
    m = read_map(tmp_path / "m.yaml")
    assert m.state()[0, 2] == 1 and m.state().sum() == 1
    # the top-left pixel covers x in [1, 1.5], y in [3, 3.5] (lower-left corner at the origin)
    assert m.lookup([[1.25, 3.25], [1.25, 2.25], [0.9, 3.25]]).tolist() == [1, 0, -1]


@pytest.mark.parametrize("path", MAPS[:3], ids=lambda p: p.parent.name)
def test_write_read_round_trip(tmp_path, path):
    m = read_map(path)
    y = write_map(tmp_path / "out.yaml", m.state(), m.resolution, m.origin)
    m2 = read_map(y)
    assert np.array_equal(m2.state(), m.state())
    assert m2.resolution == m.resolution and np.allclose(m2.origin, m.origin)


def test_extrude_and_slice_round_trip(tmp_path):
    m = read_map(MAPS[1])  # tb3_world, 0.05 m, origin (-10, -10)
    grid = OccupancyGrid.from_bounds([[-10, -10, 0], [9.2, 9.2, 1.0]], 0.05)
    extrude_into(grid, m, wall_height=0.5)
    s = grid.state()
    assert np.array_equal(s[:, :, 0], m.state())  # same cells, unknown stays unknown
    assert (s[:, :, :10] == m.state()[:, :, None]).all()  # 10 layers below 0.5 m
    assert not (s[:, :, 10:] == 1).any()  # nothing occupied above the wall height
    band = slice_grid(grid, (0.05, 0.45))
    assert np.array_equal(band, m.state())
    y = write_map(tmp_path / "slice.yaml", band, grid.resolution, [*grid.origin[:2], 0.0])
    assert np.array_equal(read_map(y).state(), band)
