"""A batch of worlds: N independent runs (one backend each, their own seeds, perturbations,
observers and controller state) advanced together, :func:`run_batch`.

Each world is planned alone (:func:`~locoframe.run.plan_run`). Worlds whose plan is faster
than ``step`` (the engine's rollout, block-drawn targets) run one after the other, as
:func:`~locoframe.run.run` runs them. The worlds on the ``step`` plan (closed-loop controllers)
advance in lockstep, one physics step of every world at a time; at each step the controllers
of one class give their targets in one call, ``type(c).step_batch(controllers, t,
observations)`` (:meth:`locoframe.controller.Controller.step_batch`: the per-world ``step``
calls, unless the class shares the work across worlds). Each world's run is the one
:func:`~locoframe.run.run` gives it, bit for bit (tests/test_run_plans.py).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.errors import ConfigError, SimulationDivergedError
from locoframe.hot_loop import gc_paused
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.run.entry import run
from locoframe.run.episode import Episode, EpisodeResult
from locoframe.run.plan import plan_run


@dataclass
class WorldRun:
    """One world of a batch: its loaded backend and robot, controller, seed, perturbations and
    observers (none shared with another world)."""

    backend: Backend
    robot: Robot
    controller: Controller
    seed: int
    perturbations: Sequence[Perturbation] = field(default_factory=tuple)
    observers: Sequence[Any] = field(default_factory=tuple)


@gc_paused()
def run_batch(worlds: Sequence[WorldRun], *, duration_s: float, settle_s: float = 0.5
              ) -> list[EpisodeResult]:
    """Every world's run, in the order given (see the module docstring)."""
    if len({id(w.backend) for w in worlds}) < len(worlds):
        raise ConfigError("the worlds of a batch share a backend; allowed: one each",
                          field="worlds")
    plans = [plan_run(w.backend, w.controller, perturbations=w.perturbations,
                      observers=w.observers) for w in worlds]
    out: list[EpisodeResult | None] = [None] * len(worlds)
    stepped = [i for i, p in enumerate(plans) if p.stepping == "step"]
    for i, (w, p) in enumerate(zip(worlds, plans, strict=True)):
        if p.stepping != "step":
            out[i] = run(w.backend, w.robot, w.controller, duration_s=duration_s, seed=w.seed,
                         settle_s=settle_s, perturbations=w.perturbations,
                         observers=w.observers, stepping=p.stepping)
    episodes = {}
    for i in stepped:
        w = worlds[i]
        ep = Episode(w.backend, w.robot, w.controller, perturbations=w.perturbations,
                     observers=w.observers)
        failed = ep.start(seed=w.seed, settle_s=settle_s)
        if failed is not None:
            failed.plan = plans[i]
            out[i] = failed
        else:
            episodes[i] = ep
    dts = {ep.dt for ep in episodes.values()}
    if len(dts) > 1:
        raise ConfigError(f"the worlds stepped together have physics steps {sorted(dts)} s; "
                          "allowed: one", field="timestep")
    if episodes:
        wall, cpu = time.perf_counter(), time.process_time()
        n = round(duration_s / dts.pop())
        _lockstep(list(episodes.values()), n)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        for i, ep in episodes.items():  # the batch's clock, shared by its worlds
            out[i] = ep.result(n, wall=wall, cpu=cpu, plan=plans[i])
    return [r for r in out if r is not None]


def _lockstep(episodes: list[Episode], n: int) -> None:
    """Steps 0..n-1 of every episode, one step of each at a time, until each has ended."""
    live = episodes
    dt = live[0].dt if live else 0.0
    for k in range(n):
        live = [ep for ep in live if not ep.ended]
        if not live:
            return
        t = k * dt
        for ep in live:
            ep.obs.advance(t)
        groups: dict[type, list[Episode]] = {}
        for ep in live:
            groups.setdefault(type(ep.controller), []).append(ep)
        for cls, eps in groups.items():
            rows = cls.step_batch([ep.controller for ep in eps], t, [ep.obs for ep in eps])
            for ep, row in zip(eps, rows, strict=True):
                try:
                    ep.step_with(k, t, row)
                except SimulationDivergedError as exc:
                    ep.diverged, ep.ended = str(exc), True
