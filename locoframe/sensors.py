"""The robot's own sensors, read from a backend: joint encoders, foot load sensors, torso IMU.

Used by :class:`locoframe.controller.Observation`; each reading is computed only when asked for.
"""

from __future__ import annotations

import numpy as np

from locoframe import sensor_kernels as kernels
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
        self._sole = [np.asarray(f.sole_center, float) for _, f in self._feet]
        self._foot_bodies = tuple(b for b, _ in self._feet)
        self._sensors = np.array([f.sensors for _, f in self._feet], float)  # (2, 4, 2)
        self._sole_xy = np.array([c[:2] for c in self._sole])  # (2, 2)
        #: sole frames that are not the link frame (robot.toml ``sole_rpy``), else None
        self._sole_rot = (None if not any(any(f.sole_rpy) for _, f in self._feet)
                          else [f.sole_rot for _, f in self._feet])
        self._last_imu: tuple[float, np.ndarray] | None = None
        # sensors in the frame _sole_frames returns: link frame (the sole centre added back)
        # unless the sole has its own frame
        self._sensors_link = (self._sensors if self._sole_rot is not None
                              else self._sensors + self._sole_xy[:, None, :])  # (2, 4, 2)
        self._foot_array = np.array(self._foot_bodies)
        self._sole_arr = np.array(self._sole)  # (2, 3) sole centres, link frame
        # the engine's one-call reading and its fixed arguments, looked up once (it runs
        # every step of a feedback run; docs/timing.md §3): None where the sole has its frame
        # or the engine lacks the capability
        self._engine_loads = (
            backend.foot_sensor_reader(self._foot_bodies, self._sensors_link, AT_SENSOR_TOL_M)
            if self._sole_rot is None and backend.capabilities.foot_sensor_loads else None)
        self._loads_shape = (2, self._sensors_link.shape[1])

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
        full decode): a feedback controller reads this every step, so the model is one compiled
        call (:mod:`locoframe.sensor_kernels`, docs/timing.md §3). An engine that can apply it
        to its contact arrays directly does (capability ``foot_sensor_loads``).
        """
        read = self._engine_loads
        if read is not None:
            out = np.empty(self._loads_shape)
            if read(out):
                return out
        return self.contact_foot_loads()

    def engine_foot_loads(self) -> np.ndarray | None:
        """:meth:`foot_loads` through the engine's one call (capability ``foot_sensor_loads``,
        sensors in the link frames; ``Backend.foot_sensor_reader`` bound once), or None where
        the engine does not read them here."""
        read = self._engine_loads
        if read is not None:
            out = np.empty(self._loads_shape)
            if read(out):
                return out
        return None

    def contact_foot_loads(self) -> np.ndarray:
        """:meth:`foot_loads` from ``foot_contacts`` and ``link_frames`` (every engine)."""
        body, position, fn = self.backend.foot_contacts(self._foot_bodies)
        out = np.zeros((2, 4))
        if len(body):
            origin, rot = self._sole_frames()  # (2, 3), (2, 3, 3)
            kernels.foot_loads(body, self._foot_bodies[1], position, fn, origin, rot,
                               self._sensors_link, AT_SENSOR_TOL_M, out)
        return out

    def _sole_frames(self) -> tuple[np.ndarray, np.ndarray]:
        """Per foot (left, right): the origin (2, 3) and rotation (2, 3, 3) of the frame in
        which ``_sensors_link`` holds the sensors (the link frame unless ``sole_rpy``)."""
        pos, rot = self.backend.link_frames(self._foot_array)
        if self._sole_rot is None:
            return pos, rot
        # the sole frame: centre and axes from the link frame
        origin = pos + np.einsum("kij,kj->ki", rot, self._sole_arr)
        return origin, np.array([r @ s for r, s in zip(rot, self._sole_rot, strict=True)])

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
        world = self.backend.world
        up = np.array([0.0, 0.0, GRAVITY]) if world.flat else -world.gravity_vector()
        return {"orientation": quat, "gyro": rot.T @ ang, "accel": rot.T @ (acc + up)}
