"""The sine controller (eq. 2.2): open-loop targets from a :class:`SineGait`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import Field

from locoframe.controller import Controller, ControllerParams, Observation
from locoframe.controllers.gait_bounds import gait_bounds
from locoframe.controllers.gait_posture import lean_offset
from locoframe.controllers.sine_gait import (
    HIP_PITCH_OFFSET_MAX,
    HIP_ROLL_PHASE,
    TORSO_PITCH_MAX,
    SineGait,
)
from locoframe.errors import ConfigError
from locoframe.robot import Robot

REQUIRED_ROLES = tuple(f"{s}_{j}" for s in "lr" for j in
                       ("hip_roll", "hip_pitch", "knee", "ankle_pitch"))
#: Driven when the robot has them: the torso pitch (pitched forward by the gait's
#: torso_pitch_rad; a robot without one keeps its torso as it stands) and the ankle rolls (each
#: turned against its hip roll to keep the sole flat; a robot without them, as the Unitree H1,
#: walks with that term dropped: its soles tilt by the hip roll, docs/robots.md §4).
OPTIONAL_ROLES = ("torso_pitch", "l_ankle_roll", "r_ankle_roll")
#: Keys of a robot spec's ``[gait]`` table that set the fixed values of a searched gait.
GAIT_DEFAULT_KEYS = ("torso_pitch_rad", "hip_pitch_offset_rad")


def robot_gait_defaults(robot: Robot) -> dict[str, Any]:
    """The fixed gait values a robot's spec sets (``[gait]``) and its gait bounds
    (:func:`~locoframe.controllers.gait_bounds.gait_bounds`), for ``SineGait.from_vector``.
    A spec that sets no ``hip_pitch_offset_rad`` gets the one at which the robot leans as the
    HOAP-2 does (:func:`~locoframe.controllers.gait_posture.lean_offset`; 0 for the HOAP-2)."""
    limits = {"torso_pitch_rad": TORSO_PITCH_MAX, "hip_pitch_offset_rad": HIP_PITCH_OFFSET_MAX}
    fixed: dict[str, Any] = {}
    for key, value in robot.spec.gait.items():
        if key not in GAIT_DEFAULT_KEYS:
            continue
        if isinstance(value, bool) or not (isinstance(value, int | float)
                                           and abs(value) <= limits[key]):
            raise ConfigError(f"expected a number within ±{limits[key]:.6g} rad (got {value!r})",
                              file=str(robot.spec_path), field=f"gait.{key}")
        fixed[key] = float(value)
    if "hip_pitch_offset_rad" not in fixed:
        torso = fixed.get("torso_pitch_rad", SineGait.model_fields["torso_pitch_rad"].default)
        fixed["hip_pitch_offset_rad"] = lean_offset(robot, torso)
    return {**fixed, "bounds": gait_bounds(robot)}


def require_sine_roles(robot: Robot) -> None:
    """Raise :class:`ConfigError` naming the roles of :data:`REQUIRED_ROLES` the robot lacks
    (the sine gait drives each of them; the ankle rolls are optional, :data:`OPTIONAL_ROLES`)."""
    missing = [r for r in REQUIRED_ROLES if r not in robot.role_index]
    if missing:
        raise ConfigError(f"robot {robot.name!r} lacks the roles the sine gait drives: "
                          f"{', '.join(missing)} (it needs hip roll, hip pitch, knee and ankle "
                          "pitch on both legs; ankle roll and torso pitch when present)",
                          file=str(robot.spec_path), field="joints")


def dropped_roles(robot: Robot) -> list[str]:
    """The optional roles of :data:`OPTIONAL_ROLES` the robot lacks (their terms dropped)."""
    return [r for r in OPTIONAL_ROLES if r not in robot.role_index]


def role_arrays(robot: Robot, gait: SineGait, q0: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Amplitude, phase, offset (n,) over the robot's roles: the gait's sines (those of the
    optional roles the robot has), the torso pitch, and the start posture ``q0`` for every role
    the gait does not drive."""
    require_sine_roles(robot)
    n = len(robot.roles)
    amp, phase = np.zeros(n), np.zeros(n)
    offset = np.array(q0, dtype=float)
    for role, (a, phi, c) in gait.role_sines().items():
        if role not in robot.role_index:  # an optional role the robot lacks: term dropped
            continue
        i = robot.role_index[role]
        amp[i], phase[i], offset[i] = a, phi, c
    if "torso_pitch" in robot.role_index:
        offset[robot.role_index["torso_pitch"]] = gait.torso_pitch_rad
    return amp, phase, offset


class SineParams(ControllerParams):
    """Parameters of the sine controller."""

    gait: SineGait = Field(description="the gait (usually read from a gait file)")


class SineController(Controller):
    """alpha_i = A_i sin(omega t + phi_i) + c_i after a linear start-up ramp."""

    name = "sine"
    Params = SineParams
    open_loop = True
    phase_ahead = True
    block_targets = True  # open_loop_block
    params: SineParams

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Arrays of amplitude, phase, offset (n,) over the robot's roles."""
        gait = self.params.gait
        self._amp, self._phase, self._offset = role_arrays(robot, gait, q0)
        self._q0 = np.array(q0, dtype=float)
        self._omega = gait.omega
        self._startup = gait.startup_s
        self._start = self._amp * np.sin(self._phase) + self._offset
        self._t = 0.0

    def targets(self, t: float) -> np.ndarray:
        """Targets (n,) at time t (s since start), role convention."""
        if t < self._startup:
            return self._q0 + (t / self._startup) * (self._start - self._q0)
        return self._amp * np.sin(self._omega * (t - self._startup) + self._phase) + self._offset

    def step(self, t: float, obs: Observation) -> np.ndarray:
        """Open loop: the observation is not used."""
        self._t = t
        return self.targets(t)

    def open_loop_block(self, ts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Targets (m, n) and phases (m,) at the times ``ts`` (m,), as :meth:`step` and
        :meth:`phase` give them one by one, element for element the same operations (so the
        same bits; tests/test_open_loop_block.py); the controller's own time is not moved."""
        ts = np.asarray(ts, dtype=float)
        out = np.empty((ts.size, self._amp.size))
        ramp = ts < self._startup
        if ramp.any():
            frac = ts[ramp] / self._startup
            out[ramp] = self._q0 + frac[:, None] * (self._start - self._q0)
        x = self._omega * (ts[~ramp] - self._startup)
        out[~ramp] = self._amp * np.sin(x[:, None] + self._phase) + self._offset
        theta = self._omega * (ts - self._startup) + HIP_ROLL_PHASE + math.pi / 2
        return out, (theta / (2 * math.pi) + 0.25) % 1.0

    def phase(self) -> float:
        """s = 0.25 when the hip roll is at its minimum (body over the left foot)."""
        theta = self._omega * (self._t - self._startup) + HIP_ROLL_PHASE + math.pi / 2
        return (theta / (2 * math.pi) + 0.25) % 1.0

    def describe(self) -> dict:
        """Name and the full gait."""
        return {"controller": self.name, "gait": self.params.gait.model_dump()}
