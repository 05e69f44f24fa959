"""The standing posture ``robot init`` drafts (docs/robots.md §2).

In this order:

1. the posture the model's files name (:mod:`locoframe.model.poses`: an MJCF keyframe, an
   SRDF group state);
2. else a slight crouch (:func:`crouch`): each knee bent so that the hip drops
   :data:`CROUCH_FRACTION` of the leg length (hip pitch axis to ankle pitch axis) straight
   down towards the ankle, the hip and ankle pitch turning so that the torso stays upright and
   the sole flat. Closed form, in the sagittal plane, from the joint positions at the zero
   pose: with thigh u (hip to knee), shank v (knee to ankle) and target d = (u + v) + f·L·ẑ,
   the knee angle κ solves |u + R(κ)v| = |d|; the hip turns u + R(κ)v onto d; the ankle
   takes −(hip + knee). The knee bends forward (positive knee role) unless its range allows
   only the other way;
3. in either case, if the ground COM is not over the soles, both ankle pitches turn it over
   their middle (:func:`center_com`).
"""

from __future__ import annotations

import math

import numpy as np

from locoframe.model.tree import RobotModel
from locoframe.robot_roles import Roles

CROUCH_FRACTION = 0.02  # the hip drops this fraction of the leg length


def joint_point(model: RobotModel, poses: dict, j) -> np.ndarray:
    """A point (3,) on the joint's axis, in the world."""
    p, r = poses[j.parent]
    origin = p + r @ j.xyz
    anchor = model.anchors.get(j.name)
    return origin if anchor is None else origin + r @ j.rot @ anchor


def _turn(theta: float, p: np.ndarray) -> np.ndarray:
    """(x, z) turned by ``theta`` about the world y axis."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([c * p[0] + s * p[1], -s * p[0] + c * p[1]])


def _angle(p: np.ndarray) -> float:
    return math.atan2(p[1], p[0])


def _role_range(j, sign: int) -> tuple[float, float]:
    lo, hi = sorted((sign * j.lower, sign * j.upper))
    return lo, hi


def _leg_crouch(model: RobotModel, poses: dict, hip, knee, ankle, fraction: float
                ) -> tuple[float, float, float] | None:
    """(hip, knee, ankle) pitch role angles of one leg's crouch, or None if none fits."""
    (jh, _), (jk, sk), (ja, _) = hip, knee, ankle
    ph, pk, pa = (joint_point(model, poses, j)[[0, 2]] for j in (jh, jk, ja))
    u, v = pk - ph, pa - pk
    length = float(np.linalg.norm(u + v))
    d = u + v + np.array([0.0, fraction * length])
    a, b = float(u @ v), float(u[0] * v[1] - u[1] * v[0])
    c = (d @ d - u @ u - v @ v) / 2
    rho = math.hypot(a, b)
    if rho == 0 or abs(c) > rho:
        return None
    phi, delta = math.atan2(b, a), math.acos(c / rho)
    lo, hi = _role_range(jk, sk)
    bends = [math.remainder(phi + delta, 2 * math.pi), math.remainder(phi - delta, 2 * math.pi)]
    bends = sorted((k for k in bends if lo <= k <= hi), key=lambda k: (k < 0, abs(k)))
    for kappa in bends:
        w = u + _turn(kappa, v)
        theta_h = _angle(w) - _angle(d)
        theta_h = math.remainder(theta_h, 2 * math.pi)
        angles = (theta_h, kappa, -(theta_h + kappa))
        if all(_role_range(j, s)[0] <= x <= _role_range(j, s)[1]
               for (j, s), x in zip((hip, knee, ankle), angles, strict=True)):
            return angles
    return None


def crouch(model: RobotModel, q: dict[str, float], roles: Roles, notes: list[str],
           fraction: float = CROUCH_FRACTION) -> dict[str, float] | None:
    """``q`` with both legs crouched (module docstring), or None (noted) if a leg lacks a
    hip, knee or ankle pitch role or no crouch fits its joint ranges."""
    poses = model.link_poses(q)
    out = dict(q)
    knees = []
    for side in "lr":
        names = [f"{side}_{r}" for r in ("hip_pitch", "knee", "ankle_pitch")]
        if not all(n in roles for n in names):
            notes.append(f"the {side} leg has no hip pitch, knee and ankle pitch roles: it "
                         "stands straight")
            return None
        legs = [roles[n] for n in names]
        angles = _leg_crouch(model, poses, *legs, fraction)
        if angles is None:
            notes.append(f"no crouch of the {side} leg fits its joint ranges: it stands "
                         "straight")
            return None
        for (j, sign), x in zip(legs, angles, strict=True):
            out[j.name] = q[j.name] + sign * x
        knees.append(angles[1])
    notes.append(f"standing posture: the crouch rule (knees bent {knees[0]:.3f} / "
                 f"{knees[1]:.3f} rad so that the hips drop {100 * fraction:g} % of the leg "
                 "length, torso upright, soles flat)")
    return out


def center_com(model: RobotModel, q: dict[str, float], roles: Roles,
               rects: list[tuple[np.ndarray, np.ndarray]], notes: list[str]
               ) -> dict[str, float]:
    """``q``, with both ankle pitches turned so that the ground COM lies over the middle of
    the soles' rectangles (``rects``: world (lo, hi) corners) if it does not lie within them."""
    com = model.com(q)
    lo = np.minimum(*(r[0] for r in rects))
    hi = np.maximum(*(r[1] for r in rects))
    if lo[0] <= com[0] <= hi[0] and lo[1] <= com[1] <= hi[1]:
        return q
    mid = (lo + hi) / 2
    turn = math.atan2(com[0] - mid[0], com[2] - model.lowest_z(q))
    out = dict(q)
    for side in "lr":
        role = f"{side}_ankle_pitch"
        if role in roles:
            j, sign = roles[role]
            out[j.name] = float(np.clip(q[j.name] + sign * turn, j.lower, j.upper))
    notes.append(f"the COM is {1000 * (com[0] - mid[0]):.1f} mm off the middle of the feet: "
                 f"the ankles pitch by {turn:.3f} rad")
    return out
