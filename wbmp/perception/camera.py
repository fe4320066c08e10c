"""Kinect v1 camera model (thesis Table 3.1, eqs. 3.4-3.9).

Optical frame convention: x right, y down, z forward (depth ``Z`` is the z
coordinate, not the ray length). Pixel ``(u, v)`` = (column, row), pixel centres
at integer coordinates.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from wbmp.errors import InputError


@dataclass(frozen=True)
class KinectIntrinsics:
    """Pinhole intrinsics and range limits of a depth camera.

    Parameters
    ----------
    width, height : int
        Image size in px (Table 3.1: 640 x 480).
    fx, fy, cx, cy : float
        Focal lengths and principal point in px.
    min_range, max_range : float
        Valid depth interval in m (Table 3.1: 0.8-4.0 m).
    """

    width: int = 640
    height: int = 480
    fx: float = 525.0
    fy: float = 525.0
    cx: float = 319.5
    cy: float = 239.5
    min_range: float = 0.8
    max_range: float = 4.0

    def __post_init__(self):
        if self.width <= 0 or self.height <= 0:
            raise InputError(f"image size must be positive, got {self.width}x{self.height}")
        if self.fx <= 0 or self.fy <= 0:
            raise InputError(f"focal lengths must be positive, got {self.fx}, {self.fy}")
        if not 0 <= self.min_range < self.max_range:
            raise InputError(
                f"expected 0 <= min_range < max_range, got {self.min_range}, {self.max_range}"
            )

    @property
    def K(self) -> np.ndarray:
        """Camera matrix (3, 3)."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def replace(self, **kw) -> KinectIntrinsics:
        """Copy with some fields changed."""
        return replace(self, **kw)

    @classmethod
    def from_any(cls, spec) -> KinectIntrinsics:
        """Build from ``None``/"kinect_v1" (defaults), a dict, a KinectSpec-like object or self."""
        if spec is None or (isinstance(spec, str) and spec in ("kinect_v1", "default")):
            return cls()
        if isinstance(spec, cls):
            return spec
        if isinstance(spec, str):
            raise InputError(f"unknown intrinsics name {spec!r}; expected 'kinect_v1' or a mapping")
        names = ("width", "height", "fx", "fy", "cx", "cy", "min_range", "max_range")
        if isinstance(spec, dict):
            return cls(**{k: spec[k] for k in names if k in spec})
        return cls(**{k: getattr(spec, k) for k in names if hasattr(spec, k)})


#: Slambook2 ch5 Kinect (data README).
SLAMBOOK_INTRINSICS = KinectIntrinsics(fx=518.0, fy=519.0, cx=325.5, cy=253.5)


def pixel_rays(intr: KinectIntrinsics) -> np.ndarray:
    """Ray directions (H, W, 3) in the optical frame scaled to z = 1 (eq. 3.6 with Z = 1)."""
    u = (np.arange(intr.width) - intr.cx) / intr.fx
    v = (np.arange(intr.height) - intr.cy) / intr.fy
    rays = np.empty((intr.height, intr.width, 3))
    rays[..., 0] = u[None, :]
    rays[..., 1] = v[:, None]
    rays[..., 2] = 1.0
    return rays


@lru_cache(maxsize=8)
def _pixel_coordinates(intr: KinectIntrinsics):
    """Normalised image coordinates ``(u - cx) / fx`` (W,) and ``(v - cy) / fy`` (H,)."""
    xu = (np.arange(intr.width) - intr.cx) / intr.fx
    yv = (np.arange(intr.height) - intr.cy) / intr.fy
    xu.flags.writeable = yv.flags.writeable = False
    return xu, yv


