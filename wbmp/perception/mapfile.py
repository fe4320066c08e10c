"""A world built once: the versioned ``.npz`` map file of docs/design.md §3.1 (``world.map``).

``wbmp map build P.yaml -o house.npz`` writes, in one ``numpy.savez_compressed``
archive:

* ``meta``: JSON text — ``format`` (``"wbmp-map"``), ``version``, the wbmp version,
  ``bounds`` (2, 3) m, ``resolution`` m, ``shape``, ``unknown_as``, ``wall_height``,
  and ``sources``: every file the world was built from with its SHA-256;
* the occupancy log-odds (float32) and the SDF values (float64, m), each stored as
  its distinct z-layers plus a layer index (an extruded 2-D map has two or three
  distinct layers, so a 25 × 25 m house is a few hundred kB and loads in tens of ms);
* the base costmap (2-D distance field and blocked mask of the base's height band).

Loading checks the format and version and, for every source still present on
disk, its hash: a changed source makes the file stale, refused with an
:class:`~wbmp.errors.InputError` naming the map file and the changed source.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.costmap import BaseCostmap
from wbmp.perception.occupancy import OccupancyGrid, OccupancyParams
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.world_map import World, sdf_mask
from wbmp.version import __version__

FORMAT = "wbmp-map"
VERSION = 1
_HASHES: dict = {}


def file_sha256(path) -> str:
    """SHA-256 hex digest of a file (memoised on path, size and modification time)."""
    p = Path(path)
    st = p.stat()
    key = (str(p.resolve()), st.st_size, st.st_mtime_ns)
    if key not in _HASHES:
        h = hashlib.sha256()
        with open(p, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 20), b""):
                h.update(chunk)
        _HASHES[key] = h.hexdigest()
    return _HASHES[key]


def source_files(world_spec) -> list[Path]:
    """Every data file a world spec reads: ROS map YAML and image, depth frames, clouds, map."""
    files = []
    if world_spec.occupancy_map is not None:
        files.append(Path(world_spec.occupancy_map))
        files.append(_ros_image(Path(world_spec.occupancy_map)))
    files += [Path(f.depth) for f in world_spec.depth_frames]
    files += [Path(c.file) for c in world_spec.point_clouds]
    if getattr(world_spec, "map", None) is not None:
        files.append(Path(world_spec.map))
    return files


def _ros_image(yaml_path: Path) -> Path:
    import yaml

    try:
        meta = yaml.safe_load(yaml_path.read_text()) or {}
        return yaml_path.parent / str(meta["image"])
    except (OSError, yaml.YAMLError, KeyError, TypeError) as exc:
        raise InputError(f"cannot read the map's image name: {exc}", file=yaml_path) from None


def _pack_layers(a) -> tuple[np.ndarray, np.ndarray]:
    """Distinct z-layers (nx, ny, U) of ``a`` (nx, ny, nz) and the layer index (nz,)."""
    keys, index, layers = {}, [], []
    for k in range(a.shape[2]):
        lay = np.ascontiguousarray(a[:, :, k])
        h = hashlib.blake2b(lay.tobytes(), digest_size=16).digest()
        if h not in keys:
            keys[h] = len(layers)
            layers.append(lay)
        index.append(keys[h])
    return np.stack(layers, axis=2), np.asarray(index, np.int32)


def _unpack_layers(layers, index) -> np.ndarray:
    return np.take(layers, index, axis=2)


def save_map(world, path, sources=(), costmap=None) -> Path:
    """Write ``world`` (a :class:`wbmp.perception.World`) to a versioned ``.npz`` map file.

    Parameters
    ----------
    world : World
    path : path-like
        Output file (``.npz``); written atomically (temporary file, then renamed).
    sources : iterable of path-like
        The files the world was built from (hashed into the file).
    costmap : wbmp.perception.costmap.BaseCostmap, optional
        The base costmap of the world (built when None).
    """
    path = Path(path)
    if costmap is None:
        costmap = world_costmap(world)
    g = world.grid
    meta = {
        "format": FORMAT,
        "version": VERSION,
        "wbmp_version": __version__,
        "bounds": np.asarray(g.bounds, float).tolist(),
        "resolution": float(g.resolution),
        "shape": [int(s) for s in g.shape],
        "unknown_as": world.unknown_as,
        "wall_height": float(world.wall_height or 0.0),
        "params": [float(x) for x in _params(g)],
        "sources": [{"path": str(Path(s).resolve()), "sha256": file_sha256(s)} for s in sources],
    }
    lo_layers, lo_index = _pack_layers(g.logodds)
    sdf_layers, sdf_index = _pack_layers(world.sdf.values)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.npz")
    np.savez_compressed(
        tmp,
        meta=np.array(json.dumps(meta)),
        logodds_layers=lo_layers,
        logodds_index=lo_index,
        sdf_layers=sdf_layers,
        sdf_index=sdf_index,
        sdf_origin=world.sdf.origin,
        costmap_dist=costmap.dist,
        costmap_blocked=costmap.blocked,
        costmap_origin=costmap.origin,
    )
    os.replace(tmp, path)
    return path


def _params(grid):
    p = grid.params
    return (p.p_hit, p.p_miss, p.p_min, p.p_max, p.occupied_thresh, p.free_thresh)


def world_costmap(world):
    """The base costmap of a world (the planner's 2-D field of the base's height band)."""
    g = world.grid
    return BaseCostmap.from_mask3d(sdf_mask(g, world.unknown_as), g.origin, g.resolution)


def read_meta(path) -> dict:
    """The ``meta`` header of a map file, checked for format and version (cheap: no arrays)."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as f:
            if "meta" not in f.files:
                raise InputError("not a wbmp map file (no 'meta' entry)", file=path)
            meta = json.loads(str(f["meta"]))
    except (OSError, ValueError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"not a wbmp map file (.npz): {exc}", file=path) from None
    if meta.get("format") != FORMAT:
        raise InputError(f"not a wbmp map file (format {meta.get('format')!r})", file=path)
    if meta.get("version") != VERSION:
        raise InputError(
            f"map file format version {meta.get('version')!r}, this wbmp reads version "
            f"{VERSION}: rebuild it with `wbmp map build`",
            file=path,
        )
    return meta


