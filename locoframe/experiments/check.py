"""``check``: the physics identities (docs/physics.md §2) on scripted motions of a robot.

Each scenario is one :func:`~locoframe.run.run`: a scripted controller
(:mod:`locoframe.controllers.scripted`), a perturbation, and an observer that computes the
residuals of every step. Scenarios (each starts from the standing posture, settled), scaled to
the robot by :mod:`locoframe.experiments.check_scale` (times k = :func:`time_scale`, 1 for the
HOAP-2; docs/robots.md §4):

* ``static``: standing still, servos holding; measured once the motion has decayed (the root
  speed below :func:`decay_speed` for k :data:`DECAY_HOLD_S`, after at least k
  :data:`STATIC_MIN_SETTLE_S`, at most k :data:`STATIC_SETTLE_S`);
* ``sway``: a scripted lateral sway (hip and ankle roll) with a knee bend, for k
  :data:`WINDOW_S`, 0.5 Hz / k (:func:`sway_params`); a robot without the roll roles sways by
  the bend alone, and the result's ``notes`` say so;
* ``push``: the sway with a constant horizontal push on the torso COM along (1, 0.6, 0), sized
  to move the static CoP a third of the way to the support polygon's edge (:func:`push_force`).

Per sample (every step of the measured window, excluding F_z < 0.2 M g) the residuals of
I1 (force balance), I2 (CoP = ZMP with push terms), I4 (static CoP = ground CoM) and I5 (CMP
identity) are compared with the tolerances of docs/physics.md §2.3; under the push, ZMP without
the push terms must miss the CoP (the push must be visible). A scenario in which the robot falls
still reports the values measured until the fall; its checks do not pass.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from locoframe.backend import GRAVITY, Backend
from locoframe.controller import Controller
from locoframe.controllers.scripted import HoldPosture, Sway
from locoframe.errors import SimulationDivergedError
from locoframe.experiments.check_scale import (
    HOAP2_HEIGHT_M,
    PUSH_MARGIN_FRACTION,
    push_force,
    push_geometry,
    sway_notes,
    sway_params,
    time_scale,
)
from locoframe.observer import Needs, Observer
from locoframe.perturbation import Perturbation
from locoframe.perturbations.push import ConstantPush
from locoframe.physics import Residuals, residuals
from locoframe.robot import Robot
from locoframe.run import run

SCENARIOS = ("static", "sway", "push")
SETTLE_S = 2.0
#: Standing, the robot rocks fore and aft on its ankle servos (HOAP-2: about 2 Hz, damping ratio
#: about 0.015: the explicit servo damping is bounded by the light swing foot), so the static
#: scenario waits until that has decayed before it calls the posture static: until the root
#: speed has stayed below decay_speed() for DECAY_HOLD_S, and at most STATIC_SETTLE_S (the
#: HOAP-2's times; other robots' are k times these).
STATIC_SETTLE_S = 30.0
STATIC_MIN_SETTLE_S = 2.0
DECAY_HOLD_S = 1.0
#: Root speed under which the standing robot is still, m/s, for the HOAP-2 (leg length 0.295 m);
#: scaled by sqrt(h / 0.295) (pendulum speed at the same angle) for other robots.
DECAY_SPEED_HOAP2 = 1.5e-4
WINDOW_S = 2.0


def decay_speed(robot: Robot) -> float:
    """Root speed (m/s) below which the standing robot counts as still."""
    return DECAY_SPEED_HOAP2 * math.sqrt(robot.standing_base_height() / HOAP2_HEIGHT_M)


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


class ResidualObserver(Observer):
    """Observer: the identity residuals of every step with F_z >= 0.2 M g, for ``window_s``
    (after the motion has decayed, with ``wait_for_decay``: the static scenario); it ends the
    run when the window is over (``needs.finishes``)."""

    needs = Needs(finishes=True)

    def __init__(self, robot: Robot, *, window_s: float, wait_for_decay: bool = False):
        self.min_fz = 0.2 * robot.mass * GRAVITY
        self.samples: list[Residuals] = []
        self.finished = False
        self._k = time_scale(robot)
        self._window = window_s
        self._waiting = wait_for_decay
        self._still_from: float | None = None
        self._speed = decay_speed(robot)
        self._stop_at: float | None = None if wait_for_decay else window_s
        self.settled_s: float | None = None if wait_for_decay else 0.0

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Every step is measured (once the motion has decayed, if waiting for that)."""
        if not self._waiting:
            backend.prepare_snapshot()

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Residuals of the step just taken (if the robot stands on the ground)."""
        if self._waiting:
            k = self._k
            v = backend.base_velocity()[0]
            if float(v @ v) < self._speed**2 and t >= k * STATIC_MIN_SETTLE_S:
                self._still_from = t if self._still_from is None else self._still_from
            else:
                self._still_from = None
            if ((self._still_from is not None and t - self._still_from >= k * DECAY_HOLD_S)
                    or t >= k * STATIC_SETTLE_S):
                self._waiting = False
                self.settled_s = t + backend.dt
                self._stop_at = t + self._window
            return
        if self._stop_at is not None and t >= self._stop_at:
            self.finished = True
            return
        snap = backend.snapshot()
        if snap.contacts.force[:, 2].sum() >= self.min_fz:
            self.samples.append(residuals(snap))


def scenario_parts(robot: Robot, scenario: str) -> tuple[float, Controller, list[Perturbation]]:
    """Settle time, controller and perturbations of one scenario (static: the settle happens
    in the episode, until the motion has decayed)."""
    if scenario == "static":
        return 0.0, HoldPosture(), []
    sway = Sway(sway_params(robot))
    settle = SETTLE_S * time_scale(robot)
    if scenario == "sway":
        return settle, sway, []
    return settle, sway, [ConstantPush({"force_n": push_force(robot)})]


@dataclass
class ScenarioRun:
    """One scenario's residuals (one per measured step) and how it ended."""

    samples: list[Residuals]
    duration_s: float
    fell: bool
    fall_time_s: float | None
    settled_s: float | None = None  # static: when the measured window began

    def summary(self) -> dict:
        """The scenario's row of the result (no residuals)."""
        return {"duration_s": self.duration_s, "fell": self.fell,
                "fall_time_s": self.fall_time_s, "samples": len(self.samples),
                **({"settled_s": self.settled_s} if self.settled_s is not None else {})}


