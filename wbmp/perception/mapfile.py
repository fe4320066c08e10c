"""A world built once: the versioned ``.npz`` map file of docs/design.md §3.1 (``world.map``).

``wbmp map build P.yaml -o house.npz`` writes one *uncompressed* ``.npz`` archive
(``numpy.load`` reads it as usual) holding:

* ``meta``: JSON text — ``format`` (``"wbmp-map"``), ``version``, the wbmp version,
  ``bounds`` (2, 3) m, ``resolution`` m, ``shape``, ``unknown_as``, ``wall_height``,
  ``sources``: every file the world was built from with its SHA-256, and
  ``content_sha256``: the hash of the arrays below (how world keys identify the file);
* the occupancy log-odds (float32) and the SDF values (float64, m), each stored as
  its distinct z-layers plus a layer index (an extruded 2-D map's log-odds have one
  to three distinct layers; its SDF usually has as many as the grid);
* the base costmap (2-D distance field and blocked mask of the base's height band).

Version 2 stores every member uncompressed, with its data 64-byte aligned in the
file (a zip extra-field pad), so that loading *memory-maps* the arrays
copy-on-write (:func:`map_arrays`): no decompression and no copy, the pages are
read on first touch and a write (a replan's map update) stays private to the
process. The price is size: the SDF is kept whole, 8 bytes a voxel (a 25 × 25 × 2 m
house at 5 cm is ~85 MB, against ~1.4 MB compressed in version 1, which took
~0.3 s to decompress). Layers whose index is not the identity are expanded on
load (cheap: one memory pass).

Loading checks the format and version (an older file is refused with an
:class:`~wbmp.errors.InputError` saying to rebuild it) and, for every source
still present on disk, its hash: a changed source makes the file stale, refused
naming the map file and the changed source.
"""

from __future__ import annotations

import hashlib
import io
import json
import mmap
import os
import struct
import zipfile
from pathlib import Path

import numpy as np
import yaml

from wbmp.errors import InputError
from wbmp.perception.costmap import BaseCostmap
from wbmp.perception.occupancy import OccupancyGrid, OccupancyParams
from wbmp.perception.sdf import SignedDistanceField
from wbmp.perception.world_map import World, sdf_mask
from wbmp.version import __version__

FORMAT = "wbmp-map"
VERSION = 2
#: alignment (bytes) of every member's data in the file (a cache line; >= any dtype's)
ALIGN = 64
#: zip extra-field id of the alignment pad (the one Android's zipalign uses)
_PAD_ID = 0xD935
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
    """Every data file a world spec reads: ROS map YAML and image, frames, clouds, bag, map."""
    files = []
    if world_spec.occupancy_map is not None:
        files.append(Path(world_spec.occupancy_map))
        files.append(_ros_image(Path(world_spec.occupancy_map)))
    files += [Path(f.depth) for f in world_spec.depth_frames]
    files += [Path(c.file) for c in world_spec.point_clouds]
    if getattr(world_spec, "rosbag", None) is not None:
        files += world_spec.rosbag.files()
    if getattr(world_spec, "map", None) is not None:
        files.append(Path(world_spec.map))
    return files


def source_digest(path) -> str:
    """A content digest of a source file, for world keys (memoised like :func:`file_sha256`).

    A version-2 map file is identified by the SHA-256 of its arrays recorded in its
    header when it was written, with its size and modification time (reading its
    header only: hashing ~85 MB at every process start would cost more than loading
    it); any other file by its SHA-256.
    """
    p = Path(path)
    st = p.stat()
    key = ("digest", str(p.resolve()), st.st_size, st.st_mtime_ns)
    if key not in _HASHES:
        content = None
        if zipfile.is_zipfile(p):
            try:
                content = read_meta(p).get("content_sha256")
            except InputError:
                content = None
        _HASHES[key] = (
            file_sha256(p) if content is None else f"map:{content}:{st.st_size}:{st.st_mtime_ns}"
        )
    return _HASHES[key]


def _content_sha256(arrays: dict) -> str:
    """SHA-256 of named arrays: each name, dtype, shape and C-order bytes, in order."""
    h = hashlib.sha256()
    for name, a in arrays.items():
        a = np.ascontiguousarray(a)
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(memoryview(a.reshape(-1)).cast("B"))
    return h.hexdigest()


def _ros_image(yaml_path: Path) -> Path:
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
    """The (nx, ny, nz) array of packed layers: ``layers`` itself when every layer is distinct."""
    index = np.asarray(index)
    if layers.shape[2] == index.size and np.array_equal(index, np.arange(index.size)):
        return layers
    return np.take(layers, index, axis=2)


