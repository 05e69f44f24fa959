"""Poincaré sampling of indicators during a run, and the tidy samples table after it.

The sampler is an episode observer. Before each physics step it feeds the gait phase at the
step's start to a :class:`SectionDetector`; when a section is crossed it asks the backend to
prepare a snapshot, and after the step it measures every indicator on that one snapshot. So the
full state is read only at the sample instants (about 12 per second at 1 Hz).

Each sample also records ``contact_change``: whether the set of feet in contact changed within
±5 steps (docs/physics.md §2.2 excludes such samples from the CoP = ZMP check:
finite-differenced accelerations are unreliable across impacts). The contacts are read only in
that window.

The gait phase comes from the controller (``Controller.phase()``) where it has one, from foot
contacts otherwise (:class:`ContactPhase`). Mid-stance sole positions (sections 0.25 left and
0.75 right) are recorded for the gait reference frame, built after the run.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from locoframe.analysis.gait_frame import GaitFrame
from locoframe.analysis.poincare import SECTIONS, WRAP_DROP, SectionDetector
from locoframe.backend import CONTACTS, Backend
from locoframe.controller import Controller
from locoframe.indicator import Indicator
from locoframe.observer import Needs, Observer
from locoframe.robot import Robot


class ContactPhase:
    """Gait phase from the foot loads, for controllers without a phase of their own.

    λ = F_left / (F_left + F_right) rises through 1/2 when the weight moves onto the left foot
    (s = 0, so that mid left stance is near 0.25) and falls through 1/2 when it moves onto the
    right (s = 0.5); between these events s advances at the rate of the last half-period.
    Contact forces chatter from step to step (a scuffing swing foot), so λ is low-passed
    (``FILTER_S``) and must leave the band [0.4, 0.6] between events.
    """

    BAND = 0.1
    FILTER_S = 0.05

    def __init__(self, backend: Backend, robot: Robot):
        self._feet = [backend.body_index(robot.foot(s).link) for s in ("left", "right")]
        self._side: int | None = None  # 0: weight on the left, 1: on the right
        self._last_event: float | None = None
        self._half = math.nan
        self._share = 0.5
        self._alpha = backend.dt / (self.FILTER_S + backend.dt)

    def update(self, t: float, backend: Backend) -> float:
        """Phase at ``t`` from the contacts of the last step (NaN until two events)."""
        c = backend.contacts()
        left, right = (c.force[c.body == b, 2].sum() for b in self._feet)
        if left + right > 0:
            self._share += self._alpha * (left / (left + right) - self._share)
            share = self._share
            side = 0 if share > 0.5 + self.BAND else 1 if share < 0.5 - self.BAND else None
            if side is not None and side != self._side:
                if self._side is not None and self._last_event is not None:
                    self._half = t - self._last_event
                if self._side is not None:
                    self._last_event = t
                self._side = side
        if self._last_event is None or not math.isfinite(self._half):
            return math.nan
        frac = min((t - self._last_event) / self._half, 0.999)
        return (0.5 * self._side + 0.5 * frac) % 1.0


CONTACT_WINDOW_STEPS = 5


class ContactWindow:
    """Which feet touch the ground, tracked only in ±5-step windows around the samples."""

    def __init__(self, feet: list[int]):
        self._feet = feet
        self._history: list[tuple[int, frozenset[int]]] = []  # (step, bodies in contact)
        self.open_until = -1

    def record(self, step: int, backend: Backend) -> None:
        """Read which feet are in contact after ``step``."""
        self.record_bodies(step, backend.contact_bodies())

    def record_bodies(self, step: int, bodies: frozenset[int]) -> None:
        """Which feet are in contact after ``step``, from the bodies touching the ground then
        (steps recorded in order)."""
        self._history.append((step, bodies & frozenset(self._feet)))  # ~11 per sample

    def changed(self, step: int) -> bool:
        """Did the set change between ``step`` − 5 and ``step`` + 5 (as far as recorded)?

        The history is in step order: the window is found by bisection, not a scan."""
        h = self._history
        lo = bisect.bisect_left(h, step - CONTACT_WINDOW_STEPS, key=lambda e: e[0])
        hi = bisect.bisect_right(h, step + CONTACT_WINDOW_STEPS, key=lambda e: e[0])
        return len({b for _, b in h[lo:hi]}) > 1


class PoincareSampler(Observer):
    """Samples ``indicators`` at the Poincaré sections after ``start_s``. It plans its steps
    from the controller's phase and counts its quiet steps (:class:`~locoframe.observer.Needs`)."""

    needs = Needs(plan=True, phase=True, quiet=True)

    def __init__(self, robot: Robot, backend: Backend, indicators: Sequence[Indicator], *,
                 start_s: float = 5.0, max_cycles: int | None = None,
                 sections: Sequence[float] = SECTIONS):
        self.robot = robot
        self.indicators = list(indicators)
        for ind in self.indicators:
            ind.reset(robot, backend.body_names)
        self.detector = SectionDetector(sections, start_time=start_s)
        self.max_cycles = max_cycles
        self._contact_phase: ContactPhase | None = None
        self._pending: list[tuple[int, float]] = []
        self._first_cycle: int | None = None
        self.rows: list[tuple[float, int, float, str, str, float]] = []
        self.midstance: dict[str, list[tuple[float, np.ndarray]]] = {"left": [], "right": []}
        self._feet = {s: (backend.body_index(robot.foot(s).link), robot.foot(s))
                      for s in ("left", "right")}
        self._window = ContactWindow([b for b, _ in self._feet.values()])
        # a window opens about 6 steps before a section; one for a crossing before start_s
        # (not sampled) is never looked at: none opens before this time
        self._windows_from = start_s - 4 * (CONTACT_WINDOW_STEPS + 1) * backend.dt
        self._step = 0
        self._last_phi = math.nan
        self._sample_steps: list[tuple[int, int, int]] = []  # (step, first row, end row)
        self._awaiting: list[int] = []  # contact-window steps whose contacts are to come

    def _phase(self, backend: Backend, controller: Controller, t: float) -> float:
        s = controller.phase()
        if math.isfinite(s):
            return s
        if self._contact_phase is None:
            self._contact_phase = ContactPhase(backend, self.robot)
        return self._contact_phase.update(t, backend)

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Detect section crossings at the start of the coming step; prepare its snapshot."""
        if self._plan(t, self._phase(backend, controller, t)):
            backend.prepare_snapshot()

    def plan(self, t: float, controller: Controller) -> bool | str | None:
        """``before_step`` without the backend, for the rollout plans (``needs.plan``): True
        if the coming step must run in the step loop (a sample; it then gets
        ``before_step_planned`` and ``on_step``), :data:`CONTACTS` for a step of a contact
        window (only the contacts after it: ``contacts_step``, then ``on_contacts`` once they
        are known; or the step-loop calls), False for neither (``skip_step``), None if the
        phase needs the contacts (no controller phase)."""
        s = controller.phase()
        if not math.isfinite(s):
            return None
        if self._plan(t, s):
            return True
        return CONTACTS if self._step <= self._window.open_until else False

    def contacts_step(self) -> None:
        """A contact-window step that ran without the step loop; its contacts follow in
        :meth:`on_contacts`, before any later step's ``on_step``."""
        self._awaiting.append(self._step)
        self._step += 1

    def on_contacts(self, bodies: frozenset[int]) -> None:
        """The bodies touching the ground after the oldest ``contacts_step`` step."""
        self._window.record_bodies(self._awaiting.pop(0), bodies)

    def before_step_planned(self, backend: Backend) -> None:
        """The backend half of ``before_step`` for a step that ``plan`` sent to the loop."""
        if self._pending:
            backend.prepare_snapshot()

    def skip_step(self) -> None:
        """A planned step that ran without the step loop (no ``on_step``)."""
        self._step += 1

    def quiet(self, ts: np.ndarray, phases: np.ndarray) -> int:
        """How many of the coming steps (times ``ts``, controller phases ``phases``, (m,)) are
        *quiet*: ``plan`` would say False and change nothing but the phase it keeps (no wrap,
        no section reached, no contact window opened or open). Evaluated on the arrays with
        the same operations as ``_plan``; the first step that is not quiet goes through
        ``plan`` itself."""
        det = self.detector
        last_s = det.last_phase
        if last_s is None or self._step <= self._window.open_until:
            return 0
        last = np.concatenate(([last_s], phases[:-1]))
        phi = det.cycles + phases
        rate = phi - np.concatenate(([self._last_phi], phi[:-1]))
        target = det.next_target
        event = ((last - phases > WRAP_DROP) | (target <= phi) | ~np.isfinite(phases)
                 | ((rate > 0) & (target - phi <= (CONTACT_WINDOW_STEPS + 1) * rate)
                    & (ts >= self._windows_from)))
        hits = np.flatnonzero(event)
        return int(hits[0]) if hits.size else len(phases)

    def skip_quiet(self, ts: np.ndarray, phases: np.ndarray) -> None:
        """Apply ``len(phases)`` quiet steps (see :meth:`quiet`): each a ``plan`` that said
        False, then ``skip_step``."""
        det = self.detector
        det.skip(float(phases[-1]))
        self._last_phi = det.unwrapped_phase
        self._pending = []
        self._step += len(phases)

    def _plan(self, t: float, s: float) -> bool:
        """Feed phase ``s`` at ``t``; True if a section is sampled in the coming step."""
        crossed = self.detector.update(t, s)
        phi = self.detector.unwrapped_phase
        rate = phi - self._last_phi
        self._last_phi = phi
        ahead = self.detector.next_target - phi
        if rate > 0 and ahead <= (CONTACT_WINDOW_STEPS + 1) * rate and t >= self._windows_from:
            self._window.open_until = self._step + 2 * CONTACT_WINDOW_STEPS + 2
        if crossed and self._first_cycle is None:
            self._first_cycle = crossed[0][0]
        if self.max_cycles is not None and self._first_cycle is not None:
            crossed = [c for c in crossed if c[0] - self._first_cycle < self.max_cycles]
        self._pending = crossed
        return bool(crossed)

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """Measure every indicator on the prepared snapshot; track contacts near samples."""
        step = self._step
        self._step += 1
        if step <= self._window.open_until:
            self._window.record(step, backend)
        if not self._pending:
            return
        snap = backend.snapshot()
        state = controller.state()
        first = len(self.rows)
        for cycle, section in self._pending:
            for ind in self.indicators:
                values = np.asarray(ind.measure(snap, self.robot, state), float)
                for comp, v in zip(ind.components, values, strict=True):
                    self.rows.append((t, cycle, section, ind.name, comp, float(v)))
            for side, s_mid in (("left", 0.25), ("right", 0.75)):
                if abs(section - s_mid) < 1e-9:
                    body, foot = self._feet[side]
                    center = snap.link_pos[body] + snap.link_rot[body] @ np.asarray(
                        foot.sole_center)
                    self.midstance[side].append((t, center[:2].copy()))
        self._pending = []
        self._sample_steps.append((step, first, len(self.rows)))

    def gait_frame(self) -> GaitFrame | None:
        """The gait reference frame from the recorded mid-stance soles (None if too few)."""
        left, right = self.midstance["left"], self.midstance["right"]
        if len(left) < 2 or len(right) < 2:
            return None
        return GaitFrame.from_midstance(np.array([t for t, _ in left]),
                                        np.array([p for _, p in left]),
                                        np.array([t for t, _ in right]),
                                        np.array([p for _, p in right]))

    def table(self, run: int = 0) -> pd.DataFrame:
        """Tidy samples: run, time, cycle, section, indicator, component, value, world_value,
        contact_change. ``time`` is controller time (s since the controller started).

        ``value`` of a position indicator's x and y is in the gait frame (NaN outside the span
        of the mid-stance records); ``world_value`` keeps the world-frame number.
        """
        df = pd.DataFrame(self.rows, columns=["time", "cycle", "section", "indicator",
                                              "component", "world_value"])
        df.insert(0, "run", run)
        df["value"] = df["world_value"]
        flags = np.zeros(len(df), bool)
        for step, a, b in self._sample_steps:
            flags[a:b] = self._window.changed(step)
        df["contact_change"] = flags
        frame = self.gait_frame()
        ind, comp = df["indicator"].to_numpy(), df["component"].to_numpy()
        world, times = df["world_value"].to_numpy(), df["time"].to_numpy()
        value = world.copy()
        for name in {i.name for i in self.indicators if i.position}:
            # one x row and one y row per measurement, appended together (on_step)
            xs = np.flatnonzero((ind == name) & (comp == "x"))
            ys = np.flatnonzero((ind == name) & (comp == "y"))
            if frame is None or not xs.size:
                value[xs] = value[ys] = np.nan
                continue
            local = frame.transform(times[xs], np.column_stack([world[xs], world[ys]]))
            value[xs], value[ys] = local[:, 0], local[:, 1]
        df["value"] = value
        return df


def describe_indicators(indicators: Sequence[Indicator]) -> list[dict[str, Any]]:
    """Name, components and observability of each indicator (recorded in run.json)."""
    return [{"name": i.name, "components": list(i.components), "observable": i.observable,
             "position": i.position} for i in indicators]
