"""How the ``check`` experiment scales to the robot: its push, sway, settle and windows
(docs/robots.md §4).

* **push**: a constant force along (1, 0.6, 0) on the torso COM that moves the static CoP
  :data:`PUSH_MARGIN_FRACTION` of the way from the standing ground CoM to the edge of the
  standing support polygon (the hull of both soles), from the linear inverted pendulum:
  ``F = α M g d / z`` (:func:`push_magnitude`);
* **times**: the sway's period, the settle before each scenario, the static scenario's decay
  wait and every measured window are the HOAP-2's times k = sqrt(h / h_HOAP-2)
  (:func:`time_scale`, pendulum time of the standing height);
* **sway**: the HOAP-2's 5° roll times the sway geometry of
  :func:`~locoframe.controllers.gait_bounds.sway_scale`; a robot without the roll roles sways
  by the knee bend alone (:func:`sway_notes`).
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.analysis.support_polygon import convex_hull, signed_distance
from locoframe.backend import GRAVITY
from locoframe.controllers.scripted import BEND_ROLES, ROLL_ROLES, sway_parts
from locoframe.errors import ConfigError
from locoframe.robot import Robot

#: The HOAP-2's standing height of the torso origin, m (the reference of :func:`time_scale`).
HOAP2_HEIGHT_M = 0.2955
#: The HOAP-2's mass from its fact sheet, kg.
HOAP2_MASS_KG = 7.15989
#: The push moves the static CoP this fraction of the way to the support polygon's edge. The
#: push is a step load: a lightly damped robot overshoots to up to twice its static shift, and
#: the sway adds its own, so a third keeps the peak CoP about two thirds of the way (measured on
#: MuJoCo: the HOAP-2 0.75, the ToddlerBot 0.71; at a half the ToddlerBot falls).
PUSH_MARGIN_FRACTION = 1.0 / 3.0
#: The push's horizontal direction, and as a unit vector.
PUSH_DIRECTION = (1.0, 0.6)
PUSH_UNIT = np.asarray(PUSH_DIRECTION) / math.hypot(*PUSH_DIRECTION)
SWAY_HZ = 0.5
SWAY_ROLL_DEG = 5.0


def time_scale(robot: Robot) -> float:
    """sqrt(h / h_HOAP-2) of the standing heights, rounded to 0.01 (1 for the HOAP-2): the
    check's sway period, settle times and windows are this many times the HOAP-2's."""
    return round(math.sqrt(robot.standing_base_height() / HOAP2_HEIGHT_M), 2)


def sway_params(robot: Robot) -> dict[str, float]:
    """The sway scenario's controller parameters for ``robot`` (module docstring); the roll is
    0 for a robot without the roll roles."""
    from locoframe.controllers.gait_bounds import sway_scale

    roll = "roll" in sway_parts(robot)
    return {"frequency_hz": SWAY_HZ / time_scale(robot),
            "roll_rad": math.radians(SWAY_ROLL_DEG) * sway_scale(robot) if roll else 0.0}


def sway_notes(robot: Robot) -> list[str]:
    """What the sway leaves out on ``robot`` because a role is missing (empty if nothing)."""
    parts = sway_parts(robot)
    notes = []
    for part, roles, what in (("roll", ROLL_ROLES, "the lateral roll"),
                              ("bend", BEND_ROLES, "the knee bend")):
        if part not in parts:
            missing = [r for r in roles if r not in robot.role_index]
            notes.append(f"no {', '.join(missing)} role: the sway scenario leaves out {what}")
    return notes


def standing_soles(robot: Robot) -> np.ndarray:
    """Corners (8, 3) of both sole rectangles at the standing posture, ground at z = 0, m."""
    q = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
    poses = robot.urdf.link_poses(q)
    lift = np.array([0.0, 0.0, robot.standing_base_height()])
    corners = []
    for side in ("left", "right"):
        foot = robot.foot(side)
        pos, rot = poses[foot.link]
        axes = rot @ foot.sole_rot
        center = pos + rot @ np.asarray(foot.sole_center) + lift
        half = np.asarray(foot.sole_size) / 2
        corners += [center + axes @ np.array([sx * half[0], sy * half[1], 0.0])
                    for sx in (-1, 1) for sy in (-1, 1)]
    return np.array(corners)


def ray_to_edge(hull: np.ndarray, start: np.ndarray, direction: np.ndarray) -> float:
    """Distance (m) from ``start`` (2,), inside the CCW convex ``hull`` (h, 2), along the unit
    ``direction`` (2,) to the hull's boundary; 0 if ``start`` is not inside."""
    best = math.inf
    for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
        edge = b - a
        det = direction[1] * edge[0] - direction[0] * edge[1]  # det [direction, -edge]
        if abs(det) < 1e-15:
            continue  # parallel to this edge
        rel = a - start
        t = (rel[1] * edge[0] - rel[0] * edge[1]) / det  # start + t u = a + s edge
        s = (direction[0] * rel[1] - direction[1] * rel[0]) / det
        if t >= 0 and -1e-12 <= s <= 1 + 1e-12:
            best = min(best, t)
    inside = signed_distance(start, hull) > 0
    return float(best) if inside and math.isfinite(best) else 0.0


def push_geometry(robot: Robot) -> dict[str, float]:
    """The quantities of the push rule, standing: ``margin_m`` (d, ground CoM to the support
    polygon's edge along the push), ``height_m`` (z, the torso COM's height, where the push
    acts) and ``mass_kg`` (M)."""
    q = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
    gcom = robot.urdf.com(q)[:2]
    hull = convex_hull(standing_soles(robot)[:, :2])
    margin = ray_to_edge(hull, gcom, PUSH_UNIT) if len(hull) >= 3 else 0.0
    if margin <= 0:
        raise ConfigError("the standing ground CoM is not inside the soles' support polygon: "
                          "the check has no push to scale", file=str(robot.spec_path),
                          field="feet")
    pos, rot = robot.urdf.link_poses(q)[robot.spec.torso_link]
    inertial = robot.urdf.inertials.get(robot.spec.torso_link)
    offset = rot @ inertial.com if inertial is not None else np.zeros(3)
    height = float((pos + offset)[2]) + robot.standing_base_height()
    return {"margin_m": margin, "height_m": height, "mass_kg": robot.mass}


def push_magnitude(mass_kg: float, margin_m: float, height_m: float,
                   fraction: float = PUSH_MARGIN_FRACTION) -> float:
    """|F| (N) that moves the static CoP ``fraction`` of ``margin_m`` for a push at
    ``height_m``: the linear inverted pendulum at rest, M g (p − x) = F z, so
    F = fraction · M g d / z (docs/robots.md §4)."""
    return fraction * mass_kg * GRAVITY * margin_m / height_m


def push_force(robot: Robot) -> tuple[float, float, float]:
    """The push scenario's force (3,), N: :func:`push_magnitude` along (1, 0.6, 0)."""
    g = push_geometry(robot)
    f = push_magnitude(g["mass_kg"], g["margin_m"], g["height_m"])
    return (float(f * PUSH_UNIT[0]), float(f * PUSH_UNIT[1]), 0.0)
