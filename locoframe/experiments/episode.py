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
from locoframe.controller import Controller, Observation, draws_blocks
from locoframe.errors import SimulationDivergedError
from locoframe.hot_loop import gc_paused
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
    """Reset to the standing posture with the lowest sole point on the ground: the floor, or
    the top of a box of the world under the root (docs/physics.md §5)."""
    top = backend.world.ground_height(0.0, 0.0)
    base = np.array([0.0, 0.0, robot.standing_base_height() + top if top else
                     robot.standing_base_height()])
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
    world = backend.base_world
    for p, r in zip(perturbations, pert_rngs, strict=True):
        world = p.world(world, r, robot)
    backend.set_world(world)  # nothing to do for the base world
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


@gc_paused()
def run_episode(backend: Backend, robot: Robot, controller: Controller, *, duration_s: float,
                seed: int, settle_s: float = 0.5, perturbations: Sequence[Perturbation] = (),
                observers: Sequence[Observer] = ()) -> EpisodeResult:
    """One seeded run on a loaded backend; the same seed gives identical results.

    A diverging engine ends the run: the result has ``diverged`` set (and ``fell``), never
    numbers from a state the engine has lost. The cyclic garbage collector is paused
    meanwhile (:mod:`locoframe.hot_loop`).
    """
    failed = start_episode(backend, robot, controller, seed=seed, settle_s=settle_s,
                           perturbations=perturbations)
    if failed is not None:
        return failed
    start, quat0 = backend.base_pose()
    loop = _StepLoop(backend, robot, controller, perturbations, observers)
    n = round(duration_s / backend.dt)
    diverged = None
    wall, cpu = time.perf_counter(), time.process_time()
    blocks = loop.blocks_apply()
    try:
        if blocks:
            loop.run_blocks(n)
        else:
            loop.run_steps(n)
    except SimulationDivergedError as exc:
        diverged = str(exc)
    if blocks and n:
        loop.leave_controller_at_last_step()
    k, fell_at = loop.k, loop.fell_at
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


#: Controller time whose targets the step loop draws at once for an open-loop controller, s.
BLOCK_S = 1.0


def targets_in_blocks(controller: Controller, observers: Sequence[Any]) -> bool:
    """Whether a run's targets and phases can be drawn many steps at once: the controller
    gives them so (``open_loop_block``, where :func:`~locoframe.controller.draws_blocks`),
    every observer says how many coming steps it has nothing to do (``quiet``), none watches
    the targets (``on_targets``). The step loop's and the open-loop runner's rule."""
    return (draws_blocks(controller) and not any(hasattr(o, "on_targets") for o in observers)
            and all(hasattr(o, "quiet") for o in observers))


