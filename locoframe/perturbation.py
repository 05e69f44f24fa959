"""The Perturbation interface: something that changes the world, what the controller reads, or
acts on the robot each step."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from locoframe.backend import Backend
from locoframe.robot import Robot
from locoframe.world import World


class PerturbationParams(BaseModel):
    """Perturbation parameters; each perturbation subclasses this."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Perturbation(ABC):
    """Per run: ``world`` (the ground, before the robot is placed), ``reset`` (after it has
    settled), ``sensors`` (what the controller will read); ``apply`` before every step;
    ``log`` after. The level a sweep varies is the Params field named by ``level``, in the
    unit ``unit``."""

    name: ClassVar[str]
    Params: ClassVar[type[PerturbationParams]] = PerturbationParams
    #: the Params field ``locoframe stability --perturbation NAME --levels`` sweeps, and its unit
    level: ClassVar[str | None] = None
    unit: ClassVar[str] = ""
    #: other names a stored sweep may use for it
    aliases: ClassVar[tuple[str, ...]] = ()
    #: -1 where a lower level is the harsher one (friction μ): success levels then read the
    #: grid from high to low levels
    harsher: ClassVar[int] = 1
    #: What ``apply`` does to the engine, declared for :func:`locoframe.run.plan_run`
    #: (docs/architecture.md §4; a class attribute, or a property where it depends on the
    #: params; a subclass that changes ``apply`` declares again):
    #:
    #: - ``"engine"``: anything (reads the state, forces at points): the run steps in Python;
    #: - ``"none"``: nothing (it changes the world or the sensors only);
    #: - ``"forces"``: only ``apply_force(body, force)`` at body COMs (``body_index`` to find
    #:   them), decided from t and its own state: its forces can be drawn ahead of the physics
    #:   (the engine's rollout). It must survive ``copy.deepcopy`` (so must ``"none"``
    #:   and ``"blocks"``);
    #: - ``"blocks"``: as ``"forces"``, and ``apply_block(ts, forces)`` adds what ``apply``
    #:   would push at each of the ascending times ``ts`` (m,) into ``forces`` (m, nb, 3), the
    #:   same draws, log and sums.
    ahead: ClassVar[str] = "engine"

    def __init__(self, params: PerturbationParams | dict[str, Any] | None = None):
        if isinstance(params, PerturbationParams):
            self.params = params
        else:
            self.params = self.Params.model_validate(params or {})

    def world(self, world: World, rng: np.random.Generator, robot: Robot) -> World:
        """The ground for this run, given the one before (the backend's base world, or what
        the perturbations before this one made of it); called before the robot is placed,
        with the stream ``reset`` gets afterwards. Default: unchanged."""
        return world

    def sensors(self, sensors: Any) -> Any:
        """What the controller reads (``q``, ``qd``, ``foot_loads``, ``imu`` methods, as
        :class:`locoframe.sensors.RobotSensors`): ``sensors`` or a wrapper of it, after
        ``reset``. Default: unchanged."""
        return sensors

    @abstractmethod
    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Prepare a run."""

    @abstractmethod
    def apply(self, t: float, backend: Backend) -> None:
        """Act on the backend before the step at controller time ``t``."""

    def log(self) -> list[dict[str, Any]]:
        """What it did (times, forces), JSON-serialisable."""
        return []


def level_label(summary: dict[str, Any]) -> str:
    """The level axis of a sweep's summary, for tables and plots: ``force (N)`` for pushes,
    else ``NAME (UNIT)``."""
    name = summary.get("perturbation", "push")
    return "force (N)" if name == "push" else f"{name} ({summary.get('level_unit', '')})"