def backproject(depth, intr: KinectIntrinsics, T_world_cam=None, organised=False):
    """Depth image to 3-D points (eq. 3.6: P = Z K^-1 [u, v, 1]^T).

    Parameters
    ----------
    depth : (H, W) array
        Depth Z in m; 0, NaN or values outside [min_range, max_range] are no return.
    intr : KinectIntrinsics
    T_world_cam : (4, 4) array, optional
        Camera (optical frame) pose in world; points stay in the optical frame if None.
    organised : bool
        If True return (H, W, 3) with NaN for invalid pixels, else (N, 3) valid points.

    Returns
    -------
    points : (N, 3) or (H, W, 3) array, m
    """
    depth = np.asarray(depth, dtype=float)
    if depth.shape != (intr.height, intr.width):
        raise InputError(f"depth image is {depth.shape}, intrinsics say {intr.height}x{intr.width}")
    valid = valid_mask(depth, intr)
    if organised:
        P = pixel_rays(intr) * np.where(valid, depth, np.nan)[..., None]
    else:
        # only the valid pixels, rotated component-wise: a (N, 3) @ (3, 3) product goes
        # through multi-threaded BLAS, 4-8x slower on a busy 2-core machine
        # (u - cx) / fx per column and (v - cy) / fy per row from tables: the same values
        flat = np.flatnonzero(valid)
        v, u = np.divmod(flat, intr.width)
        z = depth.reshape(-1)[flat]
        xu, yv = _pixel_coordinates(intr)
        x = xu[u] * z
        y = yv[v] * z
        if T_world_cam is None:
            return np.column_stack([x, y, z])
        T = np.asarray(T_world_cam, dtype=float)
        R, t = T[:3, :3], T[:3, 3]
        out = np.empty((flat.size, 3))
        for i in range(3):
            out[:, i] = R[i, 0] * x + R[i, 1] * y + R[i, 2] * z + t[i]
        return out
    if T_world_cam is not None:
        T = np.asarray(T_world_cam, dtype=float)
        P = P @ T[:3, :3].T + T[:3, 3]
    return P if organised else P[valid]


def valid_mask(depth, intr: KinectIntrinsics) -> np.ndarray:
    """Bool (H, W): finite depth within [min_range, max_range]."""
    d = np.asarray(depth, dtype=float)
    with np.errstate(invalid="ignore"):
        return np.isfinite(d) & (d >= intr.min_range) & (d <= intr.max_range)


