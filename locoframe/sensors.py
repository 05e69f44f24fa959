"""The robot's own sensors, read from a backend: joint encoders, foot load sensors, torso IMU.

Used by :class:`locoframe.controller.Observation`; each reading is computed only when asked for.
"""

from __future__ import annotations

import numpy as np

from locoframe.analysis.load_sensors import AT_SENSOR_TOL_M
from locoframe.backend import GRAVITY, Backend
from locoframe.errors import ConfigError
from locoframe.robot import Robot
from locoframe.rotations import quat_to_matrix


class RobotSensors:
    """Readings in the robot's terms (role order and convention, sensor frames)."""

    def __init__(self, backend: Backend, robot: Robot):
        self.backend = backend
        self.robot = robot
        self._sign = robot.sign
        self._feet = [(backend.body_index(f.link), f) for f in
                      (robot.foot("left"), robot.foot("right"))]
        self._sensor_xy = [np.asarray(f.sensors, float) for _, f in self._feet]
        self._sole = [np.asarray(f.sole_center, float) for _, f in self._feet]
        self._last_imu: tuple[float, np.ndarray] | None = None

    def q(self) -> np.ndarray:
        """(n,) joint angles, role convention."""
        return self._sign * self.backend.joint_state()[0]

    def qd(self) -> np.ndarray:
        """(n,) joint velocities, role convention."""
        return self._sign * self.backend.joint_state()[1]

    def foot_loads(self) -> np.ndarray:
        """(2, 4) load sensors (left, right), N, from the contacts by corrected eq. 5.6.

        Inlined :func:`locoframe.analysis.load_sensors.sensor_loads` (same weights, tested
        against it): a feedback controller reads this every step.
        """
        contacts = self.backend.contacts()
        out = np.zeros((2, 4))
        for k, (body, _foot) in enumerate(self._feet):
            sel = contacts.body == body
            if not sel.any():
                continue
            pos, rot = self.backend.link_pose(body)
            xy = ((contacts.position[sel] - pos) @ rot)[:, :2] - self._sole[k][:2]
            fn = (contacts.force[sel] * contacts.normal[sel]).sum(axis=1)
            diff = self._sensor_xy[k][:, None, :] - xy[None, :, :]  # (4, m, 2)
            delta = np.sqrt((diff * diff).sum(axis=2))
            at = delta <= AT_SENSOR_TOL_M
            inv = np.where(at, 1.0, 1.0 / np.where(at, 1.0, delta))
            inv = np.where(at.any(axis=0), at.astype(float), inv)
            out[k] = (inv / inv.sum(axis=0)) @ np.maximum(fn, 0.0)
        return out

    def imu(self) -> dict[str, np.ndarray]:
        """Torso orientation (4,) wxyz, gyro (3,) rad/s, specific force (3,) m/s^2, torso frame.

        The IMU sits at the torso link origin, which must be the model's root link. The
        accelerometer differences the root velocity between two readings (the first reading, or
        one after a gap, reads gravity only).
        """
        if self.robot.spec.torso_link != self.robot.urdf.root:
            raise ConfigError(f"the IMU needs torso_link {self.robot.spec.torso_link!r} to be "
                              f"the URDF root {self.robot.urdf.root!r}",
                              file=str(self.robot.spec_path), field="torso_link")
        _, quat = self.backend.base_pose()
        lin, ang = self.backend.base_velocity()
        t = self.backend.time
        acc = np.zeros(3)
        if self._last_imu is not None and t > self._last_imu[0]:
            acc = (lin - self._last_imu[1]) / (t - self._last_imu[0])
        self._last_imu = (t, lin)
        rot = quat_to_matrix(quat)
        return {"orientation": quat, "gyro": rot.T @ ang,
                "accel": rot.T @ (acc + np.array([0.0, 0.0, GRAVITY]))}
