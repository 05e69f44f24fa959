"""Open-loop runs with no Python in the physics step: :func:`run_open_loop`.

When the controller never reads the observation (``Controller.open_loop``, e.g. the sine gait)
and the perturbations only push at body COMs on a schedule drawn from the run's seed (e.g.
:class:`~locoframe.perturbations.push.RandomPush`), every input of a run is known before its
physics. :func:`run_open_loop` then computes the servo targets (through the same
:class:`~locoframe.servo.TargetFilter`) and the pushes for ``chunk_s`` of controller time, hands
the chunk to the backend's :meth:`~locoframe.backend.Backend.open_loop_rollout` (MuJoCo:
``mujoco.rollout``), and finds the fall in the returned root poses.

The result equals :func:`~locoframe.experiments.episode.run_episode`'s for the same arguments,
field by field and bit for bit (``wall_time_s`` aside): the same seeding, settle, target
sequence, fall rule, displacement, perturbation log and divergence report.

Past the fall. A run that falls stops at the end of the chunk it fell in, so afterwards the
engine, the controller and the perturbation objects are up to one chunk past the fall step
(``run_episode`` leaves them at it). The result is not: its numbers are those of the fall step,
and its perturbation log is that of a replay of the perturbations up to it.

    res = run_open_loop(backend, robot, controller, duration_s=10.0, seed=0)
    if res is None:  # not open loop here: the step loop
        res = run_episode(backend, robot, controller, duration_s=10.0, seed=0)
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from locoframe.backend import Backend
from locoframe.controller import Controller, Observation
from locoframe.errors import LocoframeError, SimulationDivergedError
from locoframe.experiments.episode import (
    EpisodeResult,
    FallCheck,
    _displacement,
    start_episode,
)
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.servo import TargetFilter


def run_open_loop(backend: Backend, robot: Robot, controller: Controller, *,
                  duration_s: float, seed: int, settle_s: float = 0.5,
                  perturbations: Sequence[Perturbation] = (),
                  chunk_s: float = 1.0) -> EpisodeResult | None:
    """``run_episode`` for open-loop runs, chunk by chunk through ``open_loop_rollout``.

    None when not applicable: the controller is not ``open_loop``, the backend has no
    ``open_loop_rollout``, or a perturbation does more than push at a COM (``apply_force``
    with a point, or any other use of the backend in ``apply``). None can come after the
    engine has been stepped (a perturbation found unsupported in a later chunk); the caller
    then runs ``run_episode``, which starts the run anew.
    """
    if not controller.open_loop:
        return None
    nj, nb = len(robot.joint_names), len(backend.body_names)
    if backend.open_loop_rollout(np.empty((0, nj)), np.empty((0, nb, 3))) is None:
        return None
    failed = start_episode(backend, robot, controller, seed=seed, settle_s=settle_s,
                           perturbations=perturbations)
    if failed is not None:
        return failed
    dt = backend.dt
    start, quat0 = backend.base_pose()
    obs = Observation(_NoSensors())
    targets = TargetFilter(robot, dt, backend.joint_state()[0])
    recorder = _ForceRecorder(backend, nb)
    fallen = FallCheck(robot)
    memo = {id(backend): backend, id(robot): robot}  # perturbations may hold these: not copied
    n = round(duration_s / dt)
    chunk = max(1, round(chunk_s / dt))
    fell_at, diverged, k, end = None, None, 0, None
    log_from: tuple[list[Perturbation], int] | None = None  # replay (copies, first step)
    wall, cpu = time.perf_counter(), time.process_time()
    for c0 in range(0, n, chunk):
        m = min(chunk, n - c0)
        try:
            saved = copy.deepcopy(list(perturbations), memo)
        except Exception:  # a perturbation that cannot be copied: not here
            return None
        tgt, frc = np.empty((m, nj)), np.zeros((m, nb, 3))
        for i in range(m):
            t = (c0 + i) * dt
            obs.advance(t)
            tgt[i] = targets(controller.step(t, obs))
            if not recorder.draw(perturbations, t, frc[i]):
                return None
        try:
            out = backend.open_loop_rollout(tgt, frc)
        except SimulationDivergedError as exc:
            i = exc.step  # type: ignore[attr-defined] - set by open_loop_rollout
            j = _first_fall(fallen, exc.base_pos, exc.base_quat)  # type: ignore[attr-defined]
            if j is None:
                k, diverged = c0 + i, str(exc)
            else:
                k, fell_at, end = c0 + j, (c0 + j) * dt + dt, exc.base_pos[j]  # type: ignore
            log_from = (saved, c0)
            break
        if out is None:
            return None
        pos, quat = out
        j = _first_fall(fallen, pos, quat)
        if j is not None:
            k, fell_at, end = c0 + j, (c0 + j) * dt + dt, pos[j]
            log_from = (saved, c0) if j < m - 1 else None
            break
        k, end = c0 + m - 1, pos[-1]
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    if log_from is None:
        log = [e for p in perturbations for e in p.log()]
    else:  # the perturbations ran on to the chunk's end: replay copies up to step k
        copies, c0 = log_from
        for step in range(c0, k + 1):
            recorder.draw(copies, step * dt, np.zeros((nb, 3)))
        log = [e for p in copies for e in p.log()]
    steps = k + 1 if n else 0
    if diverged:
        forward = lateral = math.nan
    else:
        forward, lateral = _displacement(start, quat0,
                                         backend.base_pose()[0] if end is None else end)
    return EpisodeResult(
        sim_time_s=steps * dt, fell=fell_at is not None or diverged is not None,
        fall_time_s=fell_at if not diverged else (k * dt), forward_m=forward,
        lateral_m=lateral, steps=steps, wall_time_s=wall, diverged=diverged, cpu_time_s=cpu,
        perturbation_log=log)


def _first_fall(fallen: FallCheck, pos: np.ndarray, quat: np.ndarray) -> int | None:
    """Index of the first pose (n, 3), (n, 4) that has fallen, or None.

    A vectorised screen (the criterion with a margin) picks the poses that may have fallen;
    the step loop's own check decides on those, so the answer is exactly the step loop's.
    """
    x, y = quat[:, 1], quat[:, 2]
    near = (pos[:, 2] < fallen.min_height + 1e-9) | (
        1.0 - 2.0 * (x * x + y * y) < fallen.min_cos_tilt + 1e-9) | ~np.isfinite(pos[:, 2])
    for j in np.flatnonzero(near):
        if fallen(pos[j], quat[j]):
            return int(j)
    return None


class _NoSensors:
    """The sensors an open-loop controller gets: reading any is an error."""

    def __getattr__(self, name: str) -> Any:
        raise LocoframeError(f"a controller declared open_loop read the observation ({name})")


class _ForceRecorder:
    """Stands in for the backend in ``Perturbation.apply``: sums the COM forces of one step."""

    def __init__(self, backend: Backend, nb: int):
        self._backend = backend
        self._row = np.zeros((nb, 3))
        self._ok = True

    def body_index(self, name: str) -> int:
        """The backend's index of link ``name``."""
        return self._backend.body_index(name)

    def apply_force(self, body: int, force: np.ndarray, point: np.ndarray | None = None) -> None:
        """Add ``force`` at the COM of ``body``; a force at a point is not supported."""
        if point is not None:
            self._ok = False
            return
        self._row[body] += force

    def draw(self, perturbations: Sequence[Perturbation], t: float, row: np.ndarray) -> bool:
        """Apply every perturbation at time ``t`` into ``row`` (nb, 3); False: unsupported."""
        self._row = row
        try:
            for p in perturbations:
                p.apply(t, self)  # type: ignore[arg-type] - the subset of Backend it may use
        except AttributeError:  # it used more of the backend than pushes
            return False
        return self._ok
