"""The Controller interface and the observation it sees (what a real robot measures).

A controller speaks in roles: ``step`` returns joint targets (n,) in the robot's role order and
role convention (see :mod:`locoframe.robot`). It must not read privileged simulator state.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from locoframe.robot import Robot


class Observation:
    """What the robot's own sensors measure at time ``time``; read lazily, only when used.

    Attributes (each computed on first access within a step):
      - ``q`` (n,), ``qd`` (n,): joint angles and velocities, role order and convention, rad;
      - ``foot_loads`` (2, 4): load sensors, N; rows left, right; columns front-left,
        front-right, back-left, back-right;
      - ``imu``: torso orientation (4,) wxyz, gyro (3,) and specific force (3,) in the torso frame.
    """

    def __init__(self, sensors: Any, time: float = 0.0):
        self._sensors = sensors
        self.time = time
        self._cache: dict[str, Any] = {}

    def advance(self, time: float) -> None:
        """Start a new step (drops the cached readings)."""
        self.time = time
        self._cache.clear()

    def _get(self, key: str) -> Any:
        if key not in self._cache:
            self._cache[key] = getattr(self._sensors, key)()
        return self._cache[key]

    @property
    def q(self) -> np.ndarray:
        """(n,) joint angles, rad."""
        return self._get("q")

    @property
    def qd(self) -> np.ndarray:
        """(n,) joint velocities, rad/s."""
        return self._get("qd")

    @property
    def foot_loads(self) -> np.ndarray:
        """(2, 4) foot load sensors, N."""
        return self._get("foot_loads")

    @property
    def imu(self) -> dict[str, np.ndarray]:
        """Torso IMU: ``orientation`` (4,), ``gyro`` (3,), ``accel`` (3,)."""
        return self._get("imu")


class ControllerParams(BaseModel):
    """Controller parameters; each controller subclasses this (validated, extra keys rejected,
    every number finite)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Controller(ABC):
    """Joint targets from observations. ``reset`` once per run, then ``step`` every dt."""

    name: ClassVar[str]
    Params: ClassVar[type[ControllerParams]] = ControllerParams
    #: True iff ``step`` never reads the Observation (its targets follow from t and its own
    #: state): such runs can be computed ahead (``locoframe.experiments.open_loop``).
    open_loop: ClassVar[bool] = False

    def __init__(self, params: ControllerParams | dict[str, Any] | None = None):
        if isinstance(params, ControllerParams):
            self.params = params
        else:
            self.params = self.Params.model_validate(params or {})

    @abstractmethod
    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        """Prepare a run: ``q0`` (n,) is the posture at the start, role convention."""

    @abstractmethod
    def step(self, t: float, obs: Observation) -> np.ndarray:
        """Targets (n,) for time ``t`` (s since the controller started), role order."""

    def state(self) -> dict[str, float]:
        """Internal state (oscillator amplitudes, phases, offsets) for indicators."""
        return {}

    def phase(self) -> float:
        """Gait phase s in [0, 1) (0.25 mid left stance, 0.75 mid right stance), NaN if none."""
        return math.nan

    def describe(self) -> dict[str, Any]:
        """Name and parameters, recorded with every result."""
        return {"controller": self.name, "params": self.params.model_dump()}


#: The methods an ``open_loop_block`` stands for (it gives ``step``'s targets and ``phase``'s
#: phases for many times at once; ``step`` may compute them through ``targets``).
BLOCK_STANDS_FOR = ("step", "phase", "targets", "reset")


def draws_blocks(controller: Controller) -> bool:
    """Whether ``controller.open_loop_block`` can stand in for its ``step`` and ``phase``: the
    controller is open loop, has the method, and no subclass below the class that defines it
    overrides what the block reproduces (:data:`BLOCK_STANDS_FOR`; e.g. a sine controller
    whose ``phase`` is NaN, so that the phase comes from the contacts, must be stepped)."""
    if not controller.open_loop:
        return False
    mro = type(controller).__mro__
    owner = next((i for i, c in enumerate(mro) if "open_loop_block" in vars(c)), None)
    if owner is None:
        return False
    return not any(name in vars(c) for c in mro[:owner] for name in BLOCK_STANDS_FOR)