class _StepLoop:
    """The per-step path of :func:`run_episode`: a handful of plain calls a step (bound
    methods looked up once; docs/timing.md §3). ``k``: the last step begun; ``fell_at``."""

    def __init__(self, backend: Backend, robot: Robot, controller: Controller,
                 perturbations: Sequence[Perturbation], observers: Sequence[Observer]):
        self.backend, self.controller = backend, controller
        self.perturbations, self.observers = list(perturbations), list(observers)
        sensors = RobotSensors(backend, robot)
        for p in perturbations:
            sensors = p.sensors(sensors)
        self.obs = Observation(sensors)
        self.dt = backend.dt
        self.targets = TargetFilter(robot, self.dt, backend.joint_state()[0])
        self.fallen = FallCheck(robot)
        self.nj = len(robot.joint_names)
        self.target_observers = [o for o in observers if hasattr(o, "on_targets")]
        self._set_targets, self._step, self._base_pose = (backend.set_targets, backend.step,
                                                          backend.base_pose)
        self.k, self.fell_at = 0, None

    def blocks_apply(self) -> bool:
        """Whether the targets can be drawn a block at a time (:meth:`run_blocks`)."""
        return targets_in_blocks(self.controller, self.observers)

    def run_steps(self, n: int) -> None:
        """Steps 0..n-1, each from the controller's ``step``; stops at a fall or when an
        observer has finished."""
        obs, ctrl_step, filt = self.obs, self.controller.step, self.targets
        for k in range(n):
            t = k * self.dt
            obs.advance(t)
            if self._observed_step(k, t, filt(ctrl_step(t, obs))):
                return

    def run_blocks(self, n: int) -> None:
        """Steps 0..n-1 with the targets and phases drawn ``BLOCK_S`` at a time (the same
        bits as ``step`` and ``phase`` one by one, tests/test_open_loop_block.py): the steps
        every observer calls quiet run with no Python but the engine step and the fall check,
        and are handed to the observers in bulk (``skip_quiet``); the others are observed as
        in :meth:`run_steps`, after the controller's ``step`` has set its time."""
        dt, ctrl, observers = self.dt, self.controller, self.observers
        chunk = max(1, round(BLOCK_S / dt))
        tgt = np.empty((min(chunk, n), self.nj))
        for c0 in range(0, n, chunk):
            m = min(chunk, n - c0)
            ts = (c0 + np.arange(m)) * dt
            role, phases = ctrl.open_loop_block(ts)  # type: ignore[attr-defined]
            self.targets.block(role, tgt[:m])
            i = 0
            while i < m:
                q = min((o.quiet(ts[i:], phases[i:]) for o in observers), default=m - i)
                if q:
                    ran = self._plain_steps(c0 + i, tgt[i:i + q])
                    for o in observers:
                        o.skip_quiet(ts[i:i + ran], phases[i:i + ran])
                    if ran < q:
                        return
                    i += q
                    continue
                t = (c0 + i) * dt
                self.obs.advance(t)
                ctrl.step(t, self.obs)  # its time, for the observers; the targets are tgt[i]
                if self._observed_step(c0 + i, t, tgt[i]):
                    return
                i += 1

    def leave_controller_at_last_step(self) -> None:
        """The controller's time as :meth:`run_steps` leaves it (quiet steps skip ``step``)."""
        t = self.k * self.dt
        self.obs.advance(t)
        self.controller.step(t, self.obs)

    def _plain_steps(self, k0: int, rows: np.ndarray) -> int:
        """Unobserved steps from ``k0`` with targets ``rows`` (m, nj); how many ran (fewer
        than m: the robot fell)."""
        be, dt, perturbations = self.backend, self.dt, self.perturbations
        set_targets, step, base_pose, fallen = (self._set_targets, self._step, self._base_pose,
                                                self.fallen)
        for j, q in enumerate(rows):
            self.k = k = k0 + j
            t = k * dt
            set_targets(q)
            for p in perturbations:
                p.apply(t, be)
            step()
            pos, quat = base_pose()
            if fallen(pos, quat):
                self.fell_at = t + dt
                return j + 1
        return len(rows)

    def _observed_step(self, k: int, t: float, q_target: np.ndarray) -> bool:
        """Step ``k`` at time ``t`` with targets ``q_target`` (nj,), every observer called;
        True if the run ended (a fall, or an observer has all it needs)."""
        be, observers = self.backend, self.observers
        self.k = k
        self._set_targets(q_target)
        for o in self.target_observers:
            o.on_targets(t, q_target)
        for p in self.perturbations:
            p.apply(t, be)
        if observers:
            controller = self.controller
            for o in observers:
                o.before_step(t, be, controller)
            self._step()
            for o in observers:
                o.on_step(t, be, controller)
            if any(getattr(o, "finished", False) for o in observers):
                return True  # an observer has all it needs (e.g. check's static window)
        else:
            self._step()
        pos, quat = self._base_pose()
        if self.fallen(pos, quat):
            self.fell_at = t + self.dt
            return True
        return False


def _displacement(start: np.ndarray, quat0: np.ndarray, end: np.ndarray) -> tuple[float, float]:
    """Forward and lateral ground displacement (m) along the initial heading."""
    heading = yaw(quat0)
    d = end[:2] - start[:2]
    c, s = math.cos(heading), math.sin(heading)
    return float(c * d[0] + s * d[1]), float(-s * d[0] + c * d[1])
