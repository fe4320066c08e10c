"""Generate ``models/robuter_ulm.urdf`` and ``models/robuter_ulm.yaml`` from the thesis.

The URDF is a 9-DoF chain (docs/design.md §2): prismatic ``base_x``, prismatic
``base_y``, revolute ``base_theta`` (all about world axes), then ``base_link``
(R_B), the fixed mount of ``ulm_base`` (R_M) and the ULM arm from Table 2.1 in
Modified Denavit–Hartenberg form (Craig 1986; thesis eq. 2.21):

    T_{i-1,i} = RotX(alpha_{i-1}) · TransX(a_{i-1}) · RotZ(theta_i) · TransZ(d_i).

Because RotZ and TransZ commute, each row is a URDF joint with origin
``RotX(alpha) TransX(a) TransZ(d)`` (xyz = (a, -d sin(alpha), d cos(alpha)),
rpy = (alpha, 0, 0)) and axis z. Row 3 (theta = 0) is a fixed joint.

Collision geometry: the base box (Table 1.2), one capsule per arm link around
the segment between consecutive joint origins (radius >= 0.05 m), the tool as a
capsule of radius 0.04 m from the wrist to the tool point, the Kinect and its
mast. URDF has no capsule element, so capsules are written as ``<cylinder>``
elements whose ``name`` ends in ``_capsule``; :class:`wbmp.robot.Robot` loads
those as ``coal.Capsule`` of the same radius and length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from wbmp.robot import thesis
from wbmp.robot.limits import RobotLimits

#: base_link -> ulm_base (docs/design.md §2), m.
ULM_MOUNT = (0.30, 0.0, 0.44)
#: base box in base_link, m (Table 1.2 placed as docs/design.md §2).
BASE_BOX_LO = (-0.44, -0.34, 0.0)
BASE_BOX_HI = (0.585, 0.34, 0.44)
WHEEL_RADIUS = thesis.WHEEL_DIAMETER_MM / 2000.0
HALF_TRACK = 0.28  # assumed (docs/design.md §2)
#: kinect_link in base_link: position (m) and pitch (rad, positive = down).
KINECT_XYZ = (0.50, 0.0, 0.90)
KINECT_PITCH = math.radians(20.0)
#: arm link capsule radii, m; the tool capsule radius.
LINK_RADIUS = {"ulm_column": 0.07, "ulm_link1": 0.07, "ulm_link2": 0.06, "ulm_link3": 0.055}
WRIST_RADIUS = 0.06
TOOL_RADIUS = 0.04
#: home (tucked) arm configuration, rad; checked by tests to lie inside the
#: base footprint, above the base box and free of self-collision.
HOME_ARM = tuple(math.radians(v) for v in (0.0, 84.0, 158.0, 0.0, 35.0, 0.0))
#: sphere radius relative to the capsule radius it covers.
SPHERE_INFLATION = 1.2

ARM_LINKS = ("ulm_link1", "ulm_link2", "ulm_link3", "ulm_link4", "ulm_link5", "ulm_link6")


@dataclass(frozen=True)
class Segment:
    """A capsule ``radius`` (m) around ``p0 -> p1`` (m, in ``link``'s frame)."""

    name: str
    link: str
    p0: tuple
    p1: tuple
    radius: float


def mdh_origin(alpha: float, d: float, a: float) -> tuple[np.ndarray, np.ndarray]:
    """URDF joint origin (xyz (3,), rpy (3,)) of an MDH row (alpha rad, d m, a m)."""
    xyz = np.array([a, -d * math.sin(alpha), d * math.cos(alpha)])
    return xyz, np.array([alpha, 0.0, 0.0])


def mdh_rows_si() -> list[tuple[float, float, str | None, float]]:
    """Table 2.1 rows in SI: ``(alpha rad, d m, joint name or None, a m)``."""
    return [(math.radians(al), d / 1000.0, j, a / 1000.0) for al, d, j, a in thesis.MDH_ROWS]


def arm_segments() -> list[Segment]:
    """Collision capsules of the arm, each in the frame of the link that carries it."""
    rows = mdh_rows_si()
    segs = [Segment("ulm_column_capsule", "ulm_base", (0, 0, 0), (0, 0, rows[0][1]), 0.07)]
    # link i carries the segment from its joint origin to the next row's origin
    nxt = {
        "ulm_link1": rows[1],
        "ulm_link2": None,  # handled below: through the fixed row 3
        "ulm_link3": rows[4],
    }
    for link, row in nxt.items():
        if row is None:
            xyz, _ = mdh_origin(rows[2][0], rows[2][1], rows[2][3])
        else:
            xyz, _ = mdh_origin(row[0], row[1], row[3])
        segs.append(Segment(f"{link}_capsule", link, (0, 0, 0), tuple(xyz), LINK_RADIUS[link]))
    segs.append(Segment("ulm_wrist_capsule", "ulm_link4", (0, 0, 0), (0, 0, 0), WRIST_RADIUS))
    d_eff = rows[6][1]
    segs.append(Segment("ulm_tool_capsule", "ulm_link6", (0, 0, -d_eff), (0, 0, 0), TOOL_RADIUS))
    return segs


def _fmt(v) -> str:
    return " ".join(f"{float(x):.15g}" for x in v)


def _cyl_origin(p0, p1) -> tuple[np.ndarray, np.ndarray, float]:
    """Origin (xyz, rpy) placing a URDF cylinder (z axis) on ``p0 -> p1``; its length."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    v = p1 - p0
    length = float(np.linalg.norm(v))
    mid = (p0 + p1) / 2
    if length < 1e-12:
        return mid, np.zeros(3), 0.0
    z = v / length
    # rotation taking e_z to z: pitch about y then roll about x (rpy = roll, pitch, 0)
    pitch = math.atan2(math.hypot(z[0], z[1]), z[2])
    yaw = math.atan2(z[1], z[0])
    return mid, np.array([0.0, pitch, yaw]), length


def _geom_xml(tag: str, name: str, xyz, rpy, shape: str, rgba=None) -> str:
    mat = ""
    if rgba is not None:
        mat = f'<material name="{name}_mat"><color rgba="{_fmt(rgba)}"/></material>'
    return (
        f'    <{tag} name="{name}"><origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/>'
        f"<geometry>{shape}</geometry>{mat}</{tag}>\n"
    )


def _segment_xml(seg: Segment, rgba) -> str:
    xyz, rpy, length = _cyl_origin(seg.p0, seg.p1)
    if length < 1e-9:
        shape = f'<sphere radius="{seg.radius:.15g}"/>'
    else:
        shape = f'<cylinder radius="{seg.radius:.15g}" length="{length:.15g}"/>'
    return _geom_xml("visual", seg.name, xyz, rpy, shape, rgba) + _geom_xml(
        "collision", seg.name, xyz, rpy, shape
    )


def _link(name: str, body: str = "", mass: float = 1.0) -> str:
    inertial = (
        f'    <inertial><mass value="{mass}"/><origin xyz="0 0 0"/>'
        '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>\n'
    )
    return f'  <link name="{name}">\n{inertial}{body}  </link>\n'


def _joint(name, jtype, parent, child, xyz, rpy, axis=None, limit=None) -> str:
    s = f'  <joint name="{name}" type="{jtype}"><parent link="{parent}"/><child link="{child}"/>'
    s += f'<origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/>'
    if axis is not None:
        s += f'<axis xyz="{_fmt(axis)}"/>'
    if limit is not None:
        lo, hi, vel = limit
        s += f'<limit lower="{lo:.15g}" upper="{hi:.15g}" effort="100" velocity="{vel:.15g}"/>'
    return s + "</joint>\n"


def _base_xml() -> str:
    lo, hi = np.array(BASE_BOX_LO), np.array(BASE_BOX_HI)
    size, centre = hi - lo, (hi + lo) / 2
    grey, black = (0.75, 0.75, 0.78, 1.0), (0.1, 0.1, 0.1, 1.0)
    body = _geom_xml("visual", "base_box", centre, (0, 0, 0), f'<box size="{_fmt(size)}"/>', grey)
    body += _geom_xml("collision", "base_box", centre, (0, 0, 0), f'<box size="{_fmt(size)}"/>')
    wheel = f'<cylinder radius="{WHEEL_RADIUS}" length="0.06"/>'
    for side, y in (("left", HALF_TRACK), ("right", -HALF_TRACK)):
        body += _geom_xml(
            "visual", f"wheel_{side}", (0, y, WHEEL_RADIUS), (math.pi / 2, 0, 0), wheel, black
        )
    caster = '<sphere radius="0.05"/>'
    for side, y in (("left", 0.22), ("right", -0.22)):
        body += _geom_xml("visual", f"caster_{side}", (-0.36, y, 0.05), (0, 0, 0), caster, black)
    kx, ky, kz = KINECT_XYZ
    mast = Segment("kinect_mast_capsule", "base_link", (kx, ky, hi[2]), (kx, ky, kz - 0.03), 0.025)
    body += _segment_xml(mast, (0.3, 0.3, 0.3, 1.0))
    return body


def _kinect_xml() -> str:
    box = '<box size="0.07 0.28 0.07"/>'
    body = _geom_xml("visual", "kinect_body", (0, 0, 0), (0, 0, 0), box, (0.05, 0.05, 0.05, 1.0))
    body += _geom_xml("collision", "kinect_body", (0, 0, 0), (0, 0, 0), box)
    return body


def build_urdf() -> str:
    """The URDF text of the RobuTER/ULM (9 DoF)."""
    big = 1000.0
    s = '<?xml version="1.0"?>\n<!-- generated by wbmp.robot.model_gen; do not edit -->\n'
    s += '<robot name="robuter_ulm">\n'
    s += '  <link name="world"/>\n'
    s += _link("base_x_link", mass=0.1) + _link("base_y_link", mass=0.1)
    s += _joint(
        "base_x",
        "prismatic",
        "world",
        "base_x_link",
        (0, 0, 0),
        (0, 0, 0),
        (1, 0, 0),
        (-big, big, 1.0),
    )
    s += _joint(
        "base_y",
        "prismatic",
        "base_x_link",
        "base_y_link",
        (0, 0, 0),
        (0, 0, 0),
        (0, 1, 0),
        (-big, big, 1.0),
    )
    s += _link("base_link", _base_xml(), mass=150.0)
    s += _joint(
        "base_theta",
        "revolute",
        "base_y_link",
        "base_link",
        (0, 0, 0),
        (0, 0, 0),
        (0, 0, 1),
        (-big, big, 1.0),
    )
    s += _arm_xml()
    s += _link("kinect_link", _kinect_xml(), mass=0.5) + '  <link name="kinect_optical"/>\n'
    s += _joint(
        "kinect_mount", "fixed", "base_link", "kinect_link", KINECT_XYZ, (0, KINECT_PITCH, 0)
    )
    s += _joint(
        "kinect_optical_joint",
        "fixed",
        "kinect_link",
        "kinect_optical",
        (0, 0, 0),
        (-math.pi / 2, 0, -math.pi / 2),
    )
    return s + "</robot>\n"


def _arm_xml() -> str:
    colour = (0.95, 0.55, 0.1, 1.0)
    segs: dict[str, list[Segment]] = {}
    for seg in arm_segments():
        segs.setdefault(seg.link, []).append(seg)
    body = "".join(_segment_xml(sg, colour) for sg in segs.get("ulm_base", []))
    s = _link("ulm_base", body, mass=2.0)
    s += _joint("ulm_mount", "fixed", "base_link", "ulm_base", ULM_MOUNT, (0, 0, 0))
    parent, k = "ulm_base", 0
    for alpha, d, jname, a in mdh_rows_si():
        xyz, rpy = mdh_origin(alpha, d, a)
        if jname is None:
            child = "ulm_row3"
            s += '  <link name="ulm_row3"/>\n'
            s += _joint("ulm_row3_fixed", "fixed", parent, child, xyz, rpy)
        else:
            k += 1
            child = f"ulm_link{k}"
            body = "".join(_segment_xml(sg, colour) for sg in segs.get(child, []))
            s += _link(child, body, mass=1.0)
            lo, hi = (math.radians(v) for v in thesis.ARM_LIMITS_DEG[jname])
            s += _joint(jname, "revolute", parent, child, xyz, rpy, (0, 0, 1), (lo, hi, 1.0))
        parent = child
    s += '  <link name="ulm_tool"/>\n'
    s += _joint("ulm_tool_fixed", "fixed", parent, "ulm_tool", (0, 0, 0), (0, 0, 0))
    return s


def spheres_for_segment(seg: Segment) -> list[dict]:
    """Spheres covering a capsule: radius ``SPHERE_INFLATION * r``, evenly spaced.

    Adjacent spheres of radius R = k r spaced at most 2 sqrt(R² - r²) apart cover
    the cylinder of radius r between them; the end spheres cover the caps.
    """
    p0, p1 = np.asarray(seg.p0, float), np.asarray(seg.p1, float)
    r = seg.radius
    big_r = SPHERE_INFLATION * r
    spacing = 2.0 * math.sqrt(big_r**2 - r**2)
    length = float(np.linalg.norm(p1 - p0))
    n = max(1, math.ceil(length / spacing - 1e-9) + 1) if length > 1e-9 else 1
    pts = [p0] if n == 1 else [p0 + (p1 - p0) * i / (n - 1) for i in range(n)]
    return [
        {
            "frame": seg.link,
            "centre": [round(float(c), 6) for c in pt],
            "radius": round(big_r, 6),
            "group": seg.name.removesuffix("_capsule"),
        }
        for pt in pts
    ]


def kinect_spheres() -> list[dict]:
    """Spheres covering the Kinect body box (0.07 x 0.28 x 0.07 m) in ``kinect_link``."""
    return [
        {
            "frame": "kinect_link",
            "centre": [0.0, round(float(y), 6), 0.0],
            "radius": 0.06,
            "group": "kinect_body",
        }
        for y in np.linspace(-0.12, 0.12, 5)
    ]


def footprint_circles(spacing: float = 0.10, radius: float = 0.06) -> list[list[float]]:
    """Circles (x, y, radius) in base_link on the base footprint's boundary.

    With spacing ``s`` < 2 ``radius`` the circles cover the footprint outline: a
    map point at distance >= radius + c from every centre is >= c from the edge
    (minus (radius - sqrt(radius² - (s/2)²)) between centres, 1.3 cm here).
    """
    lo, hi = BASE_BOX_LO, BASE_BOX_HI
    corners = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    out = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1], strict=True):
        n = math.ceil(math.hypot(x1 - x0, y1 - y0) / spacing)
        for i in range(n):
            t = i / n
            out.append([round(x0 + t * (x1 - x0), 6), round(y0 + t * (y1 - y0), 6), radius])
    return out


SELF_COLLISION_GROUPS = (
    ("base_box", ("ulm_link2", "ulm_link3", "ulm_wrist", "ulm_tool")),
    ("kinect_body", ("ulm_link2", "ulm_link3", "ulm_wrist", "ulm_tool")),
    ("kinect_mast", ("ulm_link2", "ulm_link3", "ulm_wrist", "ulm_tool")),
    ("ulm_tool", ("ulm_column", "ulm_link1", "ulm_link2")),
    ("ulm_wrist", ("ulm_column", "ulm_link1")),
    ("ulm_link3", ("ulm_column",)),
)


def sonar_table() -> list[dict]:
    """Table 3.3 converted to base_link (x = X, y = -Z, z = Y; m, yaw rad).

    Table 3.2's axes are X forward, Y up, Z right; base_link is x forward, y left,
    z up, so y = -Z. Theta is counter-clockwise seen from above in both, so it is
    kept as the yaw (sensor 1, on the left side, looks at +90° = left). Heights
    are taken as measured from the floor (the base is 0.44 m tall).
    """
    out = []
    for sid, x, y_up, z_right, th in thesis.SONARS:
        out.append(
            {
                "id": sid,
                "xyz": [x / 1000, round(-z_right / 1000, 6), y_up / 1000],
                "yaw": round(math.radians(th), 9),
                "r": round(math.hypot(x, z_right) / 1000, 6),
                "gamma": round(math.atan2(-z_right, x), 9),
            }
        )
    return out


def build_model_dict() -> dict:
    """Everything the planner needs beyond the URDF (the model YAML contents)."""
    limits = RobotLimits()
    spheres = [s for seg in arm_segments() for s in spheres_for_segment(seg)]
    kx, ky, kz = KINECT_XYZ
    mast = Segment(
        "kinect_mast_capsule", "base_link", (kx, ky, BASE_BOX_HI[2]), (kx, ky, kz - 0.03), 0.025
    )
    spheres += spheres_for_segment(mast) + kinect_spheres()
    joints = {}
    for name, (lo, hi) in thesis.ARM_LIMITS_DEG.items():
        joints[name] = {
            "lower": round(math.radians(lo), 12),
            "upper": round(math.radians(hi), 12),
            "lower_deg": lo,
            "upper_deg": hi,
        }
    return {
        "name": "robuter_ulm",
        "generated_by": "wbmp.robot.model_gen (wbmp model build)",
        "urdf": "robuter_ulm.urdf",
        "joint_names": ["base_x", "base_y", "base_theta", *thesis.ARM_LIMITS_DEG],
        "joints": joints,
        "home_arm": [round(v, 12) for v in HOME_ARM],
        "limits": limits.to_dict(),
        "base": {
            "wheel_radius": WHEEL_RADIUS,
            "half_track": HALF_TRACK,
            "box_lo": list(BASE_BOX_LO),
            "box_hi": list(BASE_BOX_HI),
            "footprint_circles": footprint_circles(),
            "encoder_points_per_rev": thesis.ENCODER_POINTS_PER_REV,
            "encoder_quadrature": 4,
        },
        "arm": {
            "mount_xyz": list(ULM_MOUNT),
            "mdh": [
                {"alpha_deg": a, "d_mm": d, "theta": j, "a_mm": aa}
                for a, d, j, aa in thesis.MDH_ROWS
            ],
        },
        "tool_frame": "ulm_tool",
        "spheres": spheres,
        "self_collision": [{"a": a, "b": list(bs)} for a, bs in SELF_COLLISION_GROUPS],
        "kinect": {
            "frame": "kinect_optical",
            "link": "kinect_link",
            "mount_xyz": list(KINECT_XYZ),
            "mount_pitch_deg": 20.0,
            "width": thesis.KINECT["width"],
            "height": thesis.KINECT["height"],
            "fx": 525.0,
            "fy": 525.0,
            "cx": 319.5,
            "cy": 239.5,
            "min_range": thesis.KINECT["min_range"],
            "max_range": thesis.KINECT["max_range"],
        },
        "sonars": sonar_table(),
    }


def build_model_yaml() -> str:
    """The model YAML text."""
    head = "# generated by wbmp.robot.model_gen (`wbmp model build`); do not edit\n"
    return head + yaml.safe_dump(
        build_model_dict(), sort_keys=False, default_flow_style=None, width=100
    )


def write_models(folder) -> list:
    """Write ``robuter_ulm.urdf`` and ``robuter_ulm.yaml`` into ``folder``; return the paths."""

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    urdf, yml = folder / "robuter_ulm.urdf", folder / "robuter_ulm.yaml"
    urdf.write_text(build_urdf())
    yml.write_text(build_model_yaml())
    return [urdf, yml]


def stale_models(folder) -> list:
    """Paths in ``folder`` whose contents differ from freshly generated ones."""

    folder = Path(folder)
    fresh = {"robuter_ulm.urdf": build_urdf(), "robuter_ulm.yaml": build_model_yaml()}
    out = []
    for name, text in fresh.items():
        p = folder / name
        if not p.exists() or p.read_text() != text:
            out.append(p)
    return out
