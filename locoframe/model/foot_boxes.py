"""Mesh feet as boxes: the collision geometry ``robot init`` gives a foot that has a mesh.

Engines collide meshes differently: MuJoCo and PyBullet collide a mesh's convex hull, DART's
own collision detector lets a mesh sink into the ground (3.5 cm on Romeo, 16 cm on the Unitree
H1-2), and DART's FCL detector collides every triangle (dozens of contacts per foot, 15 to 75
times slower a step: docs/engines.md §4). A box collides alike on all three, with four contacts.
So the package's model replaces the collision geometry of each foot that has a mesh by one box:
its bottom face is the sole rectangle of the spec (the footprint of the foot's lowest geometry,
in the sole frame: docs/robots.md §2), its top the foot geometry's highest point above the sole.
The foot's visuals are unchanged.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import numpy as np

from locoframe.model.geometry import Geom
from locoframe.model.reframe import xml_floats
from locoframe.model.tree import RobotModel
from locoframe.urdf import matrix_rpy, rpy_matrix

MIN_HEIGHT_M = 0.01  # the box is at least this tall


def foot_box(model: RobotModel, q: dict[str, float], sole: dict[str, Any]) -> Geom | None:
    """The box (in the foot's link frame) that replaces the collision geometry of the foot
    ``sole["link"]`` at the standing joint angles ``q``, if any of it is a mesh; ``sole``: the
    spec's ``[[feet]]`` entry (``sole_center``, ``sole_size``, ``sole_rpy``)."""
    link = sole["link"]
    geoms = model.geoms.get(link, ())
    if not any(g.kind == "mesh" for g in geoms):
        return None
    rot = rpy_matrix(np.asarray(sole["sole_rpy"], float))  # sole frame in the link frame
    centre = np.asarray(sole["sole_center"], float)
    above = (np.concatenate([g.points() for g in geoms]) - centre) @ rot  # sole frame
    height = max(float(above[:, 2].max()), MIN_HEIGHT_M)
    size = np.array([*sole["sole_size"], height], float)
    return Geom("box", centre + rot @ np.array([0.0, 0.0, height / 2]), rot, size,
                name=f"{link}_sole_box")


def foot_boxes(model: RobotModel, q: dict[str, float], soles: list[dict[str, Any]],
               notes: list[str]) -> dict[str, Geom]:
    """Link -> the box of :func:`foot_box`, for each of the ``soles`` that has a mesh; each
    replacement is a line in ``notes``."""
    out = {}
    for sole in soles:
        box = foot_box(model, q, sole)
        if box is None:
            continue
        link = sole["link"]
        out[link] = box
        meshes = sorted({g.mesh.name for g in model.geoms[link] if g.kind == "mesh"})
        notes.append(f"foot {link!r}: its collision geometry (mesh {', '.join(meshes)}) is a box "
                     f"in the package's model, {' × '.join(f'{v:.3f}' for v in box.size)} m on "
                     "the sole rectangle, so that every engine collides it alike (DART's own "
                     "detector lets meshes sink into the ground); its visuals are unchanged")
    return out


def replace_foot_geometry(tree: ET.ElementTree, fmt: str, boxes: dict[str, Geom]) -> None:
    """In a model file's tree (URDF, or self-contained MJCF), make ``boxes`` (link -> box) the
    only collision geometry of their links. URDF: the link's ``<collision>`` elements are
    replaced. MJCF: the body's geoms stop colliding (``contype = conaffinity = 0``: visual)
    and a massless box geom that collides is added."""
    top = tree.getroot()
    tag = "body" if fmt == "mjcf" else "link"
    for el in top.iter(tag):
        box = boxes.get(el.get("name"))
        if box is None:
            continue
        if fmt == "mjcf":
            for geom in el.findall("geom"):
                geom.set("contype", "0")
                geom.set("conaffinity", "0")
            ET.SubElement(el, "geom", {
                "name": box.name, "type": "box", "size": xml_floats(box.size / 2),
                "pos": xml_floats(box.xyz), "xyaxes": xml_floats(box.rot[:, :2].T.ravel()),
                "contype": "1", "conaffinity": "1", "mass": "0"})
            continue
        for col in el.findall("collision"):
            el.remove(col)
        col = ET.SubElement(el, "collision", {"name": box.name})
        ET.SubElement(col, "origin", {"xyz": xml_floats(box.xyz),
                                      "rpy": xml_floats(matrix_rpy(box.rot))})
        ET.SubElement(ET.SubElement(col, "geometry"), "box", {"size": xml_floats(box.size)})
