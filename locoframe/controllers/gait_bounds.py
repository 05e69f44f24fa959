"""The sine gait's search bounds for a robot: Table 2.1 (the HOAP-2's), derived or given.

Table 2.1 bounds joint angles; each bound is derived from the robot so that the HOAP-2's own
numbers give Table 2.1 exactly (docs/servo_and_gaits.md §9):

* geometry: two robots that are geometrically similar walk alike at equal angles (and at equal
  Froude number, f ∝ sqrt(g / l)), so the pitch bounds carry over; the lateral hip must sway
  the CoM over the stance foot, an angle of about atan(w / l) for half the feet's spacing
  ``w`` and the leg length ``l``, so the hip-roll bound is scaled by (w / l) / (w / l) of the
  HOAP-2;
* mass and torque: a joint that swings by A moves the body's weight over a lever of about
  l A, so the angle a servo can carry scales with its torque-to-weight ratio tau / (M g l):
  each amplitude bound is scaled by that ratio over the HOAP-2's (at most 1);
* joint ranges: an amplitude is at most half its joint's range, an offset within it.

A robot's spec can instead give any bound itself (``[gait.bounds]``), or scale every amplitude
(``[gait] bounds_scale``, which replaces the geometry and torque scales).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.controllers.sine_gait import BOUNDS
from locoframe.errors import ConfigError
from locoframe.robot import Robot

#: The HOAP-2's half feet spacing over its leg length at the standing posture (sole centres,
#: hip-pitch joint height above the soles), from ``robots/hoap2``; tests/test_gait_bounds.py
#: recomputes it from the bundled model.
HOAP2_SWAY_RATIO = 0.1622  # 0.039 m / 0.2405 m
#: The HOAP-2's leg length so measured, m.
HOAP2_LEG_M = 0.2405
#: Limits of the derived hip-roll scale (a robot far outside them should give its bounds).
SCALE_RANGE = (0.5, 2.0)
#: The HOAP-2's torque-to-weight ratio tau / (M g l): 9 N m / (7.16 kg g 0.2405 m);
#: tests/test_gait_bounds.py recomputes it from the bundled model.
HOAP2_TORQUE_RATIO = 0.5328
#: Limits of the derived torque scale: never wider than Table 2.1, and never narrower than a
#: quarter of it (torque limits that low are more often a model's placeholder than the servo's).
TORQUE_SCALE_RANGE = (0.25, 1.0)
#: The joints (roles without the side) each joint's sine drives: the ankle roll follows the hip
#: roll. The first one's torque limit scales the amplitude; all of their ranges bound it.
DRIVES = {"hip_roll": ("hip_roll", "ankle_roll"), "hip_pitch": ("hip_pitch",),
          "knee": ("knee",), "ankle_pitch": ("ankle_pitch",)}


def leg_geometry(robot: Robot) -> tuple[float, float]:
    """Half the lateral spacing of the sole centres and the hip-pitch joints' mean height above
    the soles, at the standing posture, m."""
    missing = [f"{s}_hip_pitch" for s in "lr" if f"{s}_hip_pitch" not in robot.spec.joints]
    if missing:
        raise ConfigError(f"no {' or '.join(missing)} role: the leg length is measured at the "
                          "hip pitch joints", file=str(robot.spec_path), field="joints")
    q = dict(zip(robot.joint_names, robot.standing_joints, strict=True))
    poses = robot.urdf.link_poses(q)
    soles, hips = [], []
    for side in ("left", "right"):
        foot = robot.foot(side)
        pos, rot = poses[foot.link]
        soles.append(pos + rot @ np.asarray(foot.sole_center))
        joint = robot.urdf.joint(robot.spec.joints[f"{side[0]}_hip_pitch"].joint)
        hips.append(poses[joint.child][0])
    half_width = abs(soles[0][1] - soles[1][1]) / 2
    leg = float(np.mean([h[2] - s[2] for h, s in zip(hips, soles, strict=True)]))
    return float(half_width), leg


def sway_scale(robot: Robot) -> float:
    """The hip-roll scale (w / l) / (w / l)_HOAP-2, rounded to 0.01, within ``SCALE_RANGE``."""
    half_width, leg = leg_geometry(robot)
    if leg <= 0:
        raise ConfigError(f"the hip pitch joints are not above the soles (leg {leg:.4g} m)",
                          file=str(robot.spec_path), field="joints")
    scale = round(half_width / leg / HOAP2_SWAY_RATIO, 2)
    return min(max(scale, SCALE_RANGE[0]), SCALE_RANGE[1])


def torque_scale(robot: Robot, joint: str) -> float:
    """A joint's amplitude scale from its torque-to-weight ratio: min over the legs of
    tau / (M g l), over ``HOAP2_TORQUE_RATIO``, rounded to 0.01, within ``TORQUE_SCALE_RANGE``
    (1 when the robot lacks the joint: the gait cannot drive it anyway)."""
    taus = [robot.spec.joints[r].torque_limit for r in (f"l_{joint}", f"r_{joint}")
            if r in robot.spec.joints]
    if not taus:
        return 1.0
    ratio = min(taus) / (robot.mass * GRAVITY * leg_geometry(robot)[1])
    scale = round(ratio / HOAP2_TORQUE_RATIO, 2)
    return min(max(scale, TORQUE_SCALE_RANGE[0]), TORQUE_SCALE_RANGE[1])


def joint_range(robot: Robot, joint: str) -> tuple[float, float, float]:
    """(half width, low, high) of the range the sine of ``joint`` may use, role convention,
    rad: over both legs and every joint it drives (``DRIVES``), the smallest half width and the
    intersection of the ranges."""
    half, lo, hi = math.inf, -math.inf, math.inf
    for part in DRIVES[joint]:
        for role in (f"l_{part}", f"r_{part}"):
            if role not in robot.role_index:
                continue
            i = robot.role_index[role]
            a, b = sorted((robot.sign[i] * robot.joint_lower[i],
                           robot.sign[i] * robot.joint_upper[i]))
            half, lo, hi = min(half, (b - a) / 2), max(lo, a), min(hi, b)
    return half, lo, hi


def derived_bounds(robot: Robot) -> dict[str, tuple[float, float]]:
    """Table 2.1 made the robot's (module doc): each amplitude's upper bound times the sway
    scale (hip roll) and its joint's torque scale, then at most half its joint's range; each
    offset's range intersected with its joint's; phases as they are."""
    out: dict[str, tuple[float, float]] = {}
    for key, (lo, hi) in BOUNDS.items():
        joint, attr = key.split(".")
        half, low, high = joint_range(robot, joint)
        if attr == "amplitude":
            scale = torque_scale(robot, joint) * (sway_scale(robot) if joint == "hip_roll"
                                                  else 1.0)
            lo, hi = lo, min(hi * scale, half)
        elif attr == "offset":
            lo, hi = max(lo, low), min(hi, high)
            if not lo < hi:
                raise ConfigError(f"the {joint} range [{math.degrees(low):.1f}, "
                                  f"{math.degrees(high):.1f}] deg (role convention) leaves "
                                  f"no room for Table 2.1's {key} "
                                  f"[{math.degrees(BOUNDS[key][0]):g}, "
                                  f"{math.degrees(BOUNDS[key][1]):g}] deg: check the role's "
                                  "sign, or give [gait.bounds]", file=str(robot.spec_path),
                                  field=f"joints.l_{joint}")
        out[key] = (float(lo), float(hi))
    return out


def froude_frequency(robot: Robot, hoap2_hz: float) -> float:
    """The frequency at which ``robot`` walks at the Froude number of the HOAP-2 at
    ``hoap2_hz`` (f ∝ sqrt(g / l)), Hz."""
    return hoap2_hz * math.sqrt(HOAP2_LEG_M / leg_geometry(robot)[1])


def gait_bounds(robot: Robot) -> dict[str, tuple[float, float]]:
    """Search bounds of ``robot``'s sine gait (keys of ``BOUNDS``), rad.

    ``[gait.bounds]`` in the spec sets bounds by key; ``[gait] bounds_scale`` multiplies every
    amplitude's upper bound of Table 2.1; otherwise :func:`derived_bounds`.
    """
    spec: Mapping[str, Any] = robot.spec.gait
    if "bounds_scale" in spec:
        scale = spec["bounds_scale"]
        if not isinstance(scale, int | float) or not 0 < scale <= 3:
            raise ConfigError(f"bounds_scale must be a number in (0, 3] (got {scale!r})",
                              file=str(robot.spec_path), field="gait.bounds_scale")
        out = {k: (lo, hi * scale) if k.endswith("amplitude") else (lo, hi)
               for k, (lo, hi) in BOUNDS.items()}
    else:
        out = derived_bounds(robot)
    for key, pair in dict(spec.get("bounds", {})).items():
        out[key] = _given_bound(robot, key, pair)
    return out


def _given_bound(robot: Robot, key: str, pair: Any) -> tuple[float, float]:
    """One ``[gait.bounds]`` entry, checked: a known key, low < high, amplitudes ≥ 0."""
    field = f"gait.bounds.{key}"
    if key not in BOUNDS:
        raise ConfigError(f"unknown gait parameter; allowed: {', '.join(BOUNDS)}",
                          file=str(robot.spec_path), field=field)
    ok = (isinstance(pair, list | tuple) and len(pair) == 2
          and all(isinstance(v, int | float) and math.isfinite(v) for v in pair))
    if not ok or not pair[0] < pair[1] or (key.endswith("amplitude") and pair[0] < 0):
        raise ConfigError(f"expected [low, high] with low < high (amplitudes ≥ 0), rad "
                          f"(got {pair!r})", file=str(robot.spec_path), field=field)
    return float(pair[0]), float(pair[1])


def narrowed_bounds(bounds: dict[str, tuple[float, float]], given: dict[str, Any]
                    ) -> dict[str, tuple[float, float]]:
    """``bounds`` with some ranges narrowed (``given``: key -> [low, high], rad; each within
    the robot's range, low < high), e.g. a floor under the hip-roll amplitude that keeps a
    search among gaits that sway onto one foot (docs/servo_and_gaits.md §16)."""
    out = dict(bounds)
    for key, value in given.items():
        if key not in bounds:
            raise ConfigError(f"unknown gait bound {key!r}; allowed: {', '.join(bounds)}",
                              field="bounds")
        if (not isinstance(value, list | tuple) or len(value) != 2
                or not all(isinstance(v, int | float) and not isinstance(v, bool)
                           for v in value)):
            raise ConfigError(f"{key}: expected [low, high] in rad (got {value!r})",
                              field=f"bounds.{key}")
        lo, hi = (float(v) for v in value)
        base_lo, base_hi = bounds[key]
        if not (base_lo - 1e-12 <= lo < hi <= base_hi + 1e-12):
            raise ConfigError(f"{key}: [{lo:.6g}, {hi:.6g}] rad is not a range within the "
                              f"robot's [{base_lo:.6g}, {base_hi:.6g}] (low < high)",
                              field=f"bounds.{key}")
        out[key] = (lo, hi)
    return out