def run_scenario(backend: Backend, robot: Robot, scenario: str) -> ScenarioRun:
    """One scenario, to its end or to a fall; raises if the engine diverged."""
    settle, controller, perturbations = scenario_parts(robot, scenario)
    static = scenario == "static"
    k = time_scale(robot)
    window = WINDOW_S * k
    observer = ResidualObserver(robot, window_s=window, wait_for_decay=static)
    duration = k * STATIC_SETTLE_S + window + 0.01 if static else window
    res = run(backend, robot, controller, duration_s=duration, seed=0,
              settle_s=settle, perturbations=perturbations, observers=[observer])
    if res.diverged:
        raise SimulationDivergedError(f"check, scenario {scenario!r}: {res.diverged}")
    return ScenarioRun(observer.samples, duration, res.fell,
                       res.fall_time_s if res.fell else None,
                       observer.settled_s if static else None)


def _stat(values: np.ndarray, statistic: str) -> float:
    if values.size == 0:
        return math.nan
    return float({"max": np.max, "median": np.median,
                  "p95": lambda v: np.percentile(v, 95)}[statistic](values))


def evaluate(tol: Tolerance, run: ScenarioRun) -> dict:
    """Measured value of one check and whether it passes (never, if the robot fell)."""
    values = np.array([getattr(r, tol.field) for r in run.samples])
    value = _stat(values, tol.statistic)
    passed = bool(value > tol.bound) if tol.must_exceed else bool(value <= tol.bound)
    return {**asdict(tol), "value": value, "samples": int(values.size),
            "passed": passed and values.size > 0 and not run.fell}


def run_check(backend: Backend, robot: Robot) -> dict:
    """All scenarios and checks: ``{"scenarios": {name: {...}}, "checks": {name: {...}},
    "passed": bool}``, every scenario run and reported even when the robot fell in one; an
    engine that diverged gives ``"failed": true`` with the reason instead."""
    head = {"backend": backend.name, "robot": robot.name, "engine": backend.describe()}
    try:
        runs = {s: run_scenario(backend, robot, s) for s in SCENARIOS}
    except SimulationDivergedError as exc:
        return {**head, "failed": True, "error": str(exc), "passed": False}
    checks = {t.name: evaluate(t, runs[t.scenario]) for t in TOLERANCES}
    fell = [s for s, r in runs.items() if r.fell]
    push = push_force(robot)
    return {**head, "static_settle_s": runs["static"].settled_s, "push_n": list(push),
            "push": {**push_geometry(robot), "fraction": PUSH_MARGIN_FRACTION,
                     "force_n": float(np.hypot(push[0], push[1]))},
            "sway": sway_params(robot), "time_scale": time_scale(robot),
            "notes": sway_notes(robot),
            "scenarios": {s: r.summary() for s, r in runs.items()}, "fell": fell,
            "checks": checks,
            "passed": not fell and all(c["passed"] for c in checks.values())}
