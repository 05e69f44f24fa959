"""The rollout plans: the engine's own rollout between the steps the observers need.

When the controller is ``open_loop`` and every perturbation's forces are drawn ahead
(``Perturbation.ahead``), every input of a run is known before its physics. :func:`rollout_run`
then computes the servo targets (through the same :class:`~locoframe.servo.TargetFilter`) and
the pushes for ``chunk_s`` of controller time, hands the chunk to the backend's
:meth:`~locoframe.backend.Backend.open_loop_rollout` (MuJoCo: ``mujoco.rollout``), and finds the
fall in the returned root poses. The observers plan each step (``Needs.plan``): the steps they
need run in the step loop, the rest in the rollout.

The result equals the ``step`` plan's for the same arguments, field by field and bit for bit
(``wall_time_s`` aside): the same seeding, settle, target sequence, fall rule, displacement,
perturbation log and divergence report (tests/test_run_plans.py).

Past the fall. A run that falls stops at the end of the chunk it fell in, so afterwards the
engine, the controller and the perturbation objects are up to one chunk past the fall step
(the step plan leaves them at it). The result is not: its numbers are those of the fall step,
and its perturbation log is that of a replay of the perturbations up to it.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from locoframe.backend import CONTACTS, Backend
from locoframe.controller import Controller, Observation
from locoframe.errors import LocoframeError, SimulationDivergedError
from locoframe.observer import needs_of
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.run.episode import EpisodeResult, FallCheck, displacement, start
from locoframe.run.plan import RunPlan
from locoframe.servo import TargetFilter


def rollout_run(backend: Backend, robot: Robot, controller: Controller, plan: RunPlan, *,
                duration_s: float, seed: int, settle_s: float,
                perturbations: Sequence[Perturbation], observers: Sequence[Any],
                chunk_s: float = 1.0) -> EpisodeResult:
    """One run on the ``rollout`` or ``rollout-blocks`` plan (``plan``), chunk by chunk
    through ``open_loop_rollout``; settled through the rollout as well (the same steps as
    :func:`~locoframe.run.episode.hold`)."""
    failed = start(backend, robot, controller, seed=seed, settle_s=settle_s,
                   perturbations=perturbations, settle=_hold_rollout)
    if failed is not None:
        failed.plan = plan
        return failed
    dt = backend.dt
    nb = len(backend.body_names)
    start_pos, quat0 = backend.base_pose()
    run = _Segments(backend, robot, observers)
    obs = Observation(_NoSensors())
    targets = TargetFilter(robot, dt, backend.joint_state()[0])
    recorder = _ForceRecorder(backend, nb)
    target_observers = [o for o in observers if needs_of(o).targets]
    memo = {id(backend): backend, id(robot): robot}  # perturbations may hold these: not copied
    n = round(duration_s / dt)
    chunk = max(1, round(chunk_s / dt))
    wall, cpu = time.perf_counter(), time.process_time()
    for c0 in range(0, n, chunk):
        m = min(chunk, n - c0)
        run.begin_chunk(c0, m, copy.deepcopy(list(perturbations), memo))
        if plan.blocks:
            if _block_chunk(run, c0, m, dt, controller, obs, targets, perturbations,
                            observers):
                break
            continue
        for i in range(m):
            t = (c0 + i) * dt
            obs.advance(t)
            q = run.tgt[i]
            q[:] = targets(controller.step(t, obs))
            for o in target_observers:
                o.on_targets(t, q)
            recorder.draw(perturbations, t, run.frc[i])
            if run.planned(i, t, controller, [_plan(o, t, controller) for o in observers]):
                break
        else:
            if run.rollout(m):
                break
        if run.ended:
            break
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    k, fell_at, end, diverged = run.k, run.fell_at, run.end, run.diverged
    if plan.blocks and n:  # the controller's time as the step plan leaves it
        obs.advance(k * dt)
        controller.step(k * dt, obs)
    if run.log_from is None:
        log = [e for p in perturbations for e in p.log()]
    else:  # the perturbations ran on past step k: replay copies up to it
        copies, c0 = run.log_from
        for step in range(c0, k + 1):
            recorder.draw(copies, step * dt, np.zeros((nb, 3)))
        log = [e for p in copies for e in p.log()]
    steps = k + 1 if n else 0
    if diverged:
        forward = lateral = math.nan
    else:
        forward, lateral = displacement(start_pos, quat0,
                                        backend.base_pose()[0] if end is None else end)
    return EpisodeResult(
        sim_time_s=steps * dt, fell=fell_at is not None or diverged is not None,
        fall_time_s=fell_at if not diverged else (k * dt), forward_m=forward,
        lateral_m=lateral, steps=steps, wall_time_s=wall, diverged=diverged, cpu_time_s=cpu,
        perturbation_log=log, plan=plan)


def _plan(observer: Any, t: float, controller: Controller) -> bool | str:
    """An observer's plan of the coming step; one that cannot answer broke its declaration."""
    want = observer.plan(t, controller)
    if want is None:
        raise LocoframeError(f"observer {type(observer).__name__} declares needs.plan but "
                             f"could not plan the step at t = {t} s")
    return want


