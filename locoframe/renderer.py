"""The renderer interface: a plugin kind that pictures a robot for locoframe's videos.

A renderer (registered through ``locoframe_register_renderers``, chosen with ``--renderer
NAME``) makes one :class:`Scene` per robot: the robot alone, posed frame by frame from a
recording's root pose and joint angles, pictured by a camera as RGB and a pixel mask of the
robot. The ground, its grid, the shadows and the overlays are drawn by locoframe over it
(:mod:`locoframe.render.video`, :mod:`locoframe.render.camera`), so every renderer shares the
camera and the overlays. The renderers are in the engine plugins: ``tiny`` (PyBullet's
TinyRenderer, CPU only) in ``locoframe-pybullet``, ``mujoco`` (MuJoCo's own, through EGL) in
``locoframe-mujoco`` (docs/engines.md §2).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar, Protocol

import numpy as np

from locoframe.robot import Robot

RGBA = tuple[float, float, float, float]

#: Link colours (RGBA): the left leg, the right leg, everything else.
LEFT: RGBA = (0.27, 0.47, 0.80, 1.0)
RIGHT: RGBA = (0.90, 0.52, 0.20, 1.0)
BODY: RGBA = (0.78, 0.79, 0.82, 1.0)


class Scene(Protocol):
    """One robot, posed and pictured."""

    def pose(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Joint angles (nj,) (joint convention, role order) and root pose (3,), (4,) wxyz."""

    def link_frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of link ``name`` as posed."""

    def image(self, width: int, height: int, camera: Any) -> tuple[np.ndarray, np.ndarray]:
        """RGB (h, w, 3) uint8 and the robot's mask (h, w) bool, seen by ``camera`` (a
        :class:`~locoframe.render.camera.Camera`)."""

    def close(self) -> None:
        """Release what the scene holds (an engine client, a GL context)."""


class Renderer(ABC):
    """Makes the scenes of one video (subclass with a ``name``; registered as a plugin)."""

    name: ClassVar[str]
    #: One line for ``locoframe plugins`` and ``--renderer``'s help.
    description: ClassVar[str] = ""

    @abstractmethod
    def scene(self, robot: Robot) -> Scene:
        """A scene of ``robot``, its legs coloured as :func:`link_colours` says; a robot the
        renderer cannot picture is a :class:`~locoframe.errors.ConfigError`."""

    def close(self) -> None:  # noqa: B027  (most renderers hold nothing beyond their scenes)
        """Release what the renderer holds beyond its scenes (closed first, by the caller)."""


def leg_links(robot: Robot) -> dict[str, str]:
    """Link name -> ``"left"`` / ``"right"`` for the links between each foot and the first
    link the two feet's chains share (the legs)."""
    parent = {j.child: j.parent for j in robot.urdf.joints}

    def chain(link: str) -> list[str]:
        out = [link]
        while out[-1] in parent:
            out.append(parent[out[-1]])
        return out

    left, right = chain(robot.foot("left").link), chain(robot.foot("right").link)
    shared = set(left) & set(right)
    return {**{lk: "left" for lk in left if lk not in shared},
            **{lk: "right" for lk in right if lk not in shared}}


def link_colours(robot: Robot) -> dict[str, RGBA]:
    """Link name -> RGBA of the legs' links (:data:`LEFT`, :data:`RIGHT`); others :data:`BODY`."""
    return {name: {"left": LEFT, "right": RIGHT}[side] for name, side in leg_links(robot).items()}
