"""Walking on an incline (docs/perturbations.md): level = the angle, degrees.

The incline is gravity tilted in the ground frame (:meth:`locoframe.world.World.incline`): for a
uniform incline this is exact, the whole scene rotated rigidly, and it keeps the floor, the
standing placement (the robot stands on the incline in its standing pose, its soles flat on it)
and the fall check (height above the floor, tilt from its normal) at z = 0 on every engine.
Distances walked are along the incline. ``up`` rises ahead (+x), ``down`` falls ahead, ``side``
rises to the robot's left.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from locoframe.backend import Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot
from locoframe.world import Direction, World


class SlopeParams(PerturbationParams):
    """Angle and direction of the incline."""

    angle_deg: float = Field(0.0, ge=0, le=45, description="incline angle, degrees")
    direction: Direction = Field("up", description="up (ahead), down (ahead) or side (left)")


class Slope(Perturbation):
    """An incline of ``angle_deg`` degrees for the whole run; level: degrees."""

    name = "slope"
    ahead = "none"  # apply does nothing to the engine
    level = "angle_deg"
    unit = "deg"
    Params = SlopeParams
    params: SlopeParams

    def world(self, world: World, rng: np.random.Generator, robot: Robot) -> World:
        """The world on the incline (unchanged at 0°)."""
        if self.params.angle_deg == 0:
            return world
        return world.incline(self.params.angle_deg, self.params.direction)

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Nothing: the incline is in the world."""

    def apply(self, t: float, backend: Backend) -> None:
        """Nothing per step."""
