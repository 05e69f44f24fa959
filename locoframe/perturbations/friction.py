"""A slippery floor (docs/perturbations.md): level = the floor's Coulomb friction coefficient μ.

The floor's μ is set for the whole run, the engine's contact friction for the floor replaced
(MuJoCo: the floor geom's sliding friction with contact priority; PyBullet: the ground's factor
of Bullet's product rule; DART: the ground shape's coefficient, DART taking the smaller of a
pair's; :mod:`locoframe.world`). μ = 1 equals the engines' default friction setting.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from locoframe.backend import Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot
from locoframe.world import World


class FrictionParams(PerturbationParams):
    """The floor's friction coefficient."""

    mu: float = Field(1.0, ge=0, le=2, description="Coulomb friction coefficient of the floor")


class Friction(Perturbation):
    """The floor's Coulomb friction coefficient μ for the whole run; level: μ (no unit)."""

    name = "friction"
    ahead = "none"  # apply does nothing to the engine
    level = "mu"
    unit = "mu"
    harsher = -1  # the lower μ, the harder to walk
    Params = FrictionParams
    params: FrictionParams

    def world(self, world: World, rng: np.random.Generator, robot: Robot) -> World:
        """The world with the floor's μ."""
        return world.model_copy(update={"friction": self.params.mu})

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Nothing: the friction is in the world."""

    def apply(self, t: float, backend: Backend) -> None:
        """Nothing per step."""
