"""Stability margins: signed distance (positive inside) of CoP, ZMP, FRI and CMP to the support
polygon, the convex hull of the contact points that carry load (docs/physics.md §3.1).

The support polygon takes every contact with a positive normal force, and the CoP here is the
load-weighted mean of those points (eq. 5.2), so its margin is never negative (docs/physics.md
I8). It differs from the contact-wrench CoP of the ``cop`` indicator only by h·F_t/F_z for
contact points a few µm below the ground (soft contacts).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from locoframe.analysis.support_polygon import signed_distances, support_polygon
from locoframe.backend import Snapshot
from locoframe.indicator import Indicator
from locoframe.indicators.memo import memo
from locoframe.indicators.points import FRI
from locoframe.physics import cmp_point, cop_points, zmp
from locoframe.robot import Robot


class SupportMargins(Indicator):
    """s(p) for p = CoP, ZMP, FRI (single support, else NaN), CMP; metres, positive inside."""

    name = "support_margin"
    components = ("cop", "zmp", "fri", "cmp")

    def reset(self, robot: Robot, body_names: tuple[str, ...]) -> None:
        """Prepare the FRI indicator it reuses."""
        self._fri = FRI()
        self._fri.reset(robot, body_names)

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """(4,) signed distances; NaN in flight."""
        c = snap.contacts
        hull = support_polygon(c.position, c.force[:, 2], 0.0)
        if len(hull) == 0:
            return np.full(4, np.nan)
        points = np.array([cop_points(snap), memo(snap, "zmp", lambda: zmp(snap)),
                           self._fri.measure(snap, robot, controller_state),
                           memo(snap, "cmp", lambda: cmp_point(snap))])
        finite = np.isfinite(points).all(axis=1)
        out = np.full(4, np.nan)
        out[finite] = signed_distances(points[finite], hull)
        return out
