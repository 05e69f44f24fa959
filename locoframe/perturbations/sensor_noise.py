"""Gaussian noise on what the controller reads (docs/perturbations.md): level = the standard
deviation relative to each signal's nominal range.

Each reading the controller takes in a step gets independent zero-mean Gaussian noise, drawn
from the run's seed, with sd = level × the signal's nominal range:

* joint angles: the joint's range (upper − lower limit), rad;
* joint velocities: twice the joint's target rate limit (−v_max to v_max), rad/s;
* foot loads: the robot's weight M g, N (readings may go below 0, as a noisy cell's do);
* IMU: orientation turned by a random rotation vector with sd level × π rad per axis; gyro
  level × 2π rad/s; specific force level × 2g m/s².

The physics is untouched: an open-loop controller never reads its sensors, so its runs are
the same bits with or without noise (tests/test_perturbations_sensors.py); the CPG with load
feedback reads the loads every step.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from locoframe.backend import GRAVITY, Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot

Signal = Literal["q", "qd", "foot_loads", "imu"]


class SensorNoiseParams(PerturbationParams):
    """Noise level and the signals it acts on."""

    sd: float = Field(0.0, ge=0, le=1, description="sd relative to each signal's nominal range")
    signals: tuple[Signal, ...] = Field(("q", "qd", "foot_loads", "imu"),
                                        description="the readings that get noise")


class SensorNoise(Perturbation):
    """Gaussian noise on the controller's readings; level: sd / nominal range (no unit)."""

    name = "sensor-noise"
    ahead = "none"  # apply does nothing to the engine
    level = "sd"
    unit = "fraction of range"
    Params = SensorNoiseParams
    params: SensorNoiseParams

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Keep the stream and the nominal ranges."""
        self._rng = rng
        self._robot = robot

    def sensors(self, sensors: Any) -> Any:
        """The readings with noise (unchanged at level 0)."""
        if self.params.sd == 0:
            return sensors
        return _Noisy(sensors, self._rng, self._robot, self.params)

    def apply(self, t: float, backend: Backend) -> None:
        """Nothing per step (noise is drawn when the controller reads)."""


def quat_mul_rotvec(q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Quaternion (4,) wxyz ``q`` turned by the rotation vector ``r`` (3,) rad, body axes."""
    a = float(np.linalg.norm(r))
    if a == 0:
        return q.copy()
    w2, v2 = math.cos(a / 2), np.asarray(r) / a * math.sin(a / 2)
    w1, v1 = q[0], q[1:]
    return np.array([w1 * w2 - v1 @ v2, *(w1 * v2 + w2 * v1 + np.cross(v1, v2))])


class _Noisy:
    """``RobotSensors`` with Gaussian noise on the chosen readings."""

    def __init__(self, inner: Any, rng: np.random.Generator, robot: Robot,
                 params: SensorNoiseParams):
        self._inner, self._rng, self._on = inner, rng, set(params.signals)
        sd = params.sd
        self._sd_q = sd * (robot.joint_upper - robot.joint_lower)
        self._sd_qd = sd * 2.0 * robot.velocity_limit
        self._sd_load = sd * robot.mass * GRAVITY
        self._sd_rot, self._sd_gyro, self._sd_acc = sd * math.pi, sd * 2 * math.pi, sd * 2 * GRAVITY

    def _noise(self, sd: Any, shape: tuple[int, ...]) -> np.ndarray:
        return self._rng.standard_normal(shape) * sd

    def q(self) -> np.ndarray:
        """Joint angles (n,) with noise."""
        v = self._inner.q()
        return v + self._noise(self._sd_q, v.shape) if "q" in self._on else v

    def qd(self) -> np.ndarray:
        """Joint velocities (n,) with noise."""
        v = self._inner.qd()
        return v + self._noise(self._sd_qd, v.shape) if "qd" in self._on else v

    def foot_loads(self) -> np.ndarray:
        """Load sensors (2, 4) with noise."""
        v = self._inner.foot_loads()
        return v + self._noise(self._sd_load, v.shape) if "foot_loads" in self._on else v

    def imu(self) -> dict[str, np.ndarray]:
        """Orientation, gyro and specific force with noise."""
        v = self._inner.imu()
        if "imu" not in self._on:
            return v
        return {"orientation": quat_mul_rotvec(v["orientation"],
                                               self._noise(self._sd_rot, (3,))),
                "gyro": v["gyro"] + self._noise(self._sd_gyro, (3,)),
                "accel": v["accel"] + self._noise(self._sd_acc, (3,))}