def write_aligned_npz(path, arrays: dict) -> None:
    """Write ``arrays`` as an uncompressed ``.npz`` whose array data are ``ALIGN``-aligned.

    Each member is a ``.npy`` file stored without compression; a zip extra field
    in its local header pads the member so that the ``.npy`` starts on an ``ALIGN``
    boundary (``numpy.lib.format`` headers are multiples of 64 bytes, so the data
    start on one too). Any zip reader, and ``numpy.load``, read it as usual.
    """
    with open(path, "wb") as fh, zipfile.ZipFile(fh, "w", zipfile.ZIP_STORED) as zf:
        for name, value in arrays.items():
            a = np.asarray(value)
            if a.dtype.hasobject:
                raise ValueError(f"map member {name!r}: object arrays are not stored")
            if not (a.flags.c_contiguous or a.flags.f_contiguous):
                a = np.ascontiguousarray(a)
            fname = f"{name}.npy"
            header = _npy_header(a)
            info = zipfile.ZipInfo(fname, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_STORED
            info.file_size = len(header) + a.nbytes
            zip64 = info.file_size * 1.05 > zipfile.ZIP64_LIMIT  # as ZipFile.open decides
            fixed = 30 + len(fname.encode()) + 4 + (20 if zip64 else 0)
            pad = -(fh.tell() + fixed) % ALIGN
            info.extra = struct.pack("<HH", _PAD_ID, pad) + bytes(pad)
            with zf.open(info, "w") as out:
                out.write(header)
                out.write(memoryview(a.reshape(-1, order="A")).cast("B"))


def _npy_header(a) -> bytes:
    """The ``.npy`` header of array ``a`` (magic, version, dict; a multiple of 64 bytes)."""

    buf = io.BytesIO()
    np.lib.format.write_array_header_2_0(buf, np.lib.format.header_data_from_array_1_0(a))
    return buf.getvalue()


def map_arrays(path) -> dict:
    """Every member of an uncompressed ``.npz`` as an array mapped copy-on-write.

    Returns
    -------
    dict of name -> ndarray
        Plain, writable arrays backed by one private mapping of the file (writes
        never reach the file; the mapping lives as long as any array). A member
        that is compressed or whose data is not aligned for its dtype is read
        (copied) instead.

    Raises
    ------
    InputError
        When the file is not a zip of ``.npy`` members or is truncated.
    """
    path = Path(path)
    out = {}
    try:
        with open(path, "rb") as fh, zipfile.ZipFile(fh) as zf:
            mm = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_COPY)
            for info in zf.infolist():
                if not info.filename.endswith(".npy"):
                    continue
                name = info.filename[:-4]
                if info.compress_type != zipfile.ZIP_STORED:
                    with zf.open(info) as f:
                        out[name] = np.lib.format.read_array(f, allow_pickle=False)
                    continue
                out[name] = _mapped_member(fh, mm, info)
    except (OSError, ValueError, zipfile.BadZipFile, struct.error) as exc:
        raise InputError(f"cannot read the map file: {exc}", file=path) from None
    return out


def _mapped_member(fh, mm, info) -> np.ndarray:
    """The array of the stored ``.npy`` member ``info``, a view of the mapping ``mm``."""
    fh.seek(info.header_offset)
    local = fh.read(30)
    if local[:4] != b"PK\x03\x04":
        raise ValueError(f"{info.filename}: bad local header")
    n_name, n_extra = struct.unpack("<HH", local[26:30])
    fh.seek(info.header_offset + 30 + n_name + n_extra)
    major, _ = np.lib.format.read_magic(fh)
    fmt = np.lib.format
    read = fmt.read_array_header_1_0 if major == 1 else fmt.read_array_header_2_0
    shape, fortran, dtype = read(fh)
    if dtype.hasobject:
        raise ValueError(f"{info.filename}: object arrays are refused")
    offset = fh.tell()
    count = int(np.prod(shape, dtype=np.int64))
    if offset + count * dtype.itemsize > len(mm):
        raise ValueError(f"{info.filename}: truncated (the file ends inside the array)")
    a = np.frombuffer(mm, dtype=dtype, count=count, offset=offset)
    if offset % dtype.alignment:
        a = a.copy()
    return a.reshape(shape, order="F" if fortran else "C")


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
    arrays = {
        "logodds_layers": lo_layers,
        "logodds_index": lo_index,
        "sdf_layers": sdf_layers,
        "sdf_index": sdf_index,
        "sdf_origin": world.sdf.origin,
        "costmap_dist": costmap.dist,
        "costmap_blocked": costmap.blocked,
        "costmap_origin": costmap.origin,
    }
    meta["content_sha256"] = _content_sha256(arrays)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp.npz")
    write_aligned_npz(tmp, {"meta": np.array(json.dumps(meta)), **arrays})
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
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(f"not a wbmp map file (.npz): {exc}", file=path) from None
    if meta.get("format") != FORMAT:
        raise InputError(f"not a wbmp map file (format {meta.get('format')!r})", file=path)
    if meta.get("version") != VERSION:
        raise InputError(
            f"map file format version {meta.get('version')!r} (an older wbmp's), this wbmp "
            f"reads version {VERSION} (uncompressed, memory-mapped): rebuild it with "
            f"`wbmp map build PROBLEM.yaml -o {path.name}`",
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
    f = map_arrays(path)
    missing = [k for k in _ARRAYS if k not in f]
    if missing:
        raise InputError(f"map file lacks {', '.join(missing)}: rebuild it", file=path)
    grid = OccupancyGrid(
        np.asarray(meta["bounds"][0]),
        meta["resolution"],
        meta["shape"],
        OccupancyParams(*meta["params"]),
        logodds=_unpack_layers(f["logodds_layers"], f["logodds_index"]),
    )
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


#: the array members of a version-2 map file
_ARRAYS = (
    "logodds_layers",
    "logodds_index",
    "sdf_layers",
    "sdf_index",
    "sdf_origin",
    "costmap_dist",
    "costmap_blocked",
    "costmap_origin",
)
