"""MuJoCo's own renderer for locoframe's videos (``--renderer mujoco``; docs/engines.md §2).

:class:`MujocoRenderer` is the renderer ``mujoco`` (a :class:`locoframe.renderer.Renderer`).
Its :class:`MujocoScene` poses the backend's compiled model from a recording's root pose and
joint angles and renders it with ``mujoco.Renderer`` through EGL (no display;
``MUJOCO_GL=egl``, which must be set before mujoco is imported: ``locoframe`` sets it when
``--renderer mujoco`` is given). The picture is the robot only: locoframe composites it over
its own ground, grid, shadows and overlays with the robot's pixel mask, from MuJoCo's
segmentation rendering, so both renderers share the camera and the overlays.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from locoframe.errors import ConfigError
from locoframe.hookspecs import hookimpl
from locoframe.renderer import BODY, Renderer, link_colours
from locoframe.robot import Robot


class MujocoScene:
    """One robot model posed frame by frame and rendered offscreen."""

    def __init__(self, model: mujoco.MjModel, qadr: np.ndarray, colours: dict[str, tuple],
                 body: tuple = (0.78, 0.79, 0.82, 1.0)):
        """``colours``: link name -> RGBA; other links ``body``."""
        self.m = model
        model.geom_rgba[model.geom_bodyid != 0] = body
        model.vis.headlight.ambient[:] = 0.45
        model.vis.headlight.diffuse[:] = 0.55
        self.d = mujoco.MjData(model)
        self._qadr = qadr
        self._renderer: Any = None
        self._size: tuple[int, int] | None = None
        body_side = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b): b
                     for b in range(model.nbody)}
        for name, rgba in colours.items():
            b = body_side.get(name)
            if b is not None:
                model.geom_rgba[model.geom_bodyid == b] = rgba
        self._robot_geom = model.geom_bodyid != 0

    def pose(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Joint angles (nj,) (joint convention, role order) and root pose (3,), (4,) wxyz."""
        d = self.d
        d.qpos[0:3] = base_pos
        d.qpos[3:7] = base_quat
        d.qpos[self._qadr] = q
        mujoco.mj_kinematics(self.m, d)

    def link_frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of link ``name`` as posed."""
        b = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, name)
        return self.d.xpos[b].copy(), self.d.xmat[b].reshape(3, 3).copy()

    def image(self, width: int, height: int, camera: Any) -> tuple[np.ndarray, np.ndarray]:
        """RGB (h, w, 3) uint8 and the robot's mask (h, w) bool, seen by locoframe's
        :class:`~locoframe.render.camera.Camera` ``camera`` (same eye, target and fov)."""
        r = self._renderer_for(width, height)
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = camera.target
        off = camera.eye - camera.target
        dist = float(np.linalg.norm(off))
        cam.distance = dist
        # MuJoCo looks along (cos el cos az, cos el sin az, sin el): the reverse of the offset
        cam.azimuth = math.degrees(math.atan2(-off[1], -off[0]))
        cam.elevation = math.degrees(math.asin(-off[2] / dist))
        self.m.vis.global_.fovy = camera.spec.fov_deg
        r.disable_segmentation_rendering()
        r.update_scene(self.d, cam)
        rgb = r.render().copy()
        r.enable_segmentation_rendering()
        r.update_scene(self.d, cam)
        seg = r.render()
        geom = (seg[:, :, 1] == int(mujoco.mjtObj.mjOBJ_GEOM)) & (seg[:, :, 0] >= 0)
        ids = np.where(geom, seg[:, :, 0], 0)
        return rgb, geom & self._robot_geom[ids]

    def _renderer_for(self, width: int, height: int) -> Any:
        if self._size != (width, height):
            self.close()
            self.m.vis.global_.offwidth = max(self.m.vis.global_.offwidth, width)
            self.m.vis.global_.offheight = max(self.m.vis.global_.offheight, height)
            try:
                self._renderer = mujoco.Renderer(self.m, height, width)
            except Exception as exc:  # no EGL, or mujoco imported without MUJOCO_GL=egl
                raise ConfigError(
                    f"MuJoCo's renderer cannot start ({type(exc).__name__}: {exc}); it needs "
                    "EGL and MUJOCO_GL=egl set before mujoco is imported (the locoframe "
                    "command does that for --renderer mujoco); the default renderer "
                    "(--renderer tiny) needs neither", field="renderer") from None
            self._size = (width, height)
        return self._renderer

    def close(self) -> None:
        """Release the renderer (its GL context)."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
            self._size = None


class MujocoRenderer(Renderer):
    """MuJoCo's renderer: each robot compiled by a :class:`~locoframe_mujoco.MujocoBackend`
    (at its default settings; nothing is simulated), pictured by a :class:`MujocoScene`."""

    name = "mujoco"
    description = "MuJoCo's own renderer (needs EGL)"

    def __init__(self) -> None:
        self._backends: list[Any] = []

    def scene(self, robot: Robot) -> MujocoScene:
        """A copy of the robot's compiled model, its legs coloured."""
        from locoframe_mujoco.backend import MujocoBackend

        backend = MujocoBackend()
        self._backends.append(backend)
        backend.load(robot)
        return backend.render_scene(link_colours(robot), BODY)

    def close(self) -> None:
        """Close the backends that compiled the models."""
        for backend in self._backends:
            backend.close()
        self._backends.clear()


@hookimpl
def locoframe_register_renderers() -> list[type]:
    """The ``mujoco`` renderer."""
    return [MujocoRenderer]
