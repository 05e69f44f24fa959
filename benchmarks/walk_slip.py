"""Slip of the stance foot per step and the friction a walk uses (docs/servo_and_gaits.md §14).

    python benchmarks/walk_slip.py [--backends mujoco,pybullet,dart] [--gait G] [--servo S]

Each engine walks its own gait ``<engine>-1.0hz`` (``--gait`` for one gait on every engine)
for 10 s on the sine controller. Per stance (a foot carrying more than 80 % of the weight,
single support, at least 0.1 s, from 2 s on): the horizontal distance its link origin moved
while it carried the load (the slip), and the step length (the forward distance between
successive stance foot positions). Over the loaded samples: the ratio |tangential| / normal
of the foot's total contact force, its median and 99th percentile (the friction the walk
uses; μ = 1 is set).
One JSON line per engine.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.controllers.sine import SineController
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import FallCheck, place_standing
from locoframe.servo import TargetFilter
from locoframe.session import load_backend, resolve_gait

LOAD_FRACTION, FROM_S, DURATION_S = 0.8, 2.0, 10.0
MIN_STANCE_STEPS = 100  # a stance shorter than 0.1 s is a flicker of the load, not a step


def slip(backend_name: str, gait_name: str | None, servo: str) -> dict:
    """One walk: slips, step lengths and friction ratios."""
    robot = load_robot(get_registry().robot_path("hoap2"))
    gait_name = gait_name or f"{backend_name}-1.0hz"
    gait = resolve_gait(robot, gait_name)[1]
    b = load_backend(backend_name, robot, {"servo": servo})
    place_standing(b, robot)
    ctl = SineController({"gait": gait})
    ctl.reset(robot, np.random.default_rng(0), dt=b.dt, q0=robot.standing_roles)
    filt = TargetFilter(robot, b.dt, robot.standing_joints)
    feet = tuple(b.body_index(robot.foot(s).link) for s in ("left", "right"))
    weight = robot.mass * GRAVITY
    fall = FallCheck(robot)
    stance: dict[int, list] = {}  # foot -> positions while loaded (current stance)
    slips, touch, ratios, fell = [], [], [], None
    for k in range(round(DURATION_S / b.dt)):
        t = k * b.dt
        b.set_targets(filt(ctl.targets(t)))
        b.step()
        if fall(*b.base_pose()):
            fell = round(t, 3)
            break
        if t < FROM_S:
            continue
        c = b.contacts()
        for foot in feet:
            on = c.body == foot
            f = c.force[on].sum(0)
            n = c.normal[on]
            fn = float(f @ n[0]) if len(n) else 0.0
            if fn > LOAD_FRACTION * weight:
                tangential = f - fn * n[0]
                ratios.append(float(np.linalg.norm(tangential)) / fn)
                stance.setdefault(foot, []).append(b.link_pose(foot)[0][:2].copy())
            elif foot in stance:  # the stance ended
                path = np.array(stance.pop(foot))
                if len(path) >= MIN_STANCE_STEPS:
                    slips.append(float(np.linalg.norm(path[-1] - path[0])))
                    touch.append((foot, path[0]))
    b.close()
    steps = [float(touch[i + 1][1][0] - touch[i][1][0]) for i in range(len(touch) - 1)
             if touch[i + 1][0] != touch[i][0]]  # from one foot's stance to the other's
    r = np.array(ratios) if ratios else np.zeros(1)
    return {"backend": backend_name, "gait": gait_name, "servo": servo, "fell_at_s": fell,
            "stances": len(slips),
            "slip_mm_median": round(1e3 * float(np.median(slips)), 2) if slips else None,
            "slip_mm_max": round(1e3 * max(slips), 2) if slips else None,
            "step_mm_median": round(1e3 * float(np.median(steps)), 1) if steps else None,
            "friction_ratio_median": round(float(np.median(r)), 3),
            "friction_ratio_p99": round(float(np.percentile(r, 99)), 3)}


def main() -> None:
    """One line per engine."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default="mujoco,pybullet,dart")
    ap.add_argument("--gait")
    ap.add_argument("--servo", default="pd")
    a = ap.parse_args()
    for name in a.backends.split(","):
        print(json.dumps(slip(name, a.gait, a.servo)), flush=True)


if __name__ == "__main__":
    main()