def project(points_cam, intr: KinectIntrinsics):
    """Project optical-frame points (N, 3) to pixels (eq. 3.8); returns (uv (N, 2), Z (N,))."""
    P = np.asarray(points_cam, dtype=float).reshape(-1, 3)
    z = P[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.stack([intr.fx * P[:, 0] / z + intr.cx, intr.fy * P[:, 1] / z + intr.cy], axis=1)
    return uv, z


def register_depth_to_colour(depth, intr_ir, R, t, intr_rgb, colour=None):
    """Depth-to-colour registration (eqs. 3.6-3.9).

    Each IR pixel is back-projected (3.6), moved to the RGB camera with
    ``P_rgb = R P_ir + t`` (3.7), projected with K_rgb (3.8); its depth in the RGB
    image is ``P_rgb.z`` (3.9). Where several points land on one RGB pixel the
    closest wins (z-buffer).

    Parameters
    ----------
    depth : (H, W) array, m
    intr_ir, intr_rgb : KinectIntrinsics
    R : (3, 3) array, t : (3,) array (m)
        IR-to-RGB relative transform.
    colour : (H_rgb, W_rgb, 3) uint8 array, optional
        Colour image; if given, also returns the colour of every valid IR point.

    Returns
    -------
    depth_rgb : (H_rgb, W_rgb) array, m, 0 where no depth
    point_colours : (N, 3) uint8 array or None
        Colours of ``backproject(depth, intr_ir)`` points (black where they leave the image).
    """
    P = backproject(depth, intr_ir)
    Prgb = P @ np.asarray(R, float).T + np.asarray(t, float).reshape(3)
    uv, z = project(Prgb, intr_rgb)
    ui = np.rint(uv[:, 0]).astype(np.int64, copy=False)
    vi = np.rint(uv[:, 1]).astype(np.int64, copy=False)
    ok = (z > 0) & (ui >= 0) & (ui < intr_rgb.width) & (vi >= 0) & (vi < intr_rgb.height)
    flat = vi[ok] * intr_rgb.width + ui[ok]
    zbuf = np.full(intr_rgb.width * intr_rgb.height, np.inf)
    np.minimum.at(zbuf, flat, z[ok])
    depth_rgb = np.where(np.isfinite(zbuf), zbuf, 0.0).reshape(intr_rgb.height, intr_rgb.width)
    cols = None
    if colour is not None:
        img = np.asarray(colour)
        cols = np.zeros((len(P), 3), dtype=np.uint8)
        cols[ok] = img[vi[ok], ui[ok], :3]
    return depth_rgb, cols


@dataclass(frozen=True)
class KinectNoise:
    """Disparity-based depth noise of a structured-light Kinect (Khoshelham & Elberink 2012).

    Depth follows from disparity, ``1/Z = c1 * delta + c0`` (eqs. 3.4-3.5); with the
    calibrated ``c1 = 2.85e-3 m^-1`` per (1/8-px) disparity unit and a disparity
    standard deviation ``sigma_d = 0.5`` units, the depth error is
    ``sigma_Z = c1 * sigma_d * Z^2`` (1.4 mm at 1 m, 2.3 cm at 4 m, 3.6 cm at 5 m) and
    the depth step from disparity quantisation is ``c1 * Z^2`` (7 cm at 5 m), as
    reported by Khoshelham & Elberink, Sensors 12(2), 2012.

    Parameters
    ----------
    c1 : float
        Inverse-depth change per disparity unit, 1/m.
    sigma_d : float
        Disparity noise, disparity units.
    quantise : bool
        Round the noisy disparity to integer units.
    """

    c1: float = 2.85e-3
    sigma_d: float = 0.5
    quantise: bool = True

    def __post_init__(self):
        if self.c1 <= 0 or self.sigma_d < 0:
            raise InputError(f"need c1 > 0 and sigma_d >= 0, got {self.c1}, {self.sigma_d}")

    def sigma_z(self, z) -> np.ndarray:
        """Standard deviation of depth (m) at depth ``z`` (m)."""
        return self.c1 * self.sigma_d * np.asarray(z, float) ** 2

    def max_error(self, z, n_sigma: float = 4.0) -> np.ndarray:
        """Bound on |error| (m): ``n_sigma`` sigma plus half a quantisation step (plus slack)."""
        z = np.asarray(z, float)
        q = 0.5 * self.c1 * z**2 if self.quantise else 0.0
        return n_sigma * self.sigma_z(z) + q + 1e-9

    def apply(self, depth, rng) -> np.ndarray:
        """Noisy copy of ``depth`` (m); pixels <= 0 or non-finite stay 0."""
        d = np.asarray(depth, float)
        with np.errstate(invalid="ignore"):
            idx = np.flatnonzero(d > 0)  # NaN compares False; +inf is dropped below
        z = d.reshape(-1)[idx]
        if not np.isfinite(z).all():
            keep = np.isfinite(z)
            idx, z = idx[keep], z[keep]
        # the returns only (in raster order, as the noise draws always were)
        disp = np.multiply(z, self.c1, out=z)  # z is a gathered copy: in place
        np.divide(1.0, disp, out=disp)
        # the draws of rng.normal(0, sigma_d, n), bit for bit (0 + sigma_d z), 20 % faster
        noise = rng.standard_normal(size=idx.size)
        noise *= self.sigma_d
        disp += noise
        if self.quantise:
            np.rint(disp, out=disp)
        good = disp > 0
        if not good.all():  # a draw pushed the disparity to <= 0 (very far returns)
            idx, disp = idx[good], disp[good]
        disp *= self.c1
        out = np.zeros(d.shape)
        out.reshape(-1)[idx] = np.divide(1.0, disp, out=disp)
        return out
