"""Small obstacles (docs/perturbations.md): level = the obstacles' height, m.

Static boxes on the floor in a band ahead of the robot's standing feet, where it walks after
the start-up: one box per ``spacing_m`` from ``start_m`` to ``start_m + length_m`` (x, from the
standing root), each ``size_m`` square, its centre jittered by up to a quarter spacing along x
and drawn uniformly across the band's ``width_m`` in y, from the run's seed. Every engine builds
them as boxes (MuJoCo geoms of the world body, PyBullet fixed links of the ground body, DART
shapes of the ground skeleton); a box stands in for a height-field cell. Height 0: no boxes.
"""

from __future__ import annotations

import numpy as np
from pydantic import Field

from locoframe.backend import Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot
from locoframe.world import Box, World


class TerrainParams(PerturbationParams):
    """Height, size and layout of the obstacles."""

    height_m: float = Field(0.0, ge=0, le=0.2, description="obstacle height, m")
    size_m: float = Field(0.03, gt=0, description="obstacle footprint edge, m")
    spacing_m: float = Field(0.06, gt=0, description="distance between obstacles along x, m")
    start_m: float = Field(0.1, description="first obstacle's x, m (the robot stands at 0)")
    length_m: float = Field(1.0, gt=0, description="length of the obstacle band along x, m")
    width_m: float = Field(0.3, gt=0, description="width of the obstacle band across y, m")


class Terrain(Perturbation):
    """Random static boxes ahead of the robot; level: their height, m."""

    name = "terrain"
    ahead = "none"  # apply does nothing to the engine
    level = "height_m"
    unit = "m"
    Params = TerrainParams
    params: TerrainParams

    def world(self, world: World, rng: np.random.Generator, robot: Robot) -> World:
        """The world with the boxes added (drawn from ``rng``)."""
        p = self.params
        if p.height_m == 0:
            return world
        n = max(1, int(p.length_m / p.spacing_m))
        x = p.start_m + p.spacing_m * np.arange(n) + rng.uniform(-0.25, 0.25, n) * p.spacing_m
        y = rng.uniform(-0.5, 0.5, n) * p.width_m
        boxes = tuple(Box(center=(float(a), float(b), p.height_m / 2),
                          size=(p.size_m, p.size_m, p.height_m)) for a, b in zip(x, y, strict=True))
        return world.model_copy(update={"boxes": world.boxes + boxes})

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Nothing: the boxes are in the world."""

    def apply(self, t: float, backend: Backend) -> None:
        """Nothing per step."""
