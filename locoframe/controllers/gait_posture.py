"""The sine gait's hip-pitch offset for a robot: its mean posture leans as the HOAP-2's does.

The HOAP-2's gaits crouch (knee about 25°, ankle pitch about −17°) and pitch the torso 20°
forward at the waist; in that posture, with the soles flat, its centre of mass lies
:data:`HOAP2_LEAN` of the sole length ahead of the soles' centre. A robot with other
proportions, or without a waist pitch joint, leans differently in the same posture: too far
back, and every candidate falls backwards; too far forward, and forwards. :func:`lean_offset`
is the hip-pitch offset (the one fixed angle the search does not vary) that puts its centre of
mass at the same fraction ahead, so the HOAP-2's is 0 (docs/servo_and_gaits.md §10).
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.controllers.sine_gait import DEG, HIP_PITCH_OFFSET_MAX
from locoframe.robot import Robot

#: The crouch of the HOAP-2's bundled gaits (their knee and ankle pitch offsets, rounded).
CROUCH = {"knee": 25 * DEG, "ankle_pitch": -17 * DEG}
#: How far ahead of the soles' centre the HOAP-2's centre of mass lies in that crouch with its
#: torso pitched 20°, over its sole length (8.1 %); tests/test_gait_bounds.py recomputes it.
HOAP2_LEAN = 0.0805


def lean(robot: Robot, hip_pitch: float, torso_pitch: float) -> float:
    """How far ahead of the soles' centre the centre of mass lies, over the sole length, in the
    standing posture with :data:`CROUCH`, ``hip_pitch`` and (if the robot has the role)
    ``torso_pitch``, the soles turned flat."""
    roles = dict(zip(robot.roles, robot.standing_roles, strict=True))
    for side in "lr":
        roles |= {f"{side}_hip_pitch": hip_pitch, **{f"{side}_{j}": v for j, v in CROUCH.items()}}
    if "torso_pitch" in roles:
        roles["torso_pitch"] = torso_pitch
    q = {robot.spec.joints[r].joint: robot.spec.joints[r].sign * v for r, v in roles.items()
         if r in robot.spec.joints}
    poses = robot.urdf.link_poses(q)
    centres, normals = [], []
    for foot in robot.spec.feet:
        pos, rot = poses[foot.link]
        centres.append(pos + rot @ np.asarray(foot.sole_center))
        normals.append(rot @ foot.sole_rot[:, 2])
    d = robot.urdf.com(q) - np.mean(centres, axis=0)
    n = np.mean(normals, axis=0)
    tilt = math.atan2(n[0], n[2])  # the soles' pitch: turn the robot back by it
    ahead = math.cos(tilt) * d[0] - math.sin(tilt) * d[2]
    return ahead / float(np.mean([f.sole_size[0] for f in robot.spec.feet]))


def lean_offset(robot: Robot, torso_pitch: float) -> float:
    """The hip-pitch offset at which ``lean`` is the HOAP-2's, rad, rounded to 0.01 and within
    ±``HIP_PITCH_OFFSET_MAX`` (bisection to 2.6e-4 rad: a forward lean grows as the hip pitch
    falls)."""
    lo, hi = -HIP_PITCH_OFFSET_MAX, HIP_PITCH_OFFSET_MAX
    for _ in range(12):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if lean(robot, mid, torso_pitch) > HOAP2_LEAN else (lo, mid)
    return round((lo + hi) / 2, 2)
