"""Readers for depth images, pose lists and point clouds.

Library choices: 16-bit PNG through Pillow (mode ``I;16``); PGM parsed here (a
20-line header parser, so that 16-bit big-endian depth and 8-bit maps read the
same way without Pillow's mode guessing); PLY through ``plyfile`` (ascii and both
binary byte orders); PCD through ``pypcd4`` (ascii, binary, binary_compressed/LZF,
maintained, numpy-native).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.camera import KinectIntrinsics
from wbmp.transforms import matrix_to_quat_wxyz, pose_xyzw_to_matrix, wxyz_to_xyzw


def read_pgm(path) -> np.ndarray:
    """Read a binary (P5) or ascii (P2) PGM image.

    Returns
    -------
    (H, W) uint8 array (maxval < 256) or uint16 array (big-endian samples decoded).
    """
    path = Path(path)
    data = path.read_bytes()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            while pos < len(data) and data[pos : pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos : pos + 1].isspace():
            pos += 1
        if start == pos:
            raise InputError("truncated PGM header", file=path)
        tokens.append(data[start:pos].decode("ascii"))
    magic, w, h, maxval = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == "P2":
        vals = np.array(data[pos:].split(), dtype=np.int64)[: w * h]
        return vals.reshape(h, w).astype(np.uint16 if maxval > 255 else np.uint8)
    if magic != "P5":
        raise InputError(f"expected a P5 or P2 PGM, found magic {magic!r}", file=path)
    pos += 1  # single whitespace after maxval
    dtype = np.dtype(">u2") if maxval > 255 else np.dtype("u1")
    n = w * h * dtype.itemsize
    if len(data) - pos < n:
        raise InputError(f"PGM data has {len(data) - pos} bytes, expected {n}", file=path)
    img = np.frombuffer(data, dtype=dtype, count=w * h, offset=pos).reshape(h, w)
    return img.astype(np.uint16 if maxval > 255 else np.uint8)


def write_pgm(path, img) -> None:
    """Write a (H, W) uint8 or uint16 array as a binary PGM (16-bit big-endian)."""
    img = np.asarray(img)
    maxval = 65535 if img.dtype == np.uint16 else 255
    dtype = ">u2" if maxval > 255 else "u1"
    header = f"P5\n{img.shape[1]} {img.shape[0]}\n{maxval}\n".encode("ascii")
    Path(path).write_bytes(header + img.astype(dtype).tobytes())


def read_image(path) -> np.ndarray:
    """Read a PGM/PNG/other image as a numpy array (uint8 or uint16 for 16-bit PNG)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    if path.suffix.lower() in (".pgm", ".pnm"):
        return read_pgm(path)
    # lazy: Pillow loads only for images
    from PIL import Image

    with Image.open(path) as im:
        if im.mode in ("I;16", "I;16B", "I;16L"):
            return np.array(im, dtype=np.uint16)
        if im.mode == "I":
            return np.array(im).astype(np.uint16)
        return np.array(im)


def read_depth(path, depth_scale: float | None = None) -> np.ndarray:
    """Read a depth image in metres (0 = no reading).

    Parameters
    ----------
    path : path-like
        ``.png`` (uint16), ``.pgm`` (16-bit big-endian) or ``.npy`` (float, metres).
    depth_scale : float, optional
        Stored units per metre: 5000 for TUM PNGs, 1000 for millimetre files
        (default for PNG/PGM), ignored for ``.npy``.

    Returns
    -------
    (H, W) float64 array, m
    """
    path = Path(path)
    if path.suffix.lower() == ".npy":
        if not path.is_file():
            raise InputError("file not found", file=path)
        d = np.asarray(np.load(path), dtype=float)
        if d.ndim != 2:
            raise InputError(f"expected a 2-D depth array, got shape {d.shape}", file=path)
        return np.where(np.isfinite(d) & (d > 0), d, 0.0)
    raw = read_image(path)
    if raw.ndim != 2:
        raise InputError(f"expected a single-channel depth image, got shape {raw.shape}", file=path)
    if raw.dtype != np.uint16:
        raise InputError(f"expected a 16-bit depth image, got {raw.dtype}", file=path)
    scale = 1000.0 if depth_scale is None else float(depth_scale)
    if scale <= 0:
        raise InputError(f"depth_scale must be positive, got {scale}", file=path)
    return raw.astype(float) / scale


