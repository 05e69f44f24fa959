"""``check``: the physics identities (docs/physics.md §2) on scripted motions of a robot.

Each scenario is one :func:`~locoframe.experiments.episode.run_episode`: a scripted controller
(:mod:`locoframe.controllers.scripted`), a perturbation, and an observer that computes the
residuals of every step. Scenarios (each starts from the standing posture, settled):

* ``static``: standing still, servos holding;
* ``sway``: a scripted lateral sway (hip and ankle roll) with a knee bend, 0.5 Hz;
* ``push``: the sway with a constant horizontal push of (5, 3, 0) N (5.83 N) on the torso COM.

Per sample (every step of the measured window, excluding F_z < 0.2 M g) the residuals of
I1 (force balance), I2 (CoP = ZMP with push terms), I4 (static CoP = ground CoM) and I5 (CMP
identity) are compared with the tolerances of docs/physics.md §2.3; under the push, ZMP without
the push terms must miss the CoP (the push must be visible).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from locoframe.backend import GRAVITY, Backend
from locoframe.controller import Controller
from locoframe.controllers.scripted import HoldPosture, Sway
from locoframe.errors import SimulationDivergedError
from locoframe.experiments.episode import run_episode
from locoframe.perturbation import Perturbation
from locoframe.perturbations.push import ConstantPush
from locoframe.physics import Residuals, residuals
from locoframe.robot import Robot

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


#: The tolerances of docs/physics.md §2.3, where each bound is explained. Never loosened per
#: engine: an engine that cannot meet one declares an expected failure with its measured value
#: in its conformance test.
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


class ResidualObserver:
    """Observer: the identity residuals of every step with F_z >= 0.2 M g."""

    def __init__(self, robot: Robot):
        self.min_fz = 0.2 * robot.mass * GRAVITY
        self.samples: list[Residuals] = []

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Every step is measured."""
        backend.prepare_snapshot()

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Residuals of the step just taken (if the robot stands on the ground)."""
        snap = backend.snapshot()
        if snap.contacts.force[:, 2].sum() >= self.min_fz:
            self.samples.append(residuals(snap))


def scenario_parts(robot: Robot, scenario: str) -> tuple[float, Controller, list[Perturbation]]:
    """Settle time, controller and perturbations of one scenario."""
    if scenario == "static":
        return STATIC_SETTLE_S, HoldPosture(), []
    sway = Sway({"frequency_hz": SWAY_HZ})
    if scenario == "sway":
        return SETTLE_S, sway, []
    return SETTLE_S, sway, [ConstantPush({"force_n": (PUSH_N, 0.6 * PUSH_N, 0.0)})]


def run_scenario(backend: Backend, robot: Robot, scenario: str) -> list[Residuals]:
    """Residuals (one per measured step) of one scenario; raises if the engine diverged."""
    settle, controller, perturbations = scenario_parts(robot, scenario)
    observer = ResidualObserver(robot)
    res = run_episode(backend, robot, controller, duration_s=WINDOW_S, seed=0, settle_s=settle,
                      perturbations=perturbations, observers=[observer])
    if res.diverged:
        raise SimulationDivergedError(f"check, scenario {scenario!r}: {res.diverged}")
    return observer.samples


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
    """All scenarios and checks: ``{"checks": {name: {...}}, "passed": bool}``; an engine that
    diverged gives ``"failed": true`` with the reason instead."""
    try:
        samples = {s: run_scenario(backend, robot, s) for s in ("static", "sway", "push")}
    except SimulationDivergedError as exc:
        return {"backend": backend.name, "robot": robot.name, "engine": backend.describe(),
                "failed": True, "error": str(exc), "passed": False}
    checks = {t.name: evaluate(t, samples[t.scenario]) for t in TOLERANCES}
    return {"backend": backend.name, "robot": robot.name,
            "engine": backend.describe(),
            "checks": checks, "passed": all(c["passed"] for c in checks.values())}
