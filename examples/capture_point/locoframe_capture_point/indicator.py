"""The capture point ξ = G_xy + Ġ_xy / ω₀, ω₀ = √(g / G_z) (linear inverted pendulum)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from locoframe.backend import GRAVITY, Snapshot
from locoframe.indicator import Indicator
from locoframe.robot import Robot


class CapturePoint(Indicator):
    """Where the robot would have to step to come to rest (ground point, m)."""

    name = "capture_point"
    components = ("x", "y")
    observable = False  # needs the CoM velocity
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """ξ (2,)."""
        m = snap.bodies.mass
        g = (m[:, None] * snap.bodies.com).sum(0) / m.sum()
        v = (m[:, None] * snap.bodies.lin_vel).sum(0) / m.sum()
        return g[:2] + v[:2] / math.sqrt(GRAVITY / g[2]) if g[2] > 0 else np.full(2, np.nan)
