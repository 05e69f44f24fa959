"""Random pushes on the torso (thesis §5.3): constant force in a random direction for
U(0.25, 0.75) s, then a pause of U(0, 2) s, repeated, from ``start_s`` on.

The direction (``direction``): ``horizontal`` (the default) is the angle a ~ U(−π, π) in the
world's ground plane, (cos a, sin a, 0); ``perpendicular`` is the thesis' wording,
"perpendicular to the torso in the up direction, with a uniformly random angle": cos a x_t +
sin a y_t, with x_t, y_t the torso link's x and y axes (world frame) when the push starts, i.e.
a direction perpendicular to the torso's up axis z_t. Both draw the same random numbers, so one
seed gives the same push times and angles in either mode, and with an upright torso (the robot
convention: x forward, z up at the zero pose) the same force. The direction is held for the
push's length.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import Field

from locoframe.backend import Backend
from locoframe.perturbation import Perturbation, PerturbationParams
from locoframe.robot import Robot


class PushParams(PerturbationParams):
    """Force level and timing of the pushes."""

    force_n: float = Field(1.0, ge=0, description="push magnitude, N")
    start_s: float = Field(5.0, ge=0, description="no push before this controller time, s")
    duration_s: tuple[float, float] = Field((0.25, 0.75), description="U(lo, hi) push length")
    pause_s: tuple[float, float] = Field((0.0, 2.0), description="U(lo, hi) pause length")
    direction: Literal["horizontal", "perpendicular"] = Field(
        "horizontal", description="in the ground plane, or perpendicular to the torso's up axis")


class RandomPush(Perturbation):
    """Pushes at the torso COM; level: the push magnitude, N."""

    name = "push"
    aliases = ("random-push",)
    level = "force_n"
    unit = "N"
    Params = PushParams
    params: PushParams

    @property
    def ahead(self) -> str:  # type: ignore[override]
        """Horizontal pushes are drawn ahead in blocks; perpendicular ones read the torso's
        orientation from the engine."""
        return "blocks" if self.params.direction == "horizontal" else "engine"

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Draw the first pause; pushes act on the torso link."""
        self._rng = rng
        self._body = backend.body_index(robot.spec.torso_link)
        self._events: list[dict[str, Any]] = []
        self._force = np.zeros(3)
        self._until = self.params.start_s + rng.uniform(*self.params.pause_s)
        self._pushing = False

    def _next(self, t: float, backend: Backend) -> None:
        p = self.params
        if self._pushing:
            self._pushing = False
            self._until = t + self._rng.uniform(*p.pause_s)
            return
        angle = self._rng.uniform(-math.pi, math.pi)
        if p.direction == "perpendicular":
            rot = backend.link_pose(self._body)[1]
            self._force = p.force_n * (math.cos(angle) * rot[:, 0] + math.sin(angle) * rot[:, 1])
        else:
            self._force = p.force_n * np.array([math.cos(angle), math.sin(angle), 0.0])
        length = self._rng.uniform(*p.duration_s)
        self._events.append({"t_s": t, "duration_s": length, "force_n": self._force.tolist()})
        self._pushing = True
        self._until = t + length

    def apply(self, t: float, backend: Backend) -> None:
        """Push while a push lasts."""
        if t < self.params.start_s:
            return
        while t >= self._until:
            self._next(self._until, backend)
        if self._pushing and self.params.force_n > 0:
            backend.apply_force(self._body, self._force)

    def apply_block(self, ts: np.ndarray, forces: np.ndarray) -> bool:
        """:meth:`apply` at each of the ascending times ``ts`` (m,) at once, adding the COM
        forces into ``forces`` (m, nb, 3): the same draws, log and sums (horizontal pushes:
        ``ahead`` is ``"blocks"``); True."""
        p = self.params
        i, m = int(np.searchsorted(ts, p.start_s, "left")), len(ts)  # first t >= start_s
        while i < m:
            j = max(i, int(np.searchsorted(ts, self._until, "left")))  # first t >= until
            if self._pushing and p.force_n > 0:
                forces[i:j, self._body] += self._force
            if j >= m:
                break
            self._next(self._until, None)  # type: ignore[arg-type] - horizontal: unused
            i = j
        return True

    def log(self) -> list[dict[str, Any]]:
        """Every push: start time, length, force vector."""
        return list(self._events)


class ConstantPushParams(PerturbationParams):
    """A constant force on the torso COM."""

    force_n: tuple[float, float, float] = Field(description="force (3,), world frame, N")


class ConstantPush(Perturbation):
    """The same force on the torso COM at every step (the ``check`` experiment's push)."""

    name = "constant-push"
    ahead = "forces"
    Params = ConstantPushParams
    params: ConstantPushParams

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        """Pushes act on the torso link."""
        self._body = backend.body_index(robot.spec.torso_link)
        self._force = np.array(self.params.force_n, dtype=float)

    def apply(self, t: float, backend: Backend) -> None:
        """Push."""
        backend.apply_force(self._body, self._force)

    def log(self) -> list[dict[str, Any]]:
        """One entry: the force, from the start."""
        return [{"t_s": 0.0, "duration_s": math.inf, "force_n": list(self.params.force_n)}]
