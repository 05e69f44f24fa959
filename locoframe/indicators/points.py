"""Point indicators (thesis §5.2): CoM, ground CoM, CoP (contacts and sensors), ZMP, FRI, CMP.

Positions are world-frame here; analysis re-expresses their (x, y) in the gait frame.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from locoframe.analysis.load_sensors import sensor_loads
from locoframe.backend import Snapshot
from locoframe.indicator import Indicator
from locoframe.indicators.memo import memo
from locoframe.physics import cmp_point, com, cop, fri, ground_com, zmp
from locoframe.robot import Robot

#: A contact carries load when its normal force exceeds this fraction of the weight
#: (docs/physics.md §3.1).
LOAD_FRACTION = 1e-3


class CoM(Indicator):
    """Whole-body centre of mass."""

    name = "com"
    components = ("x", "y", "z")
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """G (3,)."""
        return memo(snap, "com", lambda: com(snap))


class GroundCoM(Indicator):
    """Ground projection of the CoM (eq. 5.1): along gravity onto the floor plane."""

    name = "gcom"
    components = ("x", "y")
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """G_xy (2,) on flat ground; G − (G_z / g_z) g on an incline."""
        if snap.gravity is not None:
            return ground_com(snap)
        return memo(snap, "com", lambda: com(snap))[:2]


class CoPContacts(Indicator):
    """CoP from the simulated contact forces (eq. 5.2, contact-wrench form)."""

    name = "cop"
    components = ("x", "y")
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """CoP (2,); NaN in flight."""
        return memo(snap, "cop", lambda: cop(snap))


class ZMP(Indicator):
    """ZMP from the multibody dynamics, push terms included (docs/physics.md I2)."""

    name = "zmp"
    components = ("x", "y")
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """ZMP (2,)."""
        return memo(snap, "zmp", lambda: zmp(snap))


class CMP(Indicator):
    """Centroidal moment pivot (eq. 5.5)."""

    name = "cmp"
    components = ("x", "y")
    position = True

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """CMP (2,); NaN in flight."""
        if snap.contacts.force[:, 2].sum() <= 0:
            return np.full(2, np.nan)
        return memo(snap, "cmp", lambda: cmp_point(snap))


def loaded_feet(snap: Snapshot, feet: list[int]) -> list[int]:
    """Indices into ``feet`` (body indices) whose contacts carry load."""
    c = snap.contacts
    f_min = LOAD_FRACTION * snap.bodies.mass.sum() * 9.81
    return [k for k, body in enumerate(feet) if c.force[c.body == body, 2].sum() > f_min]


class FRI(Indicator):
    """Foot rotation indicator (eq. 5.4 corrected); single support only, NaN otherwise."""

    name = "fri"
    components = ("x", "y")
    position = True

    def reset(self, robot: Robot, body_names: tuple[str, ...]) -> None:
        """Foot body indices."""
        self._feet = [body_names.index(f.link) for f in robot.spec.feet]

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """FRI (2,) of the single stance foot."""
        def compute() -> np.ndarray:
            stance = loaded_feet(snap, self._feet)
            if len(stance) != 1:
                return np.full(2, np.nan)
            return fri(snap, self._feet[stance[0]])

        return memo(snap, "fri", compute)


def sensor_world(snap: Snapshot, body: int, foot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sole frame of a foot: centre (3,), rotation (3, 3) and sensor positions (4, 3), world
    (once per snapshot and foot)."""
    def compute() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        link_rot = snap.link_rot[body]
        center = snap.link_pos[body] + link_rot @ np.asarray(foot.sole_center)
        rot = link_rot if not any(foot.sole_rpy) else link_rot @ foot.sole_rot
        local = np.zeros((len(foot.sensors), 3))
        local[:, :2] = foot.sensors
        return center, rot, center + local @ rot.T

    return memo(snap, f"sole{body}", compute)


def foot_sensor_loads(snap: Snapshot, body: int, foot) -> np.ndarray:
    """The four load sensors (4,) of one foot, N, by the corrected eq. 5.6."""
    return memo(snap, f"loads{body}", lambda: _foot_sensor_loads(snap, body, foot))


def _foot_sensor_loads(snap: Snapshot, body: int, foot) -> np.ndarray:
    c = snap.contacts
    sel = c.body == body
    if not sel.any():
        return np.zeros(4)
    center, rot, _ = sensor_world(snap, body, foot)
    xy = ((c.position[sel] - center) @ rot)[:, :2]
    fn = np.maximum(np.einsum("ij,ij->i", c.force[sel], c.normal[sel]), 0.0)
    return sensor_loads(xy, fn, np.asarray(foot.sensors, float))


class CoPSensors(Indicator):
    """CoP from the eight foot load sensors (what the real robot can compute)."""

    name = "cop_sensors"
    components = ("x", "y")
    observable = True
    position = True

    def reset(self, robot: Robot, body_names: tuple[str, ...]) -> None:
        """Foot body indices."""
        self._feet = [(body_names.index(f.link), f) for f in robot.spec.feet]

    def measure(self, snap: Snapshot, robot: Robot, controller_state: dict[str, Any]):
        """Sensor-load-weighted mean of the sensor positions (2,); NaN without load."""
        points, loads = [], []
        for body, foot in self._feet:
            loads.append(foot_sensor_loads(snap, body, foot))
            points.append(sensor_world(snap, body, foot)[2][:, :2])
        w = np.concatenate(loads)
        if w.sum() <= 0:
            return np.full(2, np.nan)
        return (np.concatenate(points) * w[:, None]).sum(0) / w.sum()
