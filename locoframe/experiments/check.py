"""``check``: the physics identities of ERRATA §2 on scripted motions of a robot.

Scenarios (each starts from the standing posture, settled):

* ``static``: standing still, servos holding;
* ``sway``: a scripted lateral sway (hip and ankle roll) with a knee bend, 0.5 Hz;
* ``push``: the sway with a constant horizontal 5 N push on the torso COM.

Per sample (every step of the measured window, excluding F_z < 0.2 M g) the residuals of
I1 (force balance), I2 (CoP = ZMP with push terms), I4 (static CoP = ground CoM) and I5 (CMP
identity) are compared with ERRATA's recommended tolerances; under the push, ZMP without the push
terms must miss the CoP (the push must be visible).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from locoframe.backend import GRAVITY, Backend
from locoframe.experiments.episode import hold, place_standing
from locoframe.physics import Residuals, residuals
from locoframe.robot import Robot
from locoframe.servo import TargetFilter

SETTLE_S = 2.0
#: Standing, the robot rocks fore and aft on its ankle servos (about 2 Hz, damping ratio about
#: 0.015: the explicit servo damping is bounded by the light swing foot), so the static scenario
#: waits until that has decayed before it calls the posture static.
STATIC_SETTLE_S = 12.0
WINDOW_S = 2.0
PUSH_N = 5.0
SWAY_HZ = 0.5


@dataclass(frozen=True)
class Tolerance:
    """One identity check: scenario, residual field, statistic, bound, and direction."""

    name: str
    scenario: str
    field: str
    statistic: str  # "max", "median" or "p95"
    bound: float
    must_exceed: bool = False  # the residual must be *above* the bound (a visible effect)


#: ERRATA §2 recommended tolerances. Never loosened per engine: an engine that cannot meet one
#: declares an expected failure with its measured value in its conformance test.
TOLERANCES: tuple[Tolerance, ...] = (
    Tolerance("I1_static", "static", "force_balance", "max", 1e-6),
    Tolerance("I2_static", "static", "cop_zmp", "max", 1e-5),
    Tolerance("I4_static_cop_gcom", "static", "cop_gcom", "max", 0.5e-3),
    Tolerance("I5_static", "static", "cmp_identity", "max", 1e-5),
    Tolerance("I1_sway", "sway", "force_balance", "max", 1e-3),
    Tolerance("I2_sway", "sway", "cop_zmp", "max", 1e-3),
    Tolerance("I5_sway", "sway", "cmp_identity", "max", 1e-5),
    Tolerance("I1_push", "push", "force_balance", "max", 1e-3),
    Tolerance("I2_push", "push", "cop_zmp", "max", 1e-3),
    Tolerance("I2_push_terms_matter", "push", "cop_zmp_no_push", "median", 1e-3,
              must_exceed=True),
    Tolerance("I5_push", "push", "cmp_identity", "max", 1e-5),
)


def sway_targets(robot: Robot, t: float) -> np.ndarray:
    """Role targets (n,) of the scripted sway at time t."""
    q = robot.standing_roles.copy()
    idx = robot.role_index
    roll = math.radians(5.0) * math.sin(2 * math.pi * SWAY_HZ * t)
    bend = math.radians(10.0) * (1 - math.cos(2 * math.pi * SWAY_HZ * t)) / 2
    for side in "lr":
        q[idx[f"{side}_hip_roll"]] += roll
        q[idx[f"{side}_ankle_roll"]] -= roll
        q[idx[f"{side}_hip_pitch"]] -= bend
        q[idx[f"{side}_knee"]] += 2 * bend
        q[idx[f"{side}_ankle_pitch"]] -= bend
    return q


def run_scenario(backend: Backend, robot: Robot, scenario: str) -> list[Residuals]:
    """Residuals (one per measured step) of one scenario."""
    place_standing(backend, robot)
    hold(backend, robot.standing_joints, STATIC_SETTLE_S if scenario == "static" else SETTLE_S)
    torso = backend.body_index(robot.spec.torso_link)
    targets = TargetFilter(robot, backend.dt, backend.joint_state()[0])
    out = []
    weight = robot.mass * GRAVITY
    for k in range(round(WINDOW_S / backend.dt)):
        t = k * backend.dt
        if scenario != "static":
            backend.set_targets(targets(sway_targets(robot, t)))
        if scenario == "push":
            backend.apply_force(torso, np.array([PUSH_N, 0.6 * PUSH_N, 0.0]))
        backend.prepare_snapshot()
        backend.step()
        snap = backend.snapshot()
        if snap.contacts.force[:, 2].sum() >= 0.2 * weight:
            out.append(residuals(snap))
    return out


def _stat(values: np.ndarray, statistic: str) -> float:
    if values.size == 0:
        return math.nan
    return float({"max": np.max, "median": np.median,
                  "p95": lambda v: np.percentile(v, 95)}[statistic](values))


def evaluate(tol: Tolerance, samples: list[Residuals]) -> dict:
    """Measured value of one check and whether it passes."""
    values = np.array([getattr(r, tol.field) for r in samples])
    value = _stat(values, tol.statistic)
    passed = bool(value > tol.bound) if tol.must_exceed else bool(value <= tol.bound)
    return {**asdict(tol), "value": value, "samples": int(values.size),
            "passed": passed and values.size > 0}


def run_check(backend: Backend, robot: Robot) -> dict:
    """All scenarios and checks: ``{"checks": {name: {...}}, "passed": bool}``."""
    samples = {s: run_scenario(backend, robot, s) for s in ("static", "sway", "push")}
    checks = {t.name: evaluate(t, samples[t.scenario]) for t in TOLERANCES}
    return {"backend": backend.name, "robot": robot.name,
            "engine": backend.describe(),
            "checks": checks, "passed": all(c["passed"] for c in checks.values())}