def _hold_rollout(backend: Backend, q_target: np.ndarray, seconds: float) -> None:
    """:func:`~locoframe.run.episode.hold` through ``open_loop_rollout``: the same
    steps, bit for bit (and the same settle for every run of a sweep: reused, rollout_memo)."""
    n = round(seconds / backend.dt)
    backend.open_loop_rollout(np.tile(np.asarray(q_target, float), (n, 1)),
                              np.zeros((n, len(backend.body_names), 3)))


def _block_chunk(run: _Segments, c0: int, m: int, dt: float, controller: Controller,
                 obs: Observation, targets: TargetFilter, perturbations: Sequence[Perturbation],
                 observers: Sequence[Any]) -> bool:
    """One chunk with its inputs drawn as arrays: the controller's targets through the filter,
    the pushes, then the steps, quiet stretches skipped in bulk and the others planned one by
    one as in the step-by-step chunk (same values, same order of every draw); True if the run
    ended."""
    ts = (c0 + np.arange(m)) * dt
    role, phases = controller.open_loop_block(ts)  # type: ignore[attr-defined]
    targets.block(role, run.tgt)
    for p in perturbations:
        if p.ahead == "blocks":
            p.apply_block(ts, run.frc)  # type: ignore[attr-defined] - declared
    i = 0
    while i < m:
        q = min((o.quiet(ts[i:], phases[i:]) for o in observers), default=m - i)
        if q:
            for o in observers:
                o.skip_quiet(ts[i:i + q], phases[i:i + q])
            i += q
            continue
        t = (c0 + i) * dt
        obs.advance(t)
        controller.step(t, obs)  # its time for plan and on_step; the targets are run.tgt[i]
        if run.planned(i, t, controller, [_plan(o, t, controller) for o in observers]):
            return True
        i += 1
    return run.rollout(m)


