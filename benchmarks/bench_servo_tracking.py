"""Tracking error of each servo model at thesis-like amplitudes (docs/servo_and_gaits.md §13).

    python benchmarks/bench_servo_tracking.py [--backends mujoco,pybullet,dart] [--out F.json]

The pattern: hip pitch 25° sin(2π f t), the legs in anti-phase, and knee 25° + 25° sin(2π f t +
π/2) (0–50°), the other joints holding the standing posture, at f = 0.5, 0.75, 1.0 and 1.25 Hz,
through the target filter (joint limits, 5 rad/s rate limit) as every controller is. Two
conditions:

- ``air``: hung by the torso (an upward force M g at the torso's COM every step; the backends
  have no fixed base), so the legs swing free under gravity;
- ``walk``: on the floor, the shipped gait ``mujoco-<f>hz`` (robots/hoap2/gaits: hip pitch
  4–8°, knee 3–5°) through the sine controller for 10 s;
- ``walk-thesis``: the same gait with the thesis-like amplitudes (hip pitch 25°, knee 25°
  about an offset of at least 25°), measured until it falls (at most 10 s).

Measured over 1 s after a 1 s start (air), or from the end of the gait's start-up ramp to the
end or the fall (walks):
the RMS and largest |q* - q| of hip pitch and knee (both legs), in degrees, with q* the filtered
target, and the amplitude ratio std(q) / std(q*) of the hip pitch. One JSON line per case.
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from locoframe.backend import GRAVITY
from locoframe.controllers.sine import SineController
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import IDENTITY_QUAT, FallCheck, place_standing
from locoframe.servo import TargetFilter
from locoframe.session import load_backend

FREQUENCIES = (0.5, 0.75, 1.0, 1.25)
HIP_DEG, KNEE_DEG = 25.0, 25.0
START_S, MEASURE_S = 1.0, 1.0


def pattern(robot, t: float, f: float) -> np.ndarray:
    """Role targets (n,) at time t: standing plus the hip-pitch and knee sines."""
    roles = robot.standing_roles.copy()
    idx = robot.role_index
    w = 2 * math.pi * f * t
    for side, sign in (("l", 1.0), ("r", -1.0)):
        roles[idx[f"{side}_hip_pitch"]] += sign * math.radians(HIP_DEG) * math.sin(w)
        roles[idx[f"{side}_knee"]] += math.radians(KNEE_DEG) * (
            1 + math.sin(w + sign * math.pi / 2))
    return roles


def walk_controller(robot, f: float, thesis: bool) -> SineController:
    """The shipped MuJoCo gait at f, or it with the thesis-like hip pitch and knee."""
    from locoframe.session import resolve_gait

    gait = resolve_gait(robot, f"mujoco-{f}hz")[1]
    if thesis:
        hip = gait.hip_pitch.model_copy(update={"amplitude": math.radians(HIP_DEG)})
        knee = gait.knee.model_copy(update={"amplitude": math.radians(KNEE_DEG), "offset": max(
            gait.knee.offset, math.radians(KNEE_DEG))})
        gait = gait.model_copy(update={"hip_pitch": hip, "knee": knee})
    c = SineController({"gait": gait})
    c.reset(robot, np.random.default_rng(0), dt=0.001, q0=robot.standing_roles)
    return c


def track(backend_name: str, servo: str, f: float, condition: str) -> dict:
    """One case: the errors, the time measured and the wall time."""
    robot = load_robot(get_registry().robot_path("hoap2"))
    walk = None if condition == "air" else walk_controller(robot, f, condition == "walk-thesis")
    b = load_backend(backend_name, robot, {"servo": servo})
    if condition == "air":
        b.reset(robot.standing_joints, np.array([0.0, 0.0, 1.0]), IDENTITY_QUAT)
    else:
        place_standing(b, robot)
    torso = b.body_index(robot.spec.torso_link)
    lift = np.array([0.0, 0.0, robot.mass * GRAVITY])
    filt = TargetFilter(robot, b.dt, robot.standing_joints)
    fall = FallCheck(robot)
    idx = robot.role_index
    cols = [idx[r] for r in ("l_hip_pitch", "r_hip_pitch", "l_knee", "r_knee")]
    n = round((START_S + MEASURE_S) / b.dt) if walk is None else round(10.0 / b.dt)
    start = round((START_S if walk is None else walk.params.gait.startup_s) / b.dt)
    want, got, fell_at = [], [], None
    wall = time.perf_counter()
    for k in range(n):
        t = k * b.dt
        q_target = filt(pattern(robot, t, f) if walk is None else walk.targets(t))
        b.set_targets(q_target)
        if condition == "air":
            b.apply_force(torso, lift)
        b.step()
        if k >= start:
            want.append(q_target[cols].copy())
            got.append(b.joint_state()[0][cols].copy())
        if walk is not None and fall(*b.base_pose()):
            fell_at = round(t, 3)
            break
    wall = time.perf_counter() - wall
    forward = float(b.base_pose()[0][0]) if walk is not None else None
    b.close()
    out = {"backend": backend_name, "servo": servo, "frequency_hz": f,
           "condition": condition, "fell_at_s": fell_at, "wall_s": round(wall, 2),
           **({"root_x_m": round(forward, 3)} if forward is not None else {})}
    if len(want) < 10:
        return {**out, "measured_s": 0.0}
    err = np.degrees(np.array(want) - np.array(got))
    w, g = np.array(want), np.array(got)
    return {**out, "measured_s": round(len(want) * b.dt, 3),
            "hip_rms_deg": round(float(np.sqrt(np.mean(err[:, :2] ** 2))), 3),
            "hip_max_deg": round(float(np.abs(err[:, :2]).max()), 3),
            "knee_rms_deg": round(float(np.sqrt(np.mean(err[:, 2:] ** 2))), 3),
            "knee_max_deg": round(float(np.abs(err[:, 2:]).max()), 3),
            "hip_amplitude_ratio": round(float(g[:, :2].std() / w[:, :2].std()), 3)}


def main() -> None:
    """Every backend × servo × frequency × condition, one JSON line each."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--backends", default="mujoco")
    ap.add_argument("--conditions", default="air,walk,walk-thesis")
    ap.add_argument("--out", help="also append the lines to this file")
    a = ap.parse_args()
    for name in a.backends.split(","):
        for condition in a.conditions.split(","):
            for servo in ("pd", "velocity-limited"):
                for f in FREQUENCIES:
                    line = json.dumps(track(name, servo, f, condition))
                    print(line, flush=True)
                    if a.out:
                        with open(a.out, "a") as fh:
                            fh.write(line + "\n")


if __name__ == "__main__":
    main()
