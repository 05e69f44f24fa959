"""The World: the ground a backend builds around the robot (docs/physics.md §5).

Coordinates are those of the ground: x and y span the floor plane, z is its normal, and the
floor's top is z = 0. A uniform incline is expressed by tilting gravity in this frame
(:meth:`World.incline`), which is the same physics as tilting the floor (a rigid rotation of the
whole scene) and leaves the floor, the standing placement and the fall check at z = 0 on every
engine. Obstacles are static boxes resting on the floor (every engine builds them; a box
stands in for a height field cell). The floor's Coulomb friction (``friction``) overrides the
engine's contact setting when set; each box may carry its own.

``World()`` is flat ground at z = 0 with gravity (0, 0, −9.81) and the engine's friction: a
backend given it builds exactly what it built without a world (same bits).

A backend declares what of a world it can change once loaded (``world_changes``:
:data:`GRAVITY_CHANGE`, :data:`FRICTION_CHANGE`, :data:`BOXES_CHANGE`); a perturbation asks
for a new world through ``Backend.set_world`` before the run or during it.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

GRAVITY = 9.81  # m/s^2, magnitude; on flat ground the gravity vector is (0, 0, -GRAVITY)

#: The parts of a world a backend may declare it can change after loading.
GRAVITY_CHANGE, FRICTION_CHANGE, BOXES_CHANGE = "gravity", "friction", "boxes"
#: Which way an incline rises for a robot facing +x (``World.incline``).
Direction = Literal["up", "down", "side"]


class Box(BaseModel):
    """A static box on the ground: centre (3,) and full edge lengths (3,), m, axis-aligned."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    center: tuple[float, float, float]
    size: tuple[float, float, float] = Field(description="edge lengths along x, y, z, m")
    friction: float | None = Field(None, ge=0, description="Coulomb μ; None: the floor's")

    @model_validator(mode="after")
    def _edges_positive(self) -> Box:
        if min(self.size) <= 0:
            raise ValueError(f"box size {self.size}: every edge must be > 0 m")
        return self


class World(BaseModel):
    """The ground: floor plane z = 0, gravity, the floor's friction, static boxes."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    gravity: tuple[float, float, float] = Field(
        (0.0, 0.0, -GRAVITY), description="gravity in the ground frame, m/s^2")
    friction: float | None = Field(
        None, ge=0, description="floor Coulomb μ; None: the engine's contact setting")
    boxes: tuple[Box, ...] = Field((), description="static obstacles on the floor")

    @model_validator(mode="after")
    def _gravity_into_the_floor(self) -> World:
        if not self.gravity[2] < 0:
            raise ValueError(f"gravity {self.gravity}: its z component must be < 0 (into "
                             "the floor)")
        return self

    @property
    def flat(self) -> bool:
        """Gravity along −z at the standard magnitude (the snapshots carry no gravity)."""
        return self.gravity == (0.0, 0.0, -GRAVITY)

    def gravity_vector(self) -> np.ndarray:
        """Gravity (3,), m/s^2, ground frame."""
        return np.array(self.gravity, dtype=float)

    def slope_rad(self) -> float:
        """Angle between the floor's normal and the vertical (−gravity), rad."""
        g = self.gravity_vector()
        return math.acos(min(1.0, -g[2] / float(np.linalg.norm(g))))

    def incline(self, angle_deg: float, direction: Direction = "up") -> World:
        """This world on an incline of ``angle_deg`` that rises ahead (``up``, along +x), falls
        ahead (``down``) or rises to the robot's left (``side``, along +y)."""
        a = math.radians(angle_deg)
        s, c = GRAVITY * math.sin(a), GRAVITY * math.cos(a)
        g = {"up": (-s, 0.0, -c), "down": (s, 0.0, -c), "side": (0.0, -s, -c)}[direction]
        return self.model_copy(update={"gravity": g})

    def changes(self, other: World) -> set[str]:
        """What differs between this world and ``other`` (the capability names)."""
        out = set()
        if self.gravity != other.gravity:
            out.add(GRAVITY_CHANGE)
        if self.friction != other.friction:
            out.add(FRICTION_CHANGE)
        if self.boxes != other.boxes:
            out.add(BOXES_CHANGE)
        return out

    def ground_height(self, x: float, y: float) -> float:
        """Height of the ground's top at (x, y), m: the floor or the highest box there."""
        top = 0.0
        for b in self.boxes:
            if (abs(x - b.center[0]) <= b.size[0] / 2 and abs(y - b.center[1]) <= b.size[1] / 2):
                top = max(top, b.center[2] + b.size[2] / 2)
        return top

    def describe(self) -> dict[str, object]:
        """What a result records of the ground."""
        return {"gravity": list(self.gravity), "slope_deg": math.degrees(self.slope_rad()),
                "friction": self.friction, "boxes": len(self.boxes)}
