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
        self._foot_bodies = tuple(b for b, _ in self._feet)
        self._sensors = np.array(self._sensor_xy)  # (2, 4, 2)
        self._sole_xy = np.array([c[:2] for c in self._sole])  # (2, 2)
        #: sole frames that are not the link frame (robot.toml ``sole_rpy``), else None
        self._sole_rot = (None if not any(any(f.sole_rpy) for _, f in self._feet)
                          else [f.sole_rot for _, f in self._feet])
        self._last_imu: tuple[float, np.ndarray] | None = None

    def q(self) -> np.ndarray:
        """(n,) joint angles, role convention."""
        return self._sign * self.backend.joint_state()[0]

    def qd(self) -> np.ndarray:
        """(n,) joint velocities, role convention."""
        return self._sign * self.backend.joint_state()[1]

    def foot_loads(self) -> np.ndarray:
        """(2, 4) load sensors (left, right), N, from the feet's contacts by corrected eq. 5.6.

        Inlined :func:`locoframe.analysis.load_sensors.sensor_loads` (same weights, tested
        against it) on ``backend.foot_contacts`` (the feet's contacts only, tested against the
        full decode): a feedback controller reads this every step.
        """
        body, position, fn = self.backend.foot_contacts(self._foot_bodies)
        out = np.zeros((2, 4))
        if not len(body):
            return out
        slot = (body == self._foot_bodies[1]).astype(int)  # (k,) 0 left, 1 right
        poses = [self.backend.link_pose(b) for b in self._foot_bodies]
        if self._sole_rot is None:
            origin = np.array([pose[0] for pose in poses])[slot]  # (k, 3)
            axes = np.array([pose[1][:, :2] for pose in poses])[slot]  # (k, 3, 2) sole x, y
            xy = ((position - origin)[:, :, None] * axes).sum(axis=1) - self._sole_xy[slot]
        else:  # the sole frame: centre and axes from the link frame
            centre = np.array([p + r @ c for (p, r), c in zip(poses, self._sole, strict=True)])
            axes = np.array([(r @ s)[:, :2] for (_, r), s in zip(poses, self._sole_rot,
                                                                  strict=True)])[slot]
            xy = ((position - centre[slot])[:, :, None] * axes).sum(axis=1)
        diff = self._sensors[slot] - xy[:, None, :]  # (k, 4, 2)
        delta = np.sqrt((diff * diff).sum(axis=2))  # (k, 4)
        at = delta <= AT_SENSOR_TOL_M
        if at.any():  # a contact at a sensor loads only that sensor (or those sensors)
            inv = np.where(at.any(axis=1, keepdims=True), at.astype(float),
                           1.0 / np.where(at, 1.0, delta))
        else:
            inv = 1.0 / delta
        share = inv * (np.maximum(fn, 0.0) / inv.sum(axis=1))[:, None]  # (k, 4)
        out[0] = share[slot == 0].sum(axis=0)
        out[1] = share[slot == 1].sum(axis=0)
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
