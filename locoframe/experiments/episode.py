"""The episode loop: settle standing, run a controller with perturbations, detect falls.

Everything an experiment does is composed from :func:`run_episode`. The per-step path uses
plain method calls and reads only the joint state and the root pose; observers that need a full
snapshot ask the backend for it at the steps they choose.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from locoframe.backend import Backend
from locoframe.controller import Controller, Observation
from locoframe.errors import SimulationDivergedError
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.rotations import tilt, yaw
from locoframe.sensors import RobotSensors
from locoframe.servo import TargetFilter

IDENTITY_QUAT = np.array([1.0, 0.0, 0.0, 0.0])


class Observer(Protocol):
    """Called around every physics step (e.g. indicator sampling).

    ``before_step`` runs after the controller has set the targets for time ``t`` and before the
    physics step (the place to ``prepare_snapshot``); ``on_step`` runs after it.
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
    fall = robot.spec.fall
    return bool(pos[2] < fall.min_torso_height_m or tilt(quat) > fall.max_tilt_rad)


def run_episode(backend: Backend, robot: Robot, controller: Controller, *, duration_s: float,
                seed: int, settle_s: float = 0.5, perturbations: Sequence[Perturbation] = (),
                observers: Sequence[Observer] = ()) -> EpisodeResult:
    """One seeded run on a loaded backend; the same seed gives identical results.

    A diverging engine ends the run: the result has ``diverged`` set (and ``fell``), never
    numbers from a state the engine has lost.
    """
    rng = np.random.default_rng(seed)
    ctrl_rng, *pert_rngs = rng.spawn(1 + len(perturbations))
    try:
        place_standing(backend, robot)
        hold(backend, robot.standing_joints, settle_s)
    except SimulationDivergedError as exc:
        return EpisodeResult(0.0, True, 0.0, math.nan, math.nan, 0, 0.0, diverged=str(exc))
    q0 = robot.sign * backend.joint_state()[0]
    controller.reset(robot, ctrl_rng, dt=backend.dt, q0=q0)
    for p, r in zip(perturbations, pert_rngs, strict=True):
        p.reset(r, backend, robot)
    start, quat0 = backend.base_pose()
    obs = Observation(RobotSensors(backend, robot))
    targets = TargetFilter(robot, backend.dt, backend.joint_state()[0])
    n = round(duration_s / backend.dt)
    fell_at, diverged, k = None, None, 0
    wall = time.perf_counter()
    try:
        for k in range(n):
            t = k * backend.dt
            obs.advance(t)
            backend.set_targets(targets(controller.step(t, obs)))
            for p in perturbations:
                p.apply(t, backend)
            for o in observers:
                o.before_step(t, backend, controller)
            backend.step()
            for o in observers:
                o.on_step(t, backend, controller)
            pos, quat = backend.base_pose()
            if has_fallen(robot, pos, quat):
                fell_at = t + backend.dt
                break
    except SimulationDivergedError as exc:
        diverged = str(exc)
    wall = time.perf_counter() - wall
    steps = k + 1 if n else 0
    forward, lateral = _displacement(start, quat0, backend.base_pose()[0])
    if diverged:
        forward = lateral = math.nan
    return EpisodeResult(
        sim_time_s=steps * backend.dt, fell=fell_at is not None or diverged is not None,
        fall_time_s=fell_at if not diverged else (k * backend.dt), forward_m=forward,
        lateral_m=lateral, steps=steps, wall_time_s=wall, diverged=diverged,
        perturbation_log=[e for p in perturbations for e in p.log()])


def _displacement(start: np.ndarray, quat0: np.ndarray, end: np.ndarray) -> tuple[float, float]:
    """Forward and lateral ground displacement (m) along the initial heading."""
    heading = yaw(quat0)
    d = end[:2] - start[:2]
    c, s = math.cos(heading), math.sin(heading)
    return float(c * d[0] + s * d[1]), float(-s * d[0] + c * d[1])
