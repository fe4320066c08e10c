"""The robot in meshcat: URDF geometry as meshcat primitives, posed by pinocchio FK.

Each geometry object ``name`` of the pinocchio ``GeometryModel`` becomes a node
``<prefix>/<name>`` whose transform is its world placement ``oMg``; the shape
itself sits in a child node with a fixed local correction (meshcat cylinders
have their axis along local y, coal cylinders and capsules along z).
"""

from __future__ import annotations

import logging

import coal
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

log = logging.getLogger("wbmp")

#: Rotation taking meshcat's cylinder axis (y) onto coal's (z): R_x(+90 deg).
Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])


def rgba_to_material(rgba, opacity: float | None = None) -> g.MeshPhongMaterial:
    """Phong material from an RGBA colour in [0, 1] (alpha = opacity unless given)."""
    rgba = np.clip(np.asarray(rgba, float).reshape(-1), 0.0, 1.0)
    r, gr, b = (int(round(255 * c)) for c in rgba[:3])
    alpha = float(rgba[3]) if opacity is None and len(rgba) > 3 else (opacity or 1.0)
    return g.MeshPhongMaterial(color=(r << 16) | (gr << 8) | b, opacity=alpha, reflectivity=0.3)


def _translate_z(z: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = z
    return T


def shape_parts(shape) -> list[tuple[str, object, np.ndarray]]:
    """meshcat geometries ``(part_name, geometry, local_T (4, 4))`` for one coal shape.

    Boxes, spheres, cylinders (axis z) and capsules (cylinder + two end spheres)
    are supported; anything else yields an empty list (and a debug log line).
    """
    if isinstance(shape, coal.Box):
        return [("box", g.Box(list(2.0 * np.asarray(shape.halfSide))), np.eye(4))]
    if isinstance(shape, coal.Sphere):
        return [("sphere", g.Sphere(float(shape.radius)), np.eye(4))]
    if isinstance(shape, coal.Cylinder):
        return [("cyl", g.Cylinder(2.0 * float(shape.halfLength), float(shape.radius)), Y_TO_Z)]
    if isinstance(shape, coal.Capsule):
        r, h = float(shape.radius), float(shape.halfLength)
        return [
            ("cyl", g.Cylinder(2.0 * h, r), Y_TO_Z),
            ("top", g.Sphere(r), _translate_z(h)),
            ("bottom", g.Sphere(r), _translate_z(-h)),
        ]
    log.debug("viz: no meshcat primitive for %s", type(shape).__name__)
    return []


class RobotGeometry:
    """Draw and pose a robot's geometry model in a meshcat visualizer.

    Parameters
    ----------
    robot : wbmp.robot.Robot
        Provides ``model`` and ``visual_model`` (or ``collision_model``).
    prefix : str
        meshcat path of the robot's root node.
    which : {"visual", "collision"}
        Which pinocchio ``GeometryModel`` to draw.
    opacity : float, optional
        Overrides the URDF alpha of every part.
    rgba : (4,) floats, optional
        One colour for every part instead of the URDF colours.
    """

    def __init__(
        self, robot, prefix: str = "wbmp/robot", which: str = "visual", opacity=None, rgba=None
    ):
        if which not in ("visual", "collision"):
            raise ValueError(f"which must be 'visual' or 'collision', got {which!r}")
        self.robot = robot
        self.prefix = prefix.strip("/")
        self.model = robot.model
        self.geom_model = robot.visual_model if which == "visual" else robot.collision_model
        self.data = self.model.createData()
        self.geom_data = pin.GeometryData(self.geom_model)
        self.opacity = opacity
        self.rgba = None if rgba is None else tuple(float(c) for c in rgba)
        self.names = [obj.name for obj in self.geom_model.geometryObjects]

    def node(self, name: str) -> str:
        """meshcat path of geometry ``name``."""
        return f"{self.prefix}/{name}"

    def draw(self, vis) -> int:
        """Create every part under ``prefix``; returns the number of meshcat objects."""
        count = 0
        for obj in self.geom_model.geometryObjects:
            colour = obj.meshColor if self.rgba is None else self.rgba
            material = rgba_to_material(colour, self.opacity)
            for part, geom, local in shape_parts(obj.geometry):
                child = vis[self.node(obj.name)][part]
                child.set_object(geom, material)
                child.set_transform(local)
                count += 1
        return count

    def placements(self, q) -> list[np.ndarray]:
        """World placements (4, 4) of every geometry at configuration ``q`` (9,)."""
        q = np.asarray(q, float).reshape(self.model.nq)
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geom_model, self.geom_data)
        return [np.array(M.homogeneous) for M in self.geom_data.oMg]

    def set_configuration(self, vis, q) -> None:
        """Move the drawn robot to configuration ``q`` (9,) (one transform per part)."""
        for name, T in zip(self.names, self.placements(q), strict=True):
            vis[self.node(name)].set_transform(T)
