"""``world_cache.world_key``: equal exactly when ``build_world`` would build the same world."""

from __future__ import annotations

import dataclasses
import shutil

import numpy as np
import yaml

from wbmp.paths import problems_dir
from wbmp.perception import build_world
from wbmp.perception.world_cache import world_key
from wbmp.problem import load_problem
from wbmp.robot import load_robot

HOUSE = problems_dir() / "house_counter.yaml"


def _copy_house(tmp_path, name="p.yaml", edit=None):
    """house_counter with its ROS map copied next to it (the same bytes, another path)."""
    maps = tmp_path / "maps"
    if not maps.exists():
        shutil.copytree(problems_dir() / "maps" / "aws_small_house", maps)
    doc = yaml.safe_load(HOUSE.read_text())
    doc["world"]["occupancy_map"] = "maps/map.yaml"
    if edit:
        edit(doc)
    (tmp_path / name).write_text(yaml.safe_dump(doc))
    return load_problem(tmp_path / name)


def test_key_follows_content_not_path_nor_goal(tmp_path):
    here = load_problem(HOUSE)
    there = _copy_house(tmp_path)
    assert world_key(there) == world_key(here)
    other_goal = here.with_goal(end_effector={"position": [2.9, 0.6, 0.9]})
    assert world_key(other_goal) == world_key(here)
    exact_seed = here.with_options(seed=7)  # exact sensing: no noise, the seed is not read
    assert world_key(exact_seed) == world_key(here)


def test_key_changes_with_the_map_bytes_and_the_world_section(tmp_path):
    base = _copy_house(tmp_path)
    key = world_key(base)
    pgm = tmp_path / "maps" / "map.pgm"
    data = bytearray(pgm.read_bytes())
    data[-1] ^= 0xFF  # one pixel of the image
    pgm.write_bytes(bytes(data))
    assert world_key(_copy_house(tmp_path, "q.yaml")) != key

    def taller(doc):
        doc["world"]["wall_height"] = 1.5

    assert world_key(_copy_house(tmp_path, "r.yaml", taller)) not in (key, world_key(base))


def test_simulated_kinect_keys_on_the_seed_and_the_world_it_builds():
    p = load_problem(problems_dir() / "sim_kinect_room.yaml")
    assert p.world.sensing.mode == "kinect" and p.world.obstacles
    assert world_key(p.with_options(seed=p.options.seed + 1)) != world_key(p)
    assert world_key(p.with_options(knots=30)) == world_key(p)
    robot = load_robot(p.robot_path)
    a, b = (
        build_world(p, robot),
        build_world(p.with_options(knots=30), robot),
    )  # equal keys: equal worlds
    assert np.array_equal(a.grid.logodds, b.grid.logodds)


def test_simulated_kinect_without_views_keys_on_the_start():
    """With no ``sensing.views`` the one Kinect view is taken at the start base."""
    p = load_problem(problems_dir() / "sim_kinect_room.yaml")
    p = p.with_world(sensing=dataclasses.replace(p.world.sensing, views=()))
    moved = p.with_start(base=(p.start.base[0] + 0.5, *p.start.base[1:]))
    robot = load_robot(p.robot_path)
    a, b = build_world(p, robot), build_world(moved, robot)
    assert not np.array_equal(a.grid.logodds, b.grid.logodds)  # different worlds ...
    assert world_key(moved) != world_key(p)  # ... so different keys
