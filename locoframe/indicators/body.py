"""Body indicators: torso posture, gyro, accelerometer, foot loads, controller state."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from locoframe.backend import GRAVITY, Snapshot
from locoframe.indicator import Indicator
from locoframe.indicators.points import foot_sensor_loads
from locoframe.robot import Robot


def _torso(snap: Snapshot, robot: Robot) -> int:
    return snap.body_names.index(robot.spec.torso_link)


class Posture(Indicator):
    """Torso roll and pitch (rad, z-y-x Euler angles of the torso link frame)."""

    name = "posture"
    components = ("roll", "pitch")
    observable = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """(roll, pitch)."""
        r = snap.link_rot[_torso(snap, robot)]
        return np.array([math.atan2(r[2, 1], r[2, 2]), math.asin(max(-1.0, min(1.0, -r[2, 0])))])


class Gyro(Indicator):
    """Torso angular velocity in the torso frame (rad/s), as a gyroscope measures it."""

    name = "gyro"
    components = ("x", "y", "z")
    observable = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """ω in torso axes (3,)."""
        i = _torso(snap, robot)
        return snap.link_rot[i].T @ snap.bodies.ang_vel[i]


class TorsoAcceleration(Indicator):
    """Accelerometer at the torso COM: specific force a − g⃗ in the torso frame (m/s²)."""

    name = "torso_acc"
    components = ("x", "y", "z")
    observable = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """(3,); standing still it reads (0, 0, +g) in an upright torso."""
        i = _torso(snap, robot)
        if snap.gravity is not None:  # an incline (docs/physics.md §5)
            return snap.link_rot[i].T @ (snap.bodies.lin_acc[i] - snap.gravity)
        return snap.link_rot[i].T @ (snap.bodies.lin_acc[i] + np.array([0.0, 0.0, GRAVITY]))


class FootLoads(Indicator):
    """The eight foot load sensors (N): left then right, each front-left, front-right,
    back-left, back-right (corrected eq. 5.6)."""

    name = "foot_loads"
    components = tuple(f"{s}_{p}" for s in ("l", "r") for p in ("fl", "fr", "bl", "br"))
    observable = True

    def reset(self, robot: Robot, body_names: tuple[str, ...]) -> None:
        """Foot body indices, left first."""
        self._feet = [(body_names.index(robot.foot(s).link), robot.foot(s))
                      for s in ("left", "right")]

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """(8,)."""
        return np.concatenate([foot_sensor_loads(snap, b, f) for b, f in self._feet])


class ControllerState(Indicator):
    """The controller's internal state (oscillator amplitudes, phases, offsets), as exposed by
    ``Controller.state()``; components are its keys, sorted."""

    name = "controller_state"
    components: tuple[str, ...] = ()
    observable = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """Values of the sorted keys."""
        self.components = tuple(sorted(controller_state))
        return np.array([float(controller_state[k]) for k in self.components])
