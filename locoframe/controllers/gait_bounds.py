"""The sine gait's search bounds for a robot: Table 2.1 (the HOAP-2's), scaled or given.

Table 2.1 bounds joint angles. Two robots that are geometrically similar walk alike at equal
angles (and at equal Froude number, f ∝ sqrt(g / l)), so the pitch bounds carry over as they
are. The lateral hip does not: it must sway the CoM over the stance foot, an angle of about
atan(w / l) for half the feet's spacing ``w`` and the leg length ``l``. So the hip-roll bound is
scaled by (w / l) / (w / l) of the HOAP-2 (docs/servo_and_gaits.md §9). A robot's spec can
instead give any bound itself (``[gait.bounds]``), or scale every amplitude (``[gait]
bounds_scale``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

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


def leg_geometry(robot: Robot) -> tuple[float, float]:
    """Half the lateral spacing of the sole centres and the hip-pitch joints' mean height above
    the soles, at the standing posture, m."""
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


def froude_frequency(robot: Robot, hoap2_hz: float) -> float:
    """The frequency at which ``robot`` walks at the Froude number of the HOAP-2 at
    ``hoap2_hz`` (f ∝ sqrt(g / l)), Hz."""
    return hoap2_hz * math.sqrt(HOAP2_LEG_M / leg_geometry(robot)[1])


def gait_bounds(robot: Robot) -> dict[str, tuple[float, float]]:
    """Search bounds of ``robot``'s sine gait (keys of ``BOUNDS``), rad.

    ``[gait.bounds]`` in the spec sets bounds by key; ``[gait] bounds_scale`` multiplies every
    amplitude's upper bound; otherwise the hip-roll amplitude is scaled by :func:`sway_scale`.
    """
    spec: Mapping[str, Any] = robot.spec.gait
    out = dict(BOUNDS)
    if "bounds_scale" in spec:
        scale = spec["bounds_scale"]
        if not isinstance(scale, int | float) or not 0 < scale <= 3:
            raise ConfigError(f"bounds_scale must be a number in (0, 3] (got {scale!r})",
                              file=str(robot.spec_path), field="gait.bounds_scale")
        out = {k: (lo, hi * scale) if k.endswith("amplitude") else (lo, hi)
               for k, (lo, hi) in out.items()}
    else:
        lo, hi = out["hip_roll.amplitude"]
        out["hip_roll.amplitude"] = (lo, hi * sway_scale(robot))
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