def read_pose_list(path) -> tuple[np.ndarray, np.ndarray | None]:
    """Read TUM ``groundtruth.txt`` (``t tx ty tz qx qy qz qw``) or ``tx ty tz qx qy qz qw`` lines.

    Returns
    -------
    poses : (N, 4, 4) array
        Camera-to-world transforms.
    stamps : (N,) array or None
        Timestamps (s) when the file has 8 columns.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    rows = []
    for k, line in enumerate(path.read_text().splitlines()):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        try:
            rows.append([float(x) for x in s.replace(",", " ").split()])
        except ValueError as exc:
            raise InputError(f"line {k + 1}: {exc}", file=path) from None
    if not rows or len({len(r) for r in rows}) != 1 or len(rows[0]) not in (7, 8):
        raise InputError("expected lines of 7 (or 8 with a timestamp) numbers", file=path)
    a = np.array(rows)
    stamps = a[:, 0] if a.shape[1] == 8 else None
    poses = np.stack([pose_xyzw_to_matrix(r[-7:]) for r in a])
    return poses, stamps


def write_pose_list(path, poses) -> None:
    """Write camera-to-world transforms (N, 4, 4) as ``tx ty tz qx qy qz qw`` lines."""

    lines = []
    for T in np.asarray(poses, float):
        q = wxyz_to_xyzw(matrix_to_quat_wxyz(T[:3, :3]))
        lines.append(" ".join(f"{v:.9g}" for v in np.concatenate([T[:3, 3], q])))
    Path(path).write_text("\n".join(lines) + "\n")


def read_redwood_log(path) -> tuple[np.ndarray, np.ndarray]:
    """Read an Open3D/Redwood ``.log`` trajectory (a ``i j n`` line then a 4x4 matrix per frame).

    Returns
    -------
    poses : (N, 4, 4) array, camera-to-world
    meta : (N, 3) int array, the header line of each frame
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    lines = [ln.split() for ln in path.read_text().splitlines() if ln.strip()]
    if len(lines) % 5:
        raise InputError(f"expected 5 lines per frame, got {len(lines)} lines", file=path)
    meta, poses = [], []
    for i in range(0, len(lines), 5):
        meta.append([int(x) for x in lines[i]])
        T = np.array([[float(x) for x in r] for r in lines[i + 1 : i + 5]])
        if T.shape != (4, 4):
            raise InputError(f"frame {i // 5}: expected a 4x4 matrix", file=path)
        poses.append(T)
    return np.stack(poses), np.array(meta, dtype=int)


def read_open3d_intrinsics(path):
    """Read an Open3D ``camera_*.json`` (column-major ``intrinsic_matrix``) as KinectIntrinsics."""

    d = json.loads(Path(path).read_text())
    K = np.array(d["intrinsic_matrix"], float).reshape(3, 3, order="F")
    return KinectIntrinsics(
        width=int(d["width"]),
        height=int(d["height"]),
        fx=K[0, 0],
        fy=K[1, 1],
        cx=K[0, 2],
        cy=K[1, 2],
    )


def read_point_cloud(path) -> np.ndarray:
    """Read a point cloud (N, 3) in m from ``.ply``, ``.pcd`` or ``.npy``; NaN points dropped."""
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    ext = path.suffix.lower()
    if ext == ".ply":
        # lazy: plyfile loads only for .ply files
        from plyfile import PlyData

        v = PlyData.read(str(path))["vertex"]
        pts = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
    elif ext == ".pcd":
        # lazy: pypcd4 loads only for .pcd files
        from pypcd4 import PointCloud

        pc = PointCloud.from_path(path)
        if not {"x", "y", "z"} <= set(pc.fields):
            raise InputError(f"PCD has fields {pc.fields}, expected x y z", file=path)
        pts = pc.numpy(("x", "y", "z")).astype(float)
    elif ext == ".npy":
        pts = np.asarray(np.load(path), float)
    else:
        raise InputError(
            f"unknown point cloud type {ext!r}; expected .ply, .pcd or .npy", file=path
        )
    if pts.ndim != 2 or pts.shape[1] < 3:
        raise InputError(f"expected (N, 3) points, got shape {pts.shape}", file=path)
    pts = pts[:, :3]
    return pts[np.isfinite(pts).all(axis=1)]
