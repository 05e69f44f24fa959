"""The robot model the core works with, whatever file it came from: :class:`RobotModel`.

It extends :class:`locoframe.urdf.UrdfModel` (so every consumer of the URDF reader keeps
working) with all the collision geometry (:mod:`locoframe.model.geometry`), the file format,
the joint to a ``world`` link if the file had one, the links that had no ``<inertial>`` and
joint anchors (MJCF joints may sit away from their body's origin).

Joints are stored parent-first (a topological order), whatever order the file used.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from locoframe.errors import ModelLoadError
from locoframe.model.geometry import Geom, lowest_point
from locoframe.urdf import Inertial, Joint, UrdfModel, axis_rotation

#: Mass given to every link without an inertial, on every engine (the same per-body masses
#: everywhere): small enough not to count, large enough for every engine to accept it.
MASSLESS_KG = 1e-9
MASSLESS_INERTIA = 1e-13  # kg m^2, each principal moment


def massless_inertial() -> Inertial:
    """The inertial given to links that have none."""
    return Inertial(MASSLESS_KG, np.zeros(3), MASSLESS_INERTIA * np.eye(3))


@dataclass(frozen=True)
class RobotModel(UrdfModel):
    """A robot model (URDF or MJCF) as the core sees it; see the module docstring."""

    geoms: dict[str, tuple[Geom, ...]] = field(default_factory=dict)
    format: str = "urdf"
    base_joint: str | None = None  # "floating" or "fixed": the file's joint to a world link
    massless: tuple[str, ...] = ()  # links the file gave no inertial (given MASSLESS_KG)
    anchors: dict[str, np.ndarray] = field(default_factory=dict)  # joint -> point in child
    notes: tuple[str, ...] = ()  # what the reader changed or ignored, for the user
    #: the file's named postures (MJCF keyframes), in file order: (name, joint -> angle, rad)
    keyframes: tuple[tuple[str, dict[str, float]], ...] = ()

    def link_poses(self, q: dict[str, float]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """World pose (position (3,), rotation (3, 3)) of every link, root at the origin."""
        poses = {self.root: (np.zeros(3), np.eye(3))}
        for j in self.joints:
            p, r = poses[j.parent]
            pos, rot = p + r @ j.xyz, r @ j.rot
            if j.type in ("revolute", "continuous"):
                turn = axis_rotation(j.axis, q.get(j.name, 0.0))
                a = self.anchors.get(j.name)
                if a is not None:
                    pos = pos + rot @ a - rot @ turn @ a
                rot = rot @ turn
            elif j.type == "prismatic":
                pos = pos + rot @ (j.axis * q.get(j.name, 0.0))
            poses[j.child] = (pos, rot)
        return poses

    def lowest_z(self, q: dict[str, float], links: list[str] | None = None) -> float:
        """Lowest world z of the collision geometry of ``links`` (default: all), root at 0."""
        poses = self.link_poses(q)
        names = self.geoms if links is None else links
        return min((lowest_point(self.geoms.get(n, ()), *poses[n]) for n in names),
                   default=math.inf)

    def world_points(self, q: dict[str, float], link: str) -> np.ndarray:
        """Surface points (k, 3) of a link's collision geometry, root link frame at 0."""
        p, r = self.link_poses(q)[link]
        pts = [g.points() for g in self.geoms.get(link, ())]
        return p + np.concatenate(pts) @ r.T if pts else np.zeros((0, 3))

    def children(self) -> dict[str, list[Joint]]:
        """Link -> the joints whose parent it is (file order within a link)."""
        out: dict[str, list[Joint]] = {}
        for j in self.joints:
            out.setdefault(j.parent, []).append(j)
        return out

    def parent_joint(self) -> dict[str, Joint]:
        """Link -> the joint whose child it is (every link but the root)."""
        return {j.child: j for j in self.joints}


def topological(path: Path, links: tuple[str, ...], joints: list[Joint]
                ) -> tuple[str, list[Joint]]:
    """(root, joints parent-first): the kinematic tree, checked; any file order is fine."""
    known = set(links)
    parent_of: dict[str, Joint] = {}
    for j in joints:
        for end in (j.parent, j.child):
            if end not in known:
                raise ModelLoadError(f"{path}: joint {j.name!r} names link {end!r}, which is "
                                     "not defined")
        if j.child in parent_of:
            raise ModelLoadError(f"{path}: link {j.child!r} is the child of two joints, "
                                 f"{parent_of[j.child].name!r} and {j.name!r} (closed loops "
                                 "are not supported)")
        parent_of[j.child] = j
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        raise ModelLoadError(f"{path}: expected one root link, found {roots or 'none'} "
                             "(a loop, or several unconnected parts)")
    by_parent: dict[str, list[Joint]] = {}
    for j in joints:
        by_parent.setdefault(j.parent, []).append(j)
    order: list[Joint] = []
    todo = deque([roots[0]])
    while todo:
        link = todo.popleft()
        for j in by_parent.get(link, ()):
            order.append(j)
            todo.append(j.child)
    if len(order) != len(joints):
        loose = sorted({j.name for j in joints} - {j.name for j in order})
        raise ModelLoadError(f"{path}: joints not connected to the root {roots[0]!r}: "
                             f"{', '.join(loose)} (a kinematic loop?)")
    return roots[0], order
