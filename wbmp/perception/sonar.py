"""The RobuTER ultrasonic ring (thesis Tables 3.2/3.3, Fig. 3.9): beam cones, first echo, firing.

A sensor at ``(x, y, z, yaw)`` in ``base_link`` has polar mount parameters
``r = hypot(x, y)``, ``gamma = atan2(y, x)``, ``beta = yaw``. A range reading
``d`` from a base at world pose ``(X, Y, alpha)`` lands at

    X_s = X + r cos(gamma + alpha) + d cos(beta + alpha)
    Y_s = Y + r sin(gamma + alpha) + d sin(beta + alpha)

at the sensor height z (on the beam's axis; where in the beam the echo came from
is not known, :mod:`wbmp.perception.sonar_map` marks the whole arc).

The thesis gives the ring's poses but no beam width, range or rate. The model
below is that of a typical time-of-flight ultrasonic ranger of the Polaroid 6500
class (the ring of most research bases of the RobuTER's generation):

- **Beam**: a circular cone of full width :data:`BEAM_WIDTH_DEG` = 30° (half-angle
  15°) around the sensor's axis, horizontal. Moravec & Elfes [1] map with the
  Polaroid sensor's "30 degree" main lobe; Borenstein & Koren [2] use the same
  effective width. The side lobes are left out.
- **First echo**: the reading is the distance to the *nearest* obstacle point
  inside the cone (every surface is taken to echo; real sonars also miss smooth
  surfaces seen at a glancing angle, which this model does not simulate: it is
  the optimistic side of a sonar, not the cautious one). The floor gives no echo
  (a specular plane at grazing incidence; the scene's primitives have no floor).
- **Range**: :data:`MIN_RANGE` = 0.15 m (the 6500 module's 6-inch minimum with
  its blanking input used) to :data:`MAX_RANGE` = 3.0 m (the ring's echo gate: a
  3 m echo returns after 17.5 ms at 343 m/s; the module could see 10.7 m but a
  ring of 24 gated that far would cycle at under 2 Hz). A nearer obstacle reads
  ``MIN_RANGE`` (its echo is still ringing when the receiver opens: the reading
  says "something at the minimum range", the cautious reading); nothing within
  ``MAX_RANGE`` is "no echo" (``inf``).
- **Noise**: Gaussian, σ = :data:`RANGE_SIGMA` = 0.01 m (the module's stated
  accuracy is ±1 % of the reading, 1 cm at 1 m), seeded.
- **Firing**: the 24 sonars fire in :data:`GROUPS` = 6 groups of 4, a group every
  :data:`GROUP_PERIOD` = 40 ms (the 3 m echo gate plus time for the echoes of the
  last firing to die out); sonar ``i`` (0-based, Table 3.3 order) is in group
  ``i % 6``, so the four sonars firing together point roughly 90° apart (no
  crosstalk between them) and each of the six forward sonars is in a different
  group: the front is measured every 40 ms, every sonar every 0.24 s (4.2 Hz).

The first echo is computed exactly (up to the sampling of the cone's rim, below):
the nearest point of a convex primitive inside a convex cone is either the
primitive's nearest point to the apex (when that lies inside the cone) or on the
cone's surface, and then it is the entry point of one of the cone's generators
(rays from the apex along the surface), found by :func:`ray_cast` along
:data:`RIM_RAYS` generators (1° apart round the axis: an obstacle reaching into
the cone by more than ``d · sin 15° · 2π / RIM_RAYS`` ≈ 4.6 mm at ``d`` = 1 m is
never missed).

[1] H. Moravec, A. Elfes, "High resolution maps from wide angle sonar", IEEE ICRA 1985.
[2] J. Borenstein, Y. Koren, "The vector field histogram -- fast obstacle avoidance for
    mobile robots", IEEE Trans. Robotics and Automation 7(3), 1991.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbmp.errors import InputError
from wbmp.perception.primitives import Box, Cylinder, Sphere, ray_cast

#: full width of the beam cone, degrees (Polaroid 6500 class main lobe [1], [2])
BEAM_WIDTH_DEG = 30.0
#: nearest reported range, m (6500 module with blanking); nearer obstacles read this
MIN_RANGE = 0.15
#: echo gate, m: beyond it a reading is "no echo"
MAX_RANGE = 3.0
#: standard deviation of the range noise, m (±1 % of the reading at 1 m)
RANGE_SIGMA = 0.01
#: the ring fires in this many groups, one group every GROUP_PERIOD s
GROUPS = 6
GROUP_PERIOD = 0.04
#: generators of the cone's surface searched for the first echo (1° apart round the axis)
RIM_RAYS = 360


@dataclass(frozen=True)
class SonarModel:
    """Beam, range, noise and firing schedule of one ring (defaults: the module constants).

    Attributes
    ----------
    beam_width_deg : float
        Full cone angle, degrees, in (0, 90).
    min_range, max_range : float
        Reported range interval, m.
    range_sigma : float
        Gaussian range noise, m (0: none).
    groups : int
        Firing groups; sonar ``i`` fires in group ``i % groups``.
    group_period : float
        Time between two groups' firings, s.
    rim_rays : int
        Cone generators searched for the first echo.
    """

    beam_width_deg: float = BEAM_WIDTH_DEG
    min_range: float = MIN_RANGE
    max_range: float = MAX_RANGE
    range_sigma: float = RANGE_SIGMA
    groups: int = GROUPS
    group_period: float = GROUP_PERIOD
    rim_rays: int = RIM_RAYS

    def __post_init__(self):
        if not 0.0 < self.beam_width_deg < 90.0:
            raise InputError(f"beam_width_deg must be in (0, 90), got {self.beam_width_deg}")
        if not 0.0 <= self.min_range < self.max_range:
            raise InputError(
                f"need 0 <= min_range < max_range, got {self.min_range}, {self.max_range}"
            )
        if self.range_sigma < 0.0 or self.group_period <= 0.0:
            raise InputError("range_sigma must be >= 0 and group_period > 0")
        if int(self.groups) < 1 or int(self.rim_rays) < 8:
            raise InputError("groups must be >= 1 and rim_rays >= 8")

    @property
    def half_angle(self) -> float:
        """Half the cone's full width, rad."""
        return float(np.deg2rad(self.beam_width_deg) / 2.0)

    def firings(self, t0: float, t1: float) -> list[tuple[int, float, int]]:
        """Firings ``(n, t, group)`` with ``t0 < t <= t1`` s: firing ``n`` is at ``n * period``
        (``n >= 1``) and fires group ``n % groups``."""
        p = float(self.group_period)
        n0 = max(int(np.floor(t0 / p + 1e-9)) + 1, 1)
        n1 = int(np.floor(t1 / p + 1e-9))
        return [(n, n * p, n % int(self.groups)) for n in range(n0, n1 + 1)]

    def group_members(self, group: int, n_sonars: int) -> np.ndarray:
        """Indices (k,) of the sonars of ``group``."""
        return np.arange(int(group), int(n_sonars), int(self.groups))


