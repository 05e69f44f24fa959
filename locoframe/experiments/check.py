"""``check``: the physics identities (docs/physics.md §2) on scripted motions of a robot.

Each scenario is one :func:`~locoframe.experiments.episode.run_episode`: a scripted controller
(:mod:`locoframe.controllers.scripted`), a perturbation, and an observer that computes the
residuals of every step. Scenarios (each starts from the standing posture, settled):

* ``static``: standing still, servos holding; measured once the motion has decayed (the root
  speed below :func:`decay_speed` for :data:`DECAY_HOLD_S`, at most :data:`STATIC_SETTLE_S`);
* ``sway``: a scripted lateral sway (hip and ankle roll) with a knee bend, for
  :data:`WINDOW_S`, 0.5 Hz and a 5° roll on the HOAP-2; for other robots dynamically similar:
  times scaled by :func:`time_scale` (pendulum time of the standing height), the roll by the
  sway geometry of :func:`~locoframe.controllers.gait_bounds.sway_scale` (half feet spacing
  over leg length), so the CoM swings as far over the feet, as slowly, as the HOAP-2's;
* ``push``: the sway with a constant horizontal push of :data:`PUSH_FRACTION` M g in the
  direction (5, 3, 0) on the torso COM (the HOAP-2: (5, 3, 0) N, 5.83 N).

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
#: Standing, the robot rocks fore and aft on its ankle servos (HOAP-2: about 2 Hz, damping ratio
#: about 0.015: the explicit servo damping is bounded by the light swing foot), so the static
#: scenario waits until that has decayed before it calls the posture static: until the root
#: speed has stayed below decay_speed() for DECAY_HOLD_S, and at most STATIC_SETTLE_S.
STATIC_SETTLE_S = 30.0
STATIC_MIN_SETTLE_S = 2.0
DECAY_HOLD_S = 1.0
#: Root speed under which the standing robot is still, m/s, for the HOAP-2 (leg length 0.295 m);
#: scaled by sqrt(h / 0.295) (pendulum speed at the same angle) for other robots.
DECAY_SPEED_HOAP2 = 1.5e-4
HOAP2_HEIGHT_M = 0.2955
WINDOW_S = 2.0
#: The push as a fraction of the robot's weight, along (1, 0.6, 0): the HOAP-2's 5 N (x).
HOAP2_MASS_KG = 7.15989  # its fact sheet; the pushes of other robots are this fraction of M g
PUSH_FRACTION = 5.0 / (HOAP2_MASS_KG * GRAVITY)
PUSH_N = 5.0  # the HOAP-2's push (x component), N
SWAY_HZ = 0.5
SWAY_ROLL_DEG = 5.0


def decay_speed(robot: Robot) -> float:
    """Root speed (m/s) below which the standing robot counts as still."""
    return DECAY_SPEED_HOAP2 * math.sqrt(robot.standing_base_height() / HOAP2_HEIGHT_M)


def time_scale(robot: Robot) -> float:
    """sqrt(h / h_HOAP-2) of the standing heights, rounded to 0.01 (1 for the HOAP-2): the
    check's sway period and window are this many times the HOAP-2's."""
    return round(math.sqrt(robot.standing_base_height() / HOAP2_HEIGHT_M), 2)


def sway_params(robot: Robot) -> dict[str, float]:
    """The sway scenario's controller parameters for ``robot`` (module docstring)."""
    from locoframe.controllers.gait_bounds import sway_scale

    return {"frequency_hz": SWAY_HZ / time_scale(robot),
            "roll_rad": math.radians(SWAY_ROLL_DEG) * sway_scale(robot)}


def push_force(robot: Robot) -> tuple[float, float, float]:
    """The push scenario's force (3,), N: PUSH_FRACTION M g along (1, 0.6, 0)."""
    fx = PUSH_FRACTION * robot.mass * GRAVITY
    return (fx, 0.6 * fx, 0.0)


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

    def __init__(self, robot: Robot, *, wait_for_decay: bool = False):
        self.min_fz = 0.2 * robot.mass * GRAVITY
        self.samples: list[Residuals] = []
        self.finished = False
        self._waiting = wait_for_decay
        self._still_from: float | None = None
        self._speed = decay_speed(robot)
        self._stop_at: float | None = None
        self.settled_s: float | None = None if wait_for_decay else 0.0

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Every step is measured (once the motion has decayed, if waiting for that)."""
        if not self._waiting:
            backend.prepare_snapshot()

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Residuals of the step just taken (if the robot stands on the ground)."""
        if self._waiting:
            v = backend.base_velocity()[0]
            if float(v @ v) < self._speed**2 and t >= STATIC_MIN_SETTLE_S:
                self._still_from = t if self._still_from is None else self._still_from
            else:
                self._still_from = None
            if ((self._still_from is not None and t - self._still_from >= DECAY_HOLD_S)
                    or t >= STATIC_SETTLE_S):
                self._waiting = False
                self.settled_s = t + backend.dt
                self._stop_at = t + WINDOW_S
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
    if scenario == "sway":
        return SETTLE_S, sway, []
    return SETTLE_S, sway, [ConstantPush({"force_n": push_force(robot)})]


def run_scenario(backend: Backend, robot: Robot, scenario: str) -> list[Residuals]:
    """Residuals (one per measured step) of one scenario; raises if the engine diverged."""
    return _run_scenario(backend, robot, scenario)[0]


def _run_scenario(backend: Backend, robot: Robot, scenario: str
                  ) -> tuple[list[Residuals], float | None]:
    settle, controller, perturbations = scenario_parts(robot, scenario)
    static = scenario == "static"
    observer = ResidualObserver(robot, wait_for_decay=static)
    duration = STATIC_SETTLE_S + WINDOW_S + 0.01 if static else WINDOW_S * time_scale(robot)
    res = run_episode(backend, robot, controller, duration_s=duration, seed=0,
                      settle_s=settle, perturbations=perturbations, observers=[observer])
    if res.diverged:
        raise SimulationDivergedError(f"check, scenario {scenario!r}: {res.diverged}")
    if res.fell:
        raise SimulationDivergedError(f"check, scenario {scenario!r}: the robot fell at "
                                      f"t = {res.fall_time_s:.3f} s")
    return observer.samples, observer.settled_s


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
        runs = {s: _run_scenario(backend, robot, s) for s in ("static", "sway", "push")}
        samples = {s: r[0] for s, r in runs.items()}
    except SimulationDivergedError as exc:
        return {"backend": backend.name, "robot": robot.name, "engine": backend.describe(),
                "failed": True, "error": str(exc), "passed": False}
    checks = {t.name: evaluate(t, samples[t.scenario]) for t in TOLERANCES}
    return {"backend": backend.name, "robot": robot.name,
            "engine": backend.describe(), "static_settle_s": runs["static"][1],
            "push_n": list(push_force(robot)), "sway": sway_params(robot),
            "time_scale": time_scale(robot), "checks": checks,
            "passed": all(c["passed"] for c in checks.values())}
