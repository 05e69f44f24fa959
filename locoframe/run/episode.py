"""The episode: settle standing, step a controller with perturbations, detect the fall.

:class:`Episode` holds one run on a loaded backend and steps it in Python: the ``step`` plan
(:meth:`Episode.steps`) and the ``blocks`` plan (:meth:`Episode.blocks`) of
:mod:`locoframe.run.plan`. A caller that decides the targets itself step by step (the
Gymnasium env) drives an episode through :meth:`Episode.start` and :meth:`Episode.steps`;
everything else runs whole episodes through :func:`locoframe.run.run`.

The per-step path is a handful of plain calls (bound methods looked up once; docs/timing.md
§3) and reads only the joint state and the root pose; observers that need a full snapshot ask
the backend for it at the steps they choose.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from locoframe.backend import Backend
from locoframe.controller import Controller, Observation
from locoframe.errors import SimulationDivergedError
from locoframe.observer import needs_of
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.rotations import yaw
from locoframe.run.plan import RunPlan
from locoframe.sensors import RobotSensors
from locoframe.servo import TargetFilter

IDENTITY_QUAT = np.array([1.0, 0.0, 0.0, 0.0])
#: Controller time whose targets the block plans draw at once, s.
BLOCK_S = 1.0


@dataclass
class EpisodeResult:
    """Outcome of one run; distances are of the root link origin from controller start.
    ``plan``: how it stepped (:func:`locoframe.run.plan_run`)."""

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
    plan: RunPlan | None = None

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


def displacement(start: np.ndarray, quat0: np.ndarray, end: np.ndarray) -> tuple[float, float]:
    """Forward and lateral ground displacement (m) along the initial heading."""
    heading = yaw(quat0)
    d = end[:2] - start[:2]
    c, s = math.cos(heading), math.sin(heading)
    return float(c * d[0] + s * d[1]), float(-s * d[0] + c * d[1])


def failed_settle(exc: SimulationDivergedError) -> EpisodeResult:
    """The result of a run whose engine diverged before the controller started."""
    return EpisodeResult(0.0, True, 0.0, math.nan, math.nan, 0, 0.0, diverged=str(exc))


def start(backend: Backend, robot: Robot, controller: Controller, *, seed: int,
          settle_s: float, perturbations: Sequence[Perturbation],
          settle: Callable[[Backend, np.ndarray, float], None] = hold) -> EpisodeResult | None:
    """Everything before a run's first step: the seeded streams (``rng.spawn``: controller,
    then one per perturbation), the world, standing and settling (``settle``: :func:`hold`, or
    what steps the engine exactly as it does), the controller's and perturbations' resets.
    Returns a failed result if the engine diverged while settling, else None."""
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
        return failed_settle(exc)
    q0 = robot.sign * backend.joint_state()[0]
    controller.reset(robot, ctrl_rng, dt=backend.dt, q0=q0)
    for p, r in zip(perturbations, pert_rngs, strict=True):
        p.reset(r, backend, robot)
    return None


class Episode:
    """One run stepped in Python. After :meth:`start`: ``k`` the next step to take,
    ``fell_at`` (the fall time, or None), ``diverged`` (the engine's report, or None),
    ``ended`` (a fall, a divergence or a finished observer)."""

    def __init__(self, backend: Backend, robot: Robot, controller: Controller, *,
                 perturbations: Sequence[Perturbation] = (), observers: Sequence[Any] = ()):
        self.backend, self.robot, self.controller = backend, robot, controller
        self.perturbations, self.observers = list(perturbations), list(observers)
        self.dt = backend.dt
        self.k, self.fell_at, self.diverged, self.ended = 0, None, None, False

    def start(self, *, seed: int, settle_s: float) -> EpisodeResult | None:
        """Seed, stand, settle and reset (:func:`start`), then the step path's parts: the
        sensors the controller reads, the target filter. A failed result if the engine
        diverged while settling, else None."""
        be, robot = self.backend, self.robot
        failed = start(be, robot, self.controller, seed=seed, settle_s=settle_s,
                       perturbations=self.perturbations)
        if failed is not None:
            return failed
        sensors = RobotSensors(be, robot)
        for p in self.perturbations:
            sensors = p.sensors(sensors)
        self.obs = Observation(sensors)
        self.targets = TargetFilter(robot, self.dt, be.joint_state()[0])
        self.fallen = FallCheck(robot)
        self.nj = len(robot.joint_names)
        self.target_observers = [o for o in self.observers if needs_of(o).targets]
        self.finishing = [o for o in self.observers if needs_of(o).finishes]
        self._set_targets, self._step, self._base_pose = (be.set_targets, be.step,
                                                          be.base_pose_view)
        self.start_pose = be.base_pose()
        return None

    def steps(self, n: int) -> int:
        """Up to ``n`` steps from ``k``, each from the controller's ``step`` (the ``step``
        plan); stops when the run ends. How many ran."""
        obs, filt, dt, k0 = self.obs, self.targets, self.dt, self.k
        step_filtered = self.controller.step_filtered
        try:
            for k in range(k0, k0 + n):
                t = k * dt
                obs.advance(t)
                if self._observed_step(k, t, step_filtered(t, obs, filt)):
                    break
        except SimulationDivergedError as exc:
            self._diverged(exc)
        return self.k - k0

    def step_with(self, k: int, t: float, role_targets: np.ndarray) -> bool:
        """Step ``k`` at time ``t`` from the controller's targets ``role_targets`` (n,), given
        by the caller (a batch's lockstep; the observation advanced to ``t`` first); True if
        the run ended. A divergence propagates."""
        return self._observed_step(k, t, self.targets(role_targets))

    def blocks(self, n: int) -> None:
        """Steps 0..n-1 with the targets and phases drawn ``BLOCK_S`` at a time (the
        ``blocks`` plan; the same bits as :meth:`steps`): the steps every observer calls quiet
        run with no Python but the engine step and the fall check, and are handed to the
        observers in bulk (``skip_quiet``); the others are observed as in :meth:`steps`, after
        the controller's ``step`` has set its time. The controller is left at the last step's
        time, as :meth:`steps` leaves it."""
        try:
            self._blocks(n)
        except SimulationDivergedError as exc:
            self._diverged(exc)
        if n:
            t = (self.k - 1) * self.dt
            self.obs.advance(t)
            self.controller.step(t, self.obs)

    def _blocks(self, n: int) -> None:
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

    def _plain_steps(self, k0: int, rows: np.ndarray) -> int:
        """Unobserved steps from ``k0`` with targets ``rows`` (m, nj); how many ran (fewer
        than m: the robot fell)."""
        be, dt, perturbations = self.backend, self.dt, self.perturbations
        set_targets, step, base_pose, fallen = (self._set_targets, self._step, self._base_pose,
                                                self.fallen)
        for j, q in enumerate(rows):
            k = k0 + j
            self.k = k + 1
            t = k * dt
            set_targets(q)
            for p in perturbations:
                p.apply(t, be)
            step()
            pos, quat = base_pose()
            if fallen(pos, quat):
                self.fell_at, self.ended = t + dt, True
                return j + 1
        return len(rows)

    def _observed_step(self, k: int, t: float, q_target: np.ndarray) -> bool:
        """Step ``k`` at time ``t`` with targets ``q_target`` (nj,), every observer called;
        True if the run ended (a fall, or an observer has all it needs)."""
        be, observers = self.backend, self.observers
        self.k = k + 1  # begun: a divergence counts it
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
            if any(o.finished for o in self.finishing):
                self.ended = True  # an observer has all it needs (e.g. check's static window)
                return True
        else:
            self._step()
        pos, quat = self._base_pose()
        if self.fallen(pos, quat):
            self.fell_at, self.ended = t + self.dt, True
            return True
        return False

    def _diverged(self, exc: SimulationDivergedError) -> None:
        self.diverged, self.ended = str(exc), True

    def result(self, n: int, *, wall: float, cpu: float, plan: RunPlan | None = None
               ) -> EpisodeResult:
        """The result of a run of ``n`` planned steps that has stopped at ``k``."""
        be, dt, diverged = self.backend, self.dt, self.diverged
        k = self.k - 1 if n else 0  # the last step begun
        steps = k + 1 if n else 0
        forward, lateral = displacement(*self.start_pose, be.base_pose()[0])
        if diverged:
            forward = lateral = math.nan
        return EpisodeResult(
            sim_time_s=steps * dt, fell=self.fell_at is not None or diverged is not None,
            fall_time_s=self.fell_at if not diverged else (k * dt), forward_m=forward,
            lateral_m=lateral, steps=steps, wall_time_s=wall, diverged=diverged,
            cpu_time_s=cpu, perturbation_log=[e for p in self.perturbations for e in p.log()],
            plan=plan)