def _check(sonars) -> np.ndarray:
    s = np.asarray(sonars, float)
    if s.ndim != 2 or s.shape[1] != 4:
        raise InputError(f"sonar table must be (S, 4) [x, y, z, yaw], got shape {s.shape}")
    return s


def sonar_origins(base_pose, sonars) -> np.ndarray:
    """World positions (S, 3) m of the sensors for a base pose (X, Y, alpha)."""
    s = _check(sonars)
    X, Y, a = (float(v) for v in base_pose)
    r, gamma = np.hypot(s[:, 0], s[:, 1]), np.arctan2(s[:, 1], s[:, 0])
    return np.stack([X + r * np.cos(gamma + a), Y + r * np.sin(gamma + a), s[:, 2]], axis=1)


def sonar_axes(base_pose, sonars) -> np.ndarray:
    """World unit beam axes (S, 3) (horizontal) for a base pose (X, Y, alpha)."""
    beta = _check(sonars)[:, 3] + float(base_pose[2])
    return np.stack([np.cos(beta), np.sin(beta), np.zeros_like(beta)], axis=1)


def sonar_points(base_pose, sonars, ranges) -> np.ndarray:
    """World points (S, 3) m of range readings ``ranges`` (S,) m (Fig. 3.9 projection)."""
    s = _check(sonars)
    d = np.asarray(ranges, float).reshape(len(s))
    return sonar_origins(base_pose, s) + d[:, None] * sonar_axes(base_pose, s)


def nearest_point(prim, p) -> np.ndarray:
    """The point (3,) of a Box / Cylinder / Sphere nearest to the world point ``p`` (3,)."""
    R, c = prim.T[:3, :3], prim.T[:3, 3]
    q = R.T @ (np.asarray(p, float) - c)
    if isinstance(prim, Box):
        q = np.clip(q, -prim.size / 2, prim.size / 2)
    elif isinstance(prim, Cylinder):
        rho = float(np.hypot(q[0], q[1]))
        if rho > prim.radius:
            q[:2] *= prim.radius / rho
        q[2] = np.clip(q[2], -prim.height / 2, prim.height / 2)
    elif isinstance(prim, Sphere):
        n = float(np.linalg.norm(q))
        if n > prim.radius:
            q *= prim.radius / n
    else:
        raise InputError(f"unknown primitive {type(prim).__name__}")
    return R @ q + c


