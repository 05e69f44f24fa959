"""Scripted controllers for the ``stand`` and ``check`` experiments: hold the posture, sway.

They are open loop (they never read the observation) and are not registered as plugins: they
are test motions, not gaits.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from locoframe.controller import Controller, ControllerParams, Observation
from locoframe.robot import Robot


class HoldPosture(Controller):
    """Targets = the posture the run started from, every step."""

    name = "hold"
    open_loop = True

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Hold the robot's standing posture (role convention)."""
        self._q = robot.standing_roles.copy()

    def step(self, t: float, obs: Observation) -> np.ndarray:
        """The standing posture (n,)."""
        return self._q


#: The sway's two parts and the roles each moves (per side, with its direction): the roll keeps
#: the feet flat by turning each ankle roll against its hip roll, the bend by hip -1, knee +2,
#: ankle -1 in pitch. A part is left out when the robot lacks one of its roles.
SWAY_PARTS: dict[str, dict[str, float]] = {
    "roll": {"hip_roll": 1.0, "ankle_roll": -1.0},
    "bend": {"hip_pitch": -1.0, "knee": 2.0, "ankle_pitch": -1.0},
}
ROLL_ROLES = tuple(f"{s}_{j}" for s in "lr" for j in SWAY_PARTS["roll"])
BEND_ROLES = tuple(f"{s}_{j}" for s in "lr" for j in SWAY_PARTS["bend"])


def sway_parts(robot: Robot) -> tuple[str, ...]:
    """The parts of :data:`SWAY_PARTS` whose roles ``robot`` has, both sides."""
    return tuple(part for part, roles in SWAY_PARTS.items()
                 if all(f"{s}_{j}" in robot.role_index for s in "lr" for j in roles))


class SwayParams(ControllerParams):
    """The scripted sway of the ``check`` experiment."""

    frequency_hz: float = Field(0.5, gt=0)
    roll_rad: float = Field(math.radians(5.0), description="hip/ankle roll amplitude")
    bend_rad: float = Field(math.radians(10.0), description="peak hip pitch of the knee bend")


class Sway(Controller):
    """A lateral sway (hip and ankle roll, sine) with a knee bend (1 - cos), from standing.

    roll(t) = R sin(2 pi f t); bend(t) = B (1 - cos(2 pi f t)) / 2; per side: hip roll +roll,
    ankle roll -roll, hip pitch -bend, knee +2 bend, ankle pitch -bend (the feet stay flat).
    Each part moves only on a robot with all its roles (:func:`sway_parts`).
    """

    name = "sway"
    Params = SwayParams
    params: SwayParams
    open_loop = True

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Direction vectors of the roll and the bend over the robot's roles (zero for a part
        the robot lacks a role of)."""
        self._stand = robot.standing_roles.copy()
        directions = {part: np.zeros(len(robot.roles)) for part in SWAY_PARTS}
        for part in sway_parts(robot):
            for joint, direction in SWAY_PARTS[part].items():
                for side in "lr":
                    directions[part][robot.role_index[f"{side}_{joint}"]] = direction
        self._roll, self._bend = directions["roll"], directions["bend"]

    def step(self, t: float, obs: Observation) -> np.ndarray:
        """Targets (n,) at time t."""
        p = self.params
        w = 2 * math.pi * p.frequency_hz * t
        return (self._stand + (p.roll_rad * math.sin(w)) * self._roll
                + (p.bend_rad * (1 - math.cos(w)) / 2) * self._bend)
