"""The Controller interface and the observation it sees (what a real robot measures).

A controller speaks in roles: ``step`` returns joint targets (n,) in the robot's role order and
role convention (see :mod:`locoframe.robot`). It must not read privileged simulator state.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from locoframe.robot import Robot

if TYPE_CHECKING:
    from locoframe.servo import TargetFilter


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
        """(2, 4) foot load sensors, N (read every step by a feedback controller: the cache
        look-up inlined)."""
        loads = self._cache.get("foot_loads")
        if loads is None:
            loads = self._cache["foot_loads"] = self._sensors.foot_loads()
        return loads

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
    #: Declarations, read once by :func:`locoframe.run.plan_run` before a run steps
    #: (docs/architecture.md §4):
    #:
    #: - ``open_loop``: ``step`` never reads the Observation (its targets follow from t and
    #:   its own state), so a run's targets can be computed ahead of its physics;
    #: - ``phase_ahead``: ``phase()`` is finite at every step and follows from t and the
    #:   controller's own state (an observer planning from the phase can then plan ahead);
    #: - ``block_targets``: ``open_loop_block(ts) -> (targets (m, n), phases (m,))`` gives
    #:   exactly what ``step`` and ``phase`` give one by one at the times ``ts`` (the same
    #:   bits), without moving the controller's time.
    #:
    #: A subclass inherits ``open_loop`` (one that reads the observation anyway is an error
    #: when run ahead) but not the other two (``__init_subclass__`` sets them False unless the
    #: subclass states them): a subclass that changes ``step``, ``targets`` or ``phase`` would
    #: otherwise be run from its parent's phase or block.
    open_loop: ClassVar[bool] = False
    phase_ahead: ClassVar[bool] = False
    block_targets: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        for name in ("phase_ahead", "block_targets"):
            if name not in cls.__dict__:
                setattr(cls, name, False)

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

    def step_filtered(self, t: float, obs: Observation, targets: TargetFilter) -> np.ndarray:
        """:meth:`step`'s targets through the run's target filter: the joint targets (n,),
        ``targets``' own array (the step plan's call). A controller may run the filter
        inside its own compiled step (the CPG's; docs/timing.md §3), with the same bits."""
        return targets(self.step(t, obs))

    @classmethod
    def step_batch(cls, controllers: Sequence[Controller], t: float,
                   observations: Sequence[Observation]) -> Sequence[np.ndarray]:
        """The targets (n,) of several worlds' controllers of this class at time ``t``, one
        row each, in order (a batch of worlds stepped together, :mod:`locoframe.run.batch`).
        Default: each controller's ``step``; a class that shares work across the worlds
        overrides it, giving exactly the rows ``step`` would."""
        return [c.step(t, o) for c, o in zip(controllers, observations, strict=True)]

    def state(self) -> dict[str, float]:
        """Internal state (oscillator amplitudes, phases, offsets) for indicators."""
        return {}

    def phase(self) -> float:
        """Gait phase s in [0, 1) (0.25 mid left stance, 0.75 mid right stance), NaN if none."""
        return math.nan

    def describe(self) -> dict[str, Any]:
        """Name and parameters, recorded with every result."""
        return {"controller": self.name, "params": self.params.model_dump()}