def _rim(axis, half_angle: float, n: int) -> np.ndarray:
    """Unit generators (n, 3) of the cone of ``half_angle`` rad round unit ``axis`` (3,)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    helper = np.array([0.0, 0.0, 1.0]) if abs(a[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = np.cross(a, helper)
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    phi = np.linspace(0.0, 2 * np.pi, int(n), endpoint=False)
    ring = np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v
    return np.cos(half_angle) * a + np.sin(half_angle) * ring


def cone_first_echo(prims, origin, axis, half_angle: float, rim_rays: int = RIM_RAYS) -> float:
    """Distance (m) from ``origin`` (3,) to the nearest primitive point inside the cone.

    The cone has its apex at ``origin``, unit ``axis`` (3,) and ``half_angle`` rad
    (< 90°); ``inf`` when no primitive reaches into it. See the module docstring
    for why the nearest point is exact up to the sampling of the rim.
    """
    o = np.asarray(origin, float)
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    cos_h = np.cos(half_angle)
    best = np.inf
    for prim in prims:
        w = nearest_point(prim, o) - o
        d = float(np.linalg.norm(w))
        if d < 1e-12 or w @ a >= cos_h * d:
            best = min(best, d)
    if prims:
        best = min(best, float(ray_cast(prims, o, _rim(a, half_angle, rim_rays)).min()))
    return best


def _near(prims, origin, reach: float) -> list:
    """Primitives whose nearest point to ``origin`` is within ``reach`` m."""
    o = np.asarray(origin, float)
    return [p for p in prims if np.linalg.norm(nearest_point(p, o) - o) <= reach]


def ring_ranges(prims, base_pose, sonars, model: SonarModel | None = None, rng=None, which=None):
    """First-echo readings (k,) m of the sonars ``which`` (default all) at a base pose.

    Parameters
    ----------
    prims : sequence of Box / Cylinder / Sphere
        The scene the sonars measure.
    base_pose : (3,) X, Y, alpha (m, m, rad)
    sonars : (S, 4) table [x, y, z, yaw] in base_link
    model : SonarModel, optional
    rng : numpy.random.Generator, optional
        Range noise (``model.range_sigma``); None: no noise.
    which : (k,) int array, optional

    Returns
    -------
    ndarray (k,)
        Readings in ``[min_range, max_range]``, ``inf`` for no echo.
    """
    m = model or SonarModel()
    s = _check(sonars)
    idx = np.arange(len(s)) if which is None else np.asarray(which, int)
    o, ax = sonar_origins(base_pose, s)[idx], sonar_axes(base_pose, s)[idx]
    out = np.full(len(idx), np.inf)
    for k in range(len(idx)):
        near = _near(prims, o[k], m.max_range)
        out[k] = cone_first_echo(near, o[k], ax[k], m.half_angle, m.rim_rays)
    if rng is not None and m.range_sigma > 0:
        noise = rng.normal(0.0, m.range_sigma, len(idx))
        out = np.where(np.isfinite(out), out + noise, out)
    out = np.where(out > m.max_range, np.inf, np.maximum(out, m.min_range))
    return out


def simulate_sonar(prims, base_pose, sonars, max_range: float = MAX_RANGE) -> np.ndarray:
    """Noise-free first-echo ranges (S,) m of every sensor (``max_range`` when no echo)."""
    m = SonarModel(max_range=float(max_range), min_range=0.0)
    r = ring_ranges(prims, base_pose, sonars, m)
    return np.where(np.isfinite(r), r, float(max_range))


def integrate_sonar(grid, base_pose, sonars, ranges, max_range: float = MAX_RANGE) -> None:
    """Insert a ring of readings into an OccupancyGrid along each beam's axis (hits and free
    beams; a mapping aid: the cone is spread by :mod:`wbmp.perception.sonar_map`)."""
    d = np.asarray(ranges, float)
    hit = d < max_range
    ends = sonar_points(base_pose, sonars, np.minimum(d, max_range))
    grid.integrate_rays(sonar_origins(base_pose, sonars), ends, hit=hit)