def check_sources(path, meta) -> None:
    """Raise when a source recorded in ``meta`` still exists but its content changed."""
    for src in meta.get("sources", []):
        p = Path(src["path"])
        if p.is_file() and file_sha256(p) != src["sha256"]:
            raise InputError(
                f"stale map: its source {p} changed since the map was built; "
                f"rebuild it with `wbmp map build`",
                file=path,
            )


def load_map(path, primitives=()):
    """Load a map file as a :class:`wbmp.perception.World` (checked, see the module docstring).

    Parameters
    ----------
    path : path-like
    primitives : list of Box / Cylinder / Sphere
        Ground truth to attach (the problem's obstacles; not part of the map).
    """
    path = Path(path)
    meta = read_meta(path)
    check_sources(path, meta)
    with np.load(path, allow_pickle=False) as f:
        grid = OccupancyGrid(
            np.asarray(meta["bounds"][0]),
            meta["resolution"],
            meta["shape"],
            OccupancyParams(*meta["params"]),
        )
        grid.logodds[...] = _unpack_layers(f["logodds_layers"], f["logodds_index"])
        sdf = SignedDistanceField(
            _unpack_layers(f["sdf_layers"], f["sdf_index"]), f["sdf_origin"], meta["resolution"]
        )
        cm = BaseCostmap(
            f["costmap_dist"], f["costmap_origin"], meta["resolution"], f["costmap_blocked"]
        )
    wall = meta["wall_height"] or None
    unknown = meta["unknown_as"]
    prims = list(primitives)
    return World(grid.bounds, grid.resolution, grid, sdf, prims, [], {}, unknown, cm, wall)
