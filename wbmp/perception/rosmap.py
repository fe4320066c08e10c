"""ROS map_server 2-D maps (image + YAML): read, extrude into 3-D, slice and write.

Semantics follow map_server's image_loader: the pixel value ``v`` (channels
averaged) is inverted when ``negate: 1``; ``raw`` mode keeps it as is;
otherwise ``p = (255 - v) / 255`` and a cell is occupied (100) when
``p > occupied_thresh``, free (0) when ``p < free_thresh``, and in between unknown
(-1) in ``trinary`` mode (the default) or ``1 + 98 * ratio`` in ``scale`` mode.
Image row 0 is the *top* of the map; ``origin`` [x, y, yaw] is the world pose of
the lower-left corner. Writing follows map_saver: occupied 0, free 254, unknown
205, with thresholds 0.65 / 0.196 (205 decodes as unknown, 254 as free).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from wbmp.errors import InputError
from wbmp.perception.io import read_image, write_pgm


@dataclass(frozen=True, eq=False)
class RosMap:
    """A decoded map: ``data[i, j]`` is cell x-index ``i``, y-index ``j`` (row 0 = bottom).

    Attributes
    ----------
    data : (nx, ny) int16 array
        map_server values: 100 occupied, 0 free, -1 unknown (1..99 in scale mode).
    resolution : float, m per cell
    origin : (3,) array, [x m, y m, yaw rad] of the lower-left corner
    meta : dict, the YAML fields
    """

    data: np.ndarray
    resolution: float
    origin: np.ndarray
    meta: dict = field(default_factory=dict)

    def state(self) -> np.ndarray:
        """int8 (nx, ny): 1 occupied (100), 0 free (0), -1 otherwise."""
        s = np.full(self.data.shape, -1, np.int8)
        s[self.data == 100] = 1
        s[self.data == 0] = 0
        return s

    def counts(self) -> dict:
        """Number of occupied / free / unknown cells."""
        s = self.state()
        return {k: int((s == v).sum()) for k, v in (("occupied", 1), ("free", 0), ("unknown", -1))}

    def lookup(self, xy) -> np.ndarray:
        """State (N,) int8 of the cells holding world points (N, 2); -1 outside the map."""
        xy = np.asarray(xy, float).reshape(-1, 2) - self.origin[:2]
        c, s = np.cos(self.origin[2]), np.sin(self.origin[2])
        loc = np.stack([c * xy[:, 0] + s * xy[:, 1], -s * xy[:, 0] + c * xy[:, 1]], axis=1)
        idx = np.floor(loc / self.resolution).astype(np.int64)
        ok = np.all((idx >= 0) & (idx < np.array(self.data.shape)), axis=1)
        out = np.full(len(xy), -1, np.int8)
        out[ok] = self.state()[idx[ok, 0], idx[ok, 1]]
        return out


def _field(meta, name, kind, path, default=None):
    if name not in meta:
        if default is None:
            raise InputError("missing field", file=path, field=name)
        return default
    try:
        return kind(meta[name])
    except (TypeError, ValueError):
        raise InputError(
            f"expected {kind.__name__}, got {meta[name]!r}", file=path, field=name
        ) from None


def decode_image(img, negate=0, occupied_thresh=0.65, free_thresh=0.196, mode="trinary"):
    """map_server values (H, W) int16 (row 0 = top) of an 8-bit image (H, W[, C])."""
    img = np.asarray(img)
    alpha = None
    if img.ndim == 3:
        if img.shape[2] in (2, 4):
            alpha = img[..., -1]
            img = img[..., :-1]
        v = img.astype(float).mean(axis=2)
    else:
        v = img.astype(float)
    if negate:
        v = 255.0 - v
    if mode == "raw":
        return np.rint(v).astype(np.int16)
    occ = (255.0 - v) / 255.0
    out = np.full(v.shape, -1, np.int16)
    mid = (occ <= occupied_thresh) & (occ >= free_thresh)
    if mode == "scale":
        ratio = (occ - free_thresh) / (occupied_thresh - free_thresh)
        out[mid] = (1 + 98 * ratio[mid]).astype(np.int16)
        if alpha is not None:
            out[mid & (alpha < 255)] = -1
    out[occ > occupied_thresh] = 100
    out[occ < free_thresh] = 0
    return out


def read_map(yaml_path) -> RosMap:
    """Read a map_server YAML and its image (path relative to the YAML)."""
    path = Path(yaml_path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    try:
        meta = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise InputError(f"not valid YAML: {exc}", file=path) from None
    if not isinstance(meta, dict):
        raise InputError("expected a mapping", file=path)
    image = path.parent / _field(meta, "image", str, path)
    res = _field(meta, "resolution", float, path)
    origin = meta.get("origin")
    if not isinstance(origin, list | tuple) or len(origin) != 3:
        raise InputError(f"expected [x, y, yaw], got {origin!r}", file=path, field="origin")
    mode = _field(meta, "mode", str, path, "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise InputError(f"expected trinary, scale or raw, got {mode!r}", file=path, field="mode")
    vals = decode_image(
        read_image(image),
        negate=_field(meta, "negate", int, path, 0),
        occupied_thresh=_field(meta, "occupied_thresh", float, path, 0.65),
        free_thresh=_field(meta, "free_thresh", float, path, 0.196),
        mode=mode,
    )
    data = np.ascontiguousarray(vals[::-1].T)  # (nx, ny), y up
    return RosMap(data, res, np.array(origin, float), meta)


def write_map(yaml_path, state2d, resolution, origin) -> Path:
    """Write a 2-D state map (nx, ny) int8 (1/0/-1) as map_saver PGM + YAML; returns the YAML."""
    path = Path(yaml_path)
    s = np.asarray(state2d)
    img = np.full(s.shape, 205, np.uint8)
    img[s == 1] = 0
    img[s == 0] = 254
    pgm = path.with_suffix(".pgm")
    write_pgm(pgm, np.ascontiguousarray(img.T[::-1]))
    o = [float(x) for x in np.asarray(origin, float).reshape(-1)[:3]]
    o += [0.0] * (3 - len(o))
    meta = {
        "image": pgm.name,
        "resolution": float(resolution),
        "origin": o,
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    path.write_text(yaml.safe_dump(meta, sort_keys=False, default_flow_style=None))
    return path


def extrude_into(grid, rmap: RosMap, wall_height: float = 2.0) -> None:
    """Write a 2-D map into an OccupancyGrid as a prior.

    Occupied cells become occupied voxel columns from z = 0 to ``wall_height``
    (voxels whose centre is below it), free cells free columns over the whole
    height, unknown cells and cells outside the map are left unchanged. Each
    grid column takes the map cell under its centre.
    """
    xs, ys = grid.axis_centres(0), grid.axis_centres(1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    st = rmap.lookup(np.stack([X.ravel(), Y.ravel()], axis=1)).reshape(X.shape)
    zc = grid.axis_centres(2)
    lo = grid.logodds
    lo[st == 0] = grid.l_min
    k = np.flatnonzero(zc < wall_height)
    if k.size:  # the layers below wall_height are a prefix of the grid
        sel = np.nonzero(st == 1)
        lo[sel[0], sel[1], : k[-1] + 1] = grid.l_max


def slice_grid(grid, z_band=(0.05, 0.45)) -> np.ndarray:
    """2-D state (nx, ny) int8 of a grid over a height band [z0, z1] m.

    A column is occupied if any voxel in the band is occupied, free if all of
    them are free, unknown otherwise.
    """
    zc = grid.axis_centres(2)
    band = (zc >= z_band[0]) & (zc <= z_band[1])
    if not band.any():
        raise InputError(f"height band {z_band} holds no voxel centre")
    s = grid.state()[:, :, band]
    out = np.full(s.shape[:2], -1, np.int8)
    out[np.all(s == 0, axis=2)] = 0
    out[np.any(s == 1, axis=2)] = 1
    return out
