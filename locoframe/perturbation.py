"""The Perturbation interface: something that changes the world or acts on the robot each step."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

from locoframe.backend import Backend
from locoframe.robot import Robot


class PerturbationParams(BaseModel):
    """Perturbation parameters; each perturbation subclasses this."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Perturbation(ABC):
    """``reset`` once per run (may change the world), ``apply`` before every step, ``log`` after."""

    name: ClassVar[str]
    Params: ClassVar[type[PerturbationParams]] = PerturbationParams

    def __init__(self, params: PerturbationParams | dict[str, Any] | None = None):
        if isinstance(params, PerturbationParams):
            self.params = params
        else:
            self.params = self.Params.model_validate(params or {})

    @abstractmethod
    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Prepare a run."""

    @abstractmethod
    def apply(self, t: float, backend: Backend) -> None:
        """Act on the backend before the step at controller time ``t``."""

    def log(self) -> list[dict[str, Any]]:
        """What it did (times, forces), JSON-serialisable."""
        return []
