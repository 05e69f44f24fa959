"""The episode loop: settle standing, run a controller with perturbations, detect falls.

Everything an experiment does is composed from :func:`run_episode`. The per-step path uses
plain method calls and reads only the joint state and the root pose; observers that need a full
snapshot ask the backend for it at the steps they choose.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from locoframe.backend import Backend
from locoframe.controller import Controller, Observation
from locoframe.errors import SimulationDivergedError
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.rotations import yaw
from locoframe.sensors import RobotSensors
from locoframe.servo import TargetFilter

IDENTITY_QUAT = np.array([1.0, 0.0, 0.0, 0.0])


class Observer(Protocol):
    """Called around every physics step (e.g. indicator sampling).

    ``before_step`` runs after the controller has set the targets for time ``t`` and before the
    physics step (the place to ``prepare_snapshot``); ``on_step`` runs after it. An observer
    may also define ``on_targets(t, q_target)``: the servo targets (nj,) sent for time ``t``,
    joint convention (after the target filter; the array is reused, copy what you keep).
    """

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """``t``: controller time at the start of the coming step."""

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """``t``: controller time at the start of the step just taken."""


@dataclass
class EpisodeResult:
    """Outcome of one run; distances are of the root link origin from controller start."""

    sim_time_s: float
    fell: bool
    fall_time_s: float | None
    forward_m: float
    lateral_m: float
    steps: int
    wall_time_s: float
    diverged: str | None = None
    cpu_time_s: float = math.nan  # CPU time of the loop (this process), for benchmarks
    perturbation_log: list[dict[str, Any]] = field(default_factory=list)

    @property
    def distance_m(self) -> float:
        """Euclidean ground distance walked."""
        return math.hypot(self.forward_m, self.lateral_m)

    @property
    def steps_per_second(self) -> float:
        """Physics steps per wall-clock second."""
        return self.steps / self.wall_time_s if self.wall_time_s > 0 else math.nan


def place_standing(backend: Backend, robot: Robot) -> None:
    """Reset to the standing posture with the lowest sole point on the ground."""
    base = np.array([0.0, 0.0, robot.standing_base_height()])
    backend.reset(robot.standing_joints, base, IDENTITY_QUAT)


def hold(backend: Backend, q_target: np.ndarray, seconds: float) -> None:
    """Step with fixed servo targets for ``seconds``."""
    backend.set_targets(q_target)
    for _ in range(round(seconds / backend.dt)):
        backend.step()


def has_fallen(robot: Robot, pos: np.ndarray, quat: np.ndarray) -> bool:
    """The robot's fall criterion on the root link pose."""
    return FallCheck(robot)(pos, quat)


class FallCheck:
    """The fall criterion with its thresholds precomputed (a few scalar operations a step).

    tilt > max_tilt  <=>  cos(tilt) = 1 - 2 (x² + y²) < cos(max_tilt), for a unit quaternion
    (w, x, y, z) and 0 <= max_tilt <= pi (``tilt`` in :mod:`locoframe.rotations`).
    """

    def __init__(self, robot: Robot):
        fall = robot.spec.fall
        self.min_height = float(fall.min_torso_height_m)
        self.min_cos_tilt = math.cos(fall.max_tilt_rad)

    def __call__(self, pos: np.ndarray, quat: np.ndarray) -> bool:
        """Has the robot fallen, for root position (3,) and orientation (4,) wxyz?"""
        x, y = float(quat[1]), float(quat[2])
        return bool(pos[2] < self.min_height or 1.0 - 2.0 * (x * x + y * y) < self.min_cos_tilt)


def start_episode(backend: Backend, robot: Robot, controller: Controller, *, seed: int,
                  settle_s: float, perturbations: Sequence[Perturbation],
                  settle: Callable[[Backend, np.ndarray, float], None] = hold
                  ) -> EpisodeResult | None:
    """Everything before a run's first step: the seeded streams (``rng.spawn``: controller,
    then one per perturbation), standing and settling (``settle``: :func:`hold`, or what
    steps the engine exactly as it does), the controller's and perturbations' resets. Returns
    a failed result if the engine diverged while settling, else None."""
    rng = np.random.default_rng(seed)
    ctrl_rng, *pert_rngs = rng.spawn(1 + len(perturbations))
    try:
        place_standing(backend, robot)
        settle(backend, robot.standing_joints, settle_s)
    except SimulationDivergedError as exc:
        return EpisodeResult(0.0, True, 0.0, math.nan, math.nan, 0, 0.0, diverged=str(exc))
    q0 = robot.sign * backend.joint_state()[0]
    controller.reset(robot, ctrl_rng, dt=backend.dt, q0=q0)
    for p, r in zip(perturbations, pert_rngs, strict=True):
        p.reset(r, backend, robot)
    return None


def run_episode(backend: Backend, robot: Robot, controller: Controller, *, duration_s: float,
                seed: int, settle_s: float = 0.5, perturbations: Sequence[Perturbation] = (),
                observers: Sequence[Observer] = ()) -> EpisodeResult:
    """One seeded run on a loaded backend; the same seed gives identical results.

    A diverging engine ends the run: the result has ``diverged`` set (and ``fell``), never
    numbers from a state the engine has lost.
    """
    failed = start_episode(backend, robot, controller, seed=seed, settle_s=settle_s,
                           perturbations=perturbations)
    if failed is not None:
        return failed
    start, quat0 = backend.base_pose()
    obs = Observation(RobotSensors(backend, robot))
    dt = backend.dt
    targets = TargetFilter(robot, dt, backend.joint_state()[0])
    fallen = FallCheck(robot)
    # bound methods looked up once: the loop is a handful of plain calls (docs/timing.md §3)
    ctrl_step, set_targets, step, base_pose = (controller.step, backend.set_targets,
                                               backend.step, backend.base_pose)
    target_observers = [o for o in observers if hasattr(o, "on_targets")]
    n = round(duration_s / dt)
    fell_at, diverged, k = None, None, 0
    wall, cpu = time.perf_counter(), time.process_time()
    try:
        for k in range(n):
            t = k * dt
            obs.advance(t)
            q_target = targets(ctrl_step(t, obs))
            set_targets(q_target)
            for o in target_observers:
                o.on_targets(t, q_target)
            for p in perturbations:
                p.apply(t, backend)
            for o in observers:
                o.before_step(t, backend, controller)
            step()
            for o in observers:
                o.on_step(t, backend, controller)
            if observers and any(getattr(o, "finished", False) for o in observers):
                break  # an observer has all it needs (e.g. check's static window)
            pos, quat = base_pose()
            if fallen(pos, quat):
                fell_at = t + dt
                break
    except SimulationDivergedError as exc:
        diverged = str(exc)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    steps = k + 1 if n else 0
    forward, lateral = _displacement(start, quat0, backend.base_pose()[0])
    if diverged:
        forward = lateral = math.nan
    return EpisodeResult(
        sim_time_s=steps * backend.dt, fell=fell_at is not None or diverged is not None,
        fall_time_s=fell_at if not diverged else (k * backend.dt), forward_m=forward,
        lateral_m=lateral, steps=steps, wall_time_s=wall, diverged=diverged, cpu_time_s=cpu,
        perturbation_log=[e for p in perturbations for e in p.log()])


def _displacement(start: np.ndarray, quat0: np.ndarray, end: np.ndarray) -> tuple[float, float]:
    """Forward and lateral ground displacement (m) along the initial heading."""
    heading = yaw(quat0)
    d = end[:2] - start[:2]
    c, s = math.cos(heading), math.sin(heading)
    return float(c * d[0] + s * d[1]), float(-s * d[0] + c * d[1])
