"""A delay on what the controller reads (docs/perturbations.md): level = the delay in steps.

At step k the controller reads what its sensors measured at step k − d (d = ``steps``): every
reading it takes is stored with its step, and the one of step k − d is handed back (before d
steps have passed: the first reading). A controller that reads a signal every step, as the CPG
with load feedback reads the loads, sees exactly d steps old values; one that skips steps gets
the latest stored reading at or before k − d. An open-loop controller reads nothing, so its
runs are unchanged (tests/test_perturbations_sensors.py).
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np
from pydantic import Field

from locoframe.backend import Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot

SIGNALS = ("q", "qd", "foot_loads", "imu")


class SensorDelayParams(PerturbationParams):
    """The delay."""

    steps: int = Field(0, ge=0, le=1000, description="delay, physics steps")


class SensorDelay(Perturbation):
    """The controller's readings ``steps`` physics steps late; level: steps."""

    name = "sensor-delay"
    ahead = "none"  # apply does nothing to the engine
    level = "steps"
    unit = "steps"
    Params = SensorDelayParams
    params: SensorDelayParams

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Keep the backend (its step count dates the readings)."""
        self._backend = backend

    def sensors(self, sensors: Any) -> Any:
        """The delayed readings (unchanged at 0 steps)."""
        if self.params.steps == 0:
            return sensors
        return _Delayed(sensors, self._backend, self.params.steps)

    def apply(self, t: float, backend: Backend) -> None:
        """Nothing per step."""


class _Delayed:
    """``RobotSensors`` read ``delay`` steps late."""

    def __init__(self, inner: Any, backend: Backend, delay: int):
        self._inner, self._backend, self._delay = inner, backend, delay
        self._past: dict[str, deque[tuple[int, Any]]] = {s: deque() for s in SIGNALS}

    def _read(self, name: str) -> Any:
        k = round(self._backend.time / self._backend.dt)
        past = self._past[name]
        past.append((k, getattr(self._inner, name)()))
        while len(past) > 1 and past[1][0] <= k - self._delay:
            past.popleft()
        return past[0][1]

    def q(self) -> np.ndarray:
        """Joint angles (n,), delayed."""
        return self._read("q")

    def qd(self) -> np.ndarray:
        """Joint velocities (n,), delayed."""
        return self._read("qd")

    def foot_loads(self) -> np.ndarray:
        """Load sensors (2, 4), delayed."""
        return self._read("foot_loads")

    def imu(self) -> dict[str, np.ndarray]:
        """IMU readings, delayed."""
        return self._read("imu")
