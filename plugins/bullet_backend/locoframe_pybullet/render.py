"""PyBullet's TinyRenderer for locoframe's videos: the renderer ``tiny`` (``--renderer tiny``,
the default; CPU only, no GPU or system library; docs/engines.md §2).

:class:`RobotScene` is a DIRECT client that loads the robot's own URDF, its visual geometry
included, and is posed from the recorded root pose and joint angles. Nothing is simulated on
that client. Only the robot is in the PyBullet scene: the ground, its grid and the soft shadows
are drawn by locoframe (:mod:`locoframe.render.camera`) and the robot is laid over them with the
renderer's segmentation mask. A ground plane in the scene would triple the cost of a frame
(TinyRenderer shades every pixel it covers).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pybullet

from locoframe.errors import ConfigError
from locoframe.hookspecs import hookimpl
from locoframe.quiet import quiet_stdout
from locoframe.renderer import BODY, LEFT, RIGHT, Renderer, leg_links
from locoframe.robot import Robot


class RobotScene:
    """One robot on a PyBullet DIRECT client, posed frame by frame."""

    def __init__(self, robot: Robot, *, colours: bool = True):
        p = self.p = pybullet
        if robot.model_format != "urdf":
            raise ConfigError(f"robot {robot.name!r}: rendering loads a URDF into PyBullet; "
                              f"its model is {robot.model_format.upper()}",
                              file=str(robot.spec_path), field="model")
        self.robot = robot
        with quiet_stdout():
            self.client = p.connect(p.DIRECT)
        c = self.client
        try:
            self.body = p.loadURDF(str(robot.urdf_path), useFixedBase=False, physicsClientId=c)
        except p.error as exc:
            p.disconnect(c)
            raise ConfigError(f"PyBullet cannot load {robot.urdf_path} for rendering: {exc}",
                              file=str(robot.spec_path), field="model") from exc
        n = p.getNumJoints(self.body, physicsClientId=c)
        index = {p.getJointInfo(self.body, i, physicsClientId=c)[1].decode(): i
                 for i in range(n)}
        self._joints = [index[name] for name in robot.joint_names]
        self._link_index = {p.getJointInfo(self.body, i, physicsClientId=c)[12].decode(): i
                            for i in range(n)}
        self._link_index[p.getBodyInfo(self.body, physicsClientId=c)[0].decode()] = -1
        info = p.getDynamicsInfo(self.body, -1, physicsClientId=c)
        self._com_local = np.array(info[3], float)  # base inertial frame in the root link frame
        self._com_orn = tuple(info[4])  # xyzw
        if colours:
            side = leg_links(robot)
            for name, link in self._link_index.items():
                colour = {"left": LEFT, "right": RIGHT}.get(side.get(name, ""), BODY)
                p.changeVisualShape(self.body, link, rgbaColor=colour, physicsClientId=c)

    def pose(self, q: np.ndarray, base_pos: np.ndarray, base_quat: np.ndarray) -> None:
        """Joint angles (nj,) (joint convention, role order) and root pose (3,), (4,) wxyz."""
        p, c = self.p, self.client
        w, x, y, z = (float(v) for v in base_quat)
        root_orn = (x, y, z, w)
        com, orn = p.multiplyTransforms([float(v) for v in base_pos], root_orn,
                                        self._com_local.tolist(), self._com_orn)
        p.resetBasePositionAndOrientation(self.body, com, orn, physicsClientId=c)
        for j, angle in zip(self._joints, q, strict=True):
            p.resetJointState(self.body, j, float(angle), physicsClientId=c)

    def link_frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of URDF link ``name`` as posed."""
        p, c = self.p, self.client
        link = self._link_index[name]
        if link < 0:
            pos, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=c)
            inv = p.invertTransform(self._com_local.tolist(), self._com_orn)
            pos, orn = p.multiplyTransforms(pos, orn, *inv)
        else:
            state = p.getLinkState(self.body, link, computeForwardKinematics=True,
                                   physicsClientId=c)
            pos, orn = state[4], state[5]
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return np.array(pos, float), rot

    def image(self, width: int, height: int, camera: Any) -> tuple[np.ndarray, np.ndarray]:
        """RGB (h, w, 3) uint8 and the robot's mask (h, w) bool, seen by ``camera`` (a
        :class:`~locoframe.render.camera.Camera`)."""
        p = self.p
        _, _, rgb, _, seg = p.getCameraImage(
            width, height, camera.view_list, camera.proj_list, renderer=p.ER_TINY_RENDERER,
            shadow=0,
            lightDirection=[0.4, 0.6, 1.0], lightAmbientCoeff=0.55, lightDiffuseCoeff=0.5,
            lightSpecularCoeff=0.05, physicsClientId=self.client)
        rgb = np.asarray(rgb, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
        mask = np.asarray(seg).reshape(height, width) == self.body
        return rgb, mask

    def close(self) -> None:
        """Disconnect the client."""
        if self.client is not None:
            self.p.disconnect(self.client)
            self.client = None


class TinyRenderer(Renderer):
    """PyBullet's TinyRenderer on a DIRECT client per robot (:class:`RobotScene`)."""

    name = "tiny"
    description = "PyBullet's TinyRenderer (CPU, no GPU)"

    def scene(self, robot: Robot) -> RobotScene:
        """A DIRECT client posing ``robot``'s URDF, its legs coloured."""
        return RobotScene(robot)


@hookimpl
def locoframe_register_renderers() -> list[type]:
    """The ``tiny`` renderer."""
    return [TinyRenderer]
