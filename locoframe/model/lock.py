"""Light joints outside the legs, fixed at their standing angle by ``robot init``.

A joint that is on no path from the root link to a foot, and that moves less than
:data:`LOCK_MASS_FRACTION` of the robot's mass (its child link and everything below it: a
finger, a thumb, a small hand), is written as a ``fixed`` joint in the package's model, at its
standing angle (docs/robots.md §2). The gait and the check never move such a joint; its servo
would hold it with gains sized by its own tiny inertia (kp ≤ 0.3 I/dt²), and on DART
Romeo's fingers so held left their ranges (RFinger33 at 1.73 rad, its limit 1.06 rad) and
failed the check. URDF models only: in an MJCF model such joints keep their servos (noted).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable

from locoframe.model.tree import RobotModel
from locoframe.urdf import axis_rotation, matrix_rpy

#: A joint outside the legs that moves less than this fraction of the robot's mass is fixed.
LOCK_MASS_FRACTION = 0.005


def subtree_mass(model: RobotModel, link: str) -> float:
    """Mass of ``link`` and every link below it, kg."""
    children = model.children()
    total, stack = 0.0, [link]
    while stack:
        name = stack.pop()
        inertial = model.inertials.get(name)
        total += inertial.mass if inertial is not None else 0.0
        stack += [j.child for j in children.get(name, [])]
    return total


def leg_joints(model: RobotModel, feet: Iterable[str]) -> set[str]:
    """Names of the joints on the paths from the root link to the ``feet`` links."""
    parent = model.parent_joint()
    out: set[str] = set()
    for link in feet:
        while link in parent:
            out.add(parent[link].name)
            link = parent[link].parent
    return out


def light_joints(model: RobotModel, movable: Iterable[str], feet: Iterable[str]) -> list[str]:
    """The joints of ``movable`` (names) to fix: off the legs, moving less than
    :data:`LOCK_MASS_FRACTION` of the robot's mass; in the model's joint order."""
    legs = leg_joints(model, feet)
    limit = LOCK_MASS_FRACTION * model.total_mass
    wanted = set(movable) - legs
    return [j.name for j in model.joints
            if j.name in wanted and subtree_mass(model, j.child) < limit]


def lock_urdf(tree: ET.ElementTree, model: RobotModel, angles: dict[str, float]) -> None:
    """Make each joint of ``angles`` (name -> standing angle, rad) ``fixed`` in the URDF
    ``tree``, its ``<origin rpy>`` turned by the angle about its axis so that the child link
    stays where it stood; its ``<limit>`` is dropped."""
    by_name = {j.name: j for j in model.joints}
    for el in tree.getroot().findall("joint"):
        name = el.get("name")
        if name not in angles:
            continue
        joint = by_name[name]
        rot = joint.rot @ axis_rotation(joint.axis, angles[name])
        origin = el.find("origin")
        if origin is None:
            origin = ET.SubElement(el, "origin", {"xyz": "0 0 0"})
        origin.set("rpy", " ".join(repr(float(v)) for v in matrix_rpy(rot)))
        el.set("type", "fixed")
        for tag in ("limit", "dynamics", "mimic", "safety_controller"):
            for sub in el.findall(tag):
                el.remove(sub)
