"""Moving the root link's frame: the same robot, its root origin elsewhere in the root body.

The torso origin is where locoframe measures the robot's height (the fall criterion) and
where the IMU sits. Some exported models put the root origin at or below the soles (the
Berkeley Humanoid Lite's base frame is on the ground); ``robot init`` then moves it to the
root body's centre of mass (docs/robots.md §2). Only the root frame's translation changes:
everything the root body holds (inertial, geometry, sites, child joints or bodies) is shifted
by −c, so the robot's bodies, masses and joints are where they were.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import replace

import numpy as np

from locoframe.model.geometry import Geom
from locoframe.model.tree import RobotModel
from locoframe.urdf import Box, Inertial


def shift_root(model: RobotModel, c: np.ndarray) -> RobotModel:
    """``model`` with its root frame's origin moved to ``c`` (3,), in the old root frame."""
    root = model.root
    inertials = dict(model.inertials)
    old = inertials[root]
    inertials[root] = Inertial(old.mass, old.com - c, old.inertia)
    geoms = dict(model.geoms)
    geoms[root] = tuple(Geom(g.kind, g.xyz - c, g.rot, g.size, g.mesh, g.name)
                        for g in geoms.get(root, ()))
    boxes = dict(model.boxes)
    boxes[root] = tuple(Box(b.center - c, b.size) for b in boxes.get(root, ()))
    joints = tuple(replace(j, xyz=j.xyz - c) if j.parent == root else j for j in model.joints)
    return replace(model, inertials=inertials, geoms=geoms, boxes=boxes, joints=joints)


def _vec(text: str | None) -> np.ndarray:
    return np.array([float(v) for v in (text or "0 0 0").split()])


def xml_floats(v: np.ndarray) -> str:
    """Numbers as an XML attribute value: space-separated, each exact (``repr``)."""
    return " ".join(repr(float(x)) for x in v)


def shift_root_xml(tree: ET.ElementTree, fmt: str, root: str, c: np.ndarray) -> None:
    """The same change in a model file's tree (URDF or self-contained MJCF)."""
    top = tree.getroot()
    if fmt == "mjcf":
        body = next(b for b in top.iter("body") if b.get("name") == root)
        for el in body:
            if el.tag in ("joint", "freejoint"):
                continue
            if "fromto" in el.attrib:
                ft = _vec(el.get("fromto"))
                el.set("fromto", xml_floats(np.concatenate([ft[:3] - c, ft[3:] - c])))
            elif el.tag in ("inertial", "geom", "site", "body", "camera", "light", "frame"):
                el.set("pos", xml_floats(_vec(el.get("pos")) - c))
        return
    link = next(el for el in top.findall("link") if el.get("name") == root)
    places = [*link.findall("inertial"), *link.findall("visual"), *link.findall("collision")]
    places += [j for j in top.findall("joint")
               if j.find("parent") is not None and j.find("parent").get("link") == root]
    for el in places:
        origin = el.find("origin")
        if origin is None:
            origin = ET.SubElement(el, "origin")
        origin.set("xyz", xml_floats(_vec(origin.get("xyz")) - c))