class _Segments:
    """The steps of one chunk, run as rollout stretches and step-loop steps, in order.

    ``tgt`` (m, nj) and ``frc`` (m, nb, 3) hold the chunk's inputs as they are drawn; steps
    ``[done, i)`` are drawn and not yet run. The outcome (``k``: last step run, ``fell_at``,
    ``diverged``, ``end``: last root position, ``log_from``) follows the step plan's rules.
    """

    def __init__(self, backend: Backend, robot: Robot, observers: Sequence[Any]):
        self.backend, self.observers = backend, list(observers)
        self.fallen = FallCheck(robot)
        self.nj, self.nb = len(robot.joint_names), len(backend.body_names)
        self.k, self.fell_at, self.end = 0, None, None
        self.diverged: str | None = None
        self.log_from: tuple[list[Perturbation], int] | None = None
        self.ended = False

    def begin_chunk(self, c0: int, m: int, saved: list[Perturbation]) -> None:
        """A new chunk of ``m`` steps from global step ``c0``; ``saved``: the perturbations
        as they were before it (to replay their log if the run stops inside it)."""
        self.c0, self.m, self.saved, self.done = c0, m, saved, 0
        self.tgt, self.frc = np.empty((m, self.nj)), np.zeros((m, self.nb, 3))
        self.asked: list[tuple[int, Any]] = []  # (chunk step, observer) awaiting contacts

    def _stop(self, i: int) -> bool:
        """The run ended at chunk step ``i``. The perturbations may have been drawn past it,
        so their log is replayed from the chunk's start (exact whether or not they were)."""
        self.k, self.ended = self.c0 + i, True
        self.log_from = (self.saved, self.c0)
        return True

    def planned(self, i: int, t: float, controller: Controller, wants: list) -> bool:
        """Chunk step ``i`` as the observers planned it (``wants``: their ``plan`` answers):
        the step loop if one said True (every observer that said anything then gets the
        step-loop calls), else left to the rollout, with the contacts after it asked for
        those that said :data:`CONTACTS`; True if the run ended."""
        loop = any(w is True for w in wants)
        for o, w in zip(self.observers, wants, strict=True):
            if not w:
                o.skip_step()
            elif w == CONTACTS and not loop:
                o.contacts_step()
                self.asked.append((i, o))
        return loop and (self.rollout(i) or self.loop_step(i, t, controller, wants))

    def rollout(self, b: int) -> bool:
        """Run the drawn steps ``[done, b)`` through the rollout, handing the asked contacts
        to their observers (up to the fall); True if the run ended."""
        a, self.done = self.done, b
        asked, self.asked = self.asked, []
        if a == b:
            return False
        ask = {} if not asked else {"contacts_after": np.array([i - a for i, _ in asked])}
        try:
            out = self.backend.open_loop_rollout(self.tgt[a:b], self.frc[a:b], **ask)
        except SimulationDivergedError as exc:
            i = exc.step  # type: ignore[attr-defined] - set by open_loop_rollout
            j = _first_fall(self.fallen, exc.base_pos, exc.base_quat)  # type: ignore
            if j is None:
                self.diverged = str(exc)
                return self._stop(a + i)
            return self._fell(a + j, exc.base_pos[j])  # type: ignore[attr-defined]
        if out is None:
            raise LocoframeError(f"backend {self.backend.name!r} declined a rollout it "
                                 "offered")
        pos, quat = out[0], out[1]
        j = _first_fall(self.fallen, pos, quat)
        for (i, o), bodies in zip(asked, out[2] if asked else (), strict=True):
            if j is None or i - a <= j:  # the step loop's on_step comes before its fall check
                o.on_contacts(bodies)
        if j is not None:
            return self._fell(a + j, pos[j])
        self.k, self.end = self.c0 + b - 1, pos[-1]
        return False

    def loop_step(self, i: int, t: float, controller: Controller, wants: list) -> bool:
        """Run chunk step ``i`` in the step loop, observed; True if the run ended."""
        be = self.backend
        self.done = i + 1
        be.set_targets(self.tgt[i])
        for b in np.flatnonzero(self.frc[i].any(axis=1)):
            be.apply_force(int(b), self.frc[i, b])
        watching = [o for o, w in zip(self.observers, wants, strict=True) if w]
        for o in watching:
            o.before_step_planned(be)
        try:
            be.step()
        except SimulationDivergedError as exc:
            self.diverged = str(exc)
            return self._stop(i)
        for o in watching:
            o.on_step(t, be, controller)
        pos, quat = be.base_pose()
        self.k, self.end = self.c0 + i, pos
        if any(o.finished for o in self.observers if needs_of(o).finishes):
            return self._stop(i)
        if self.fallen(pos, quat):
            return self._fell(i, pos)
        return False

    def _fell(self, i: int, pos: np.ndarray) -> bool:
        """The root pose after chunk step ``i`` (position ``pos``) has fallen."""
        dt = self.backend.dt
        self.fell_at, self.end = (self.c0 + i) * dt + dt, pos  # the step plan's t + dt
        return self._stop(i)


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

    def draw(self, perturbations: Sequence[Perturbation], t: float, row: np.ndarray) -> None:
        """Apply every perturbation at time ``t`` into ``row`` (nb, 3); one that uses more of
        the backend than COM forces broke its declaration (``ahead``)."""
        self._row = row
        for p in perturbations:
            try:
                p.apply(t, self)  # type: ignore[arg-type] - the subset of Backend it may use
            except AttributeError as exc:
                self._ok = False
                used = exc.name
            else:
                used = "apply_force with a point"
            if not self._ok:
                raise LocoframeError(f"perturbation {p.name!r} declares ahead={p.ahead!r} but "
                                     f"its apply used {used} of the backend")
