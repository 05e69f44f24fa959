"""A URDF of a :class:`~locoframe.model.tree.RobotModel` read from an MJCF, for the engines that
have no usable MJCF reader (PyBullet's ``loadMJCF`` ignores ``<default>`` classes, DART's reader
turns the free joint into a fixed one and mis-scales meshes: docs/engines.md §3, §4).

It holds what locoframe's MJCF reader keeps (:mod:`locoframe.model.mjcf_reader`), which is what
every engine simulates: the links (one per hinge; a body with several hinges is a chain), their
inertials, the hinge axes, ranges and torque limits, and the collision geometry. A capsule is
written as the cylinder and the two spheres it is the union of (URDF has no capsule), a mesh by
its absolute path and scale. A hinge whose axis runs through a point away from its body's origin
(MJCF ``<joint pos>``) gets a massless link at that point, so that the body's own frame stays
where MuJoCo has it. What the reader drops (MuJoCo's actuators, joint damping, armature and
friction loss, contact parameters, visual geoms) the engines do not use either
(docs/engines.md §1).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from locoframe.model.geometry import Geom
from locoframe.model.reframe import xml_floats
from locoframe.model.tree import RobotModel, massless_inertial
from locoframe.urdf import Inertial, Joint, matrix_rpy


def _origin(parent: ET.Element, xyz: np.ndarray, rot: np.ndarray) -> None:
    ET.SubElement(parent, "origin", {"xyz": xml_floats(xyz), "rpy": xml_floats(matrix_rpy(rot))})


def _inertial(link: ET.Element, i: Inertial) -> None:
    el = ET.SubElement(link, "inertial")
    ET.SubElement(el, "origin", {"xyz": xml_floats(i.com), "rpy": "0 0 0"})
    ET.SubElement(el, "mass", {"value": repr(float(i.mass))})
    m = i.inertia
    ET.SubElement(el, "inertia", {k: repr(float(m[a, b])) for k, (a, b) in {
        "ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1), "ixz": (0, 2),
        "iyz": (1, 2)}.items()})


def _shapes(g: Geom) -> list[tuple[np.ndarray, str, dict[str, str]]]:
    """(centre in the geom frame, URDF tag, attributes) of the URDF shapes of one geom."""
    s = g.size
    if g.kind == "box":
        return [(np.zeros(3), "box", {"size": xml_floats(s)})]
    if g.kind == "sphere":
        return [(np.zeros(3), "sphere", {"radius": repr(float(s[0]))})]
    if g.kind == "mesh":
        return [(np.zeros(3), "mesh", {"filename": str(g.mesh), "scale": xml_floats(s)})]
    radius, length = {"radius": repr(float(s[0]))}, float(s[1])
    cylinder = [(np.zeros(3), "cylinder", radius | {"length": repr(length)})]
    if g.kind == "cylinder":
        return cylinder
    ends = [(np.array([0.0, 0.0, z]), "sphere", radius) for z in (-length / 2, length / 2)]
    return cylinder + ends  # a capsule


def _link(robot: ET.Element, name: str, inertial: Inertial | None, geoms: tuple[Geom, ...]
          ) -> None:
    link = ET.SubElement(robot, "link", {"name": name})
    _inertial(link, inertial or massless_inertial())
    for g in geoms:
        for centre, tag, attrs in _shapes(g):
            col = ET.SubElement(link, "collision", {"name": g.name} if g.name else {})
            _origin(col, g.xyz + g.rot @ centre, g.rot)
            ET.SubElement(ET.SubElement(col, "geometry"), tag, attrs)


def _joint(robot: ET.Element, j: Joint, child: str, xyz: np.ndarray, rot: np.ndarray) -> None:
    el = ET.SubElement(robot, "joint", {"name": j.name, "type": j.type})
    ET.SubElement(el, "parent", {"link": j.parent})
    ET.SubElement(el, "child", {"link": child})
    _origin(el, xyz, rot)
    if j.type == "fixed":
        return
    ET.SubElement(el, "axis", {"xyz": xml_floats(j.axis)})
    limit = {"effort": repr(j.effort if math.isfinite(j.effort) else 0.0),
             "velocity": repr(j.velocity if math.isfinite(j.velocity) else 0.0)}
    if j.type == "revolute":
        limit |= {"lower": repr(float(j.lower)), "upper": repr(float(j.upper))}
    ET.SubElement(el, "limit", limit)


def mjcf_urdf_text(model: RobotModel) -> str:
    """The URDF text of ``model`` (see the module docstring)."""
    robot = ET.Element("robot", {"name": model.name})
    for name in model.links:
        _link(robot, name, model.inertials.get(name), model.geoms.get(name, ()))
    for j in model.joints:
        a = model.anchors.get(j.name)
        if a is None:
            _joint(robot, j, j.child, j.xyz, j.rot)
            continue
        pivot = f"{j.child}@{j.name}"  # the axis point: the joint turns this link
        _link(robot, pivot, None, ())
        _joint(robot, j, pivot, j.xyz + j.rot @ a, j.rot)
        fixed = Joint(f"{pivot}_fixed", "fixed", pivot, j.child, -a, np.eye(3), j.axis,
                      -math.inf, math.inf, math.inf, math.inf)
        _joint(robot, fixed, j.child, -a, np.eye(3))
    ET.indent(robot)
    return ET.tostring(robot, encoding="unicode") + "\n"
