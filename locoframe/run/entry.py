"""The entry point of a run, :func:`run` (re-exported by :mod:`locoframe.run`)."""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.hot_loop import gc_paused
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.run.episode import Episode, EpisodeResult
from locoframe.run.plan import plan_run
from locoframe.run.rollout import rollout_run


@gc_paused()
def run(backend: Backend, robot: Robot, controller: Controller, *, duration_s: float,
        seed: int, settle_s: float = 0.5, perturbations: Sequence[Perturbation] = (),
        observers: Sequence[Any] = (), stepping: str | None = None,
        chunk_s: float = 1.0) -> EpisodeResult:
    """One seeded run on a loaded backend; the same seed gives identical results on every
    plan.

    ``stepping``: None to let :func:`plan_run` choose, or a plan to insist on (an error if
    the parts do not allow it); ``chunk_s``: the rollout's chunk of controller time. A
    diverging engine ends the run: the result has ``diverged`` set (and ``fell``), never
    numbers from a state the engine has lost. The cyclic garbage collector is paused
    meanwhile (:mod:`locoframe.hot_loop`).
    """
    plan = plan_run(backend, controller, perturbations=perturbations, observers=observers,
                    stepping=stepping)
    if plan.rollout:
        return rollout_run(backend, robot, controller, plan, duration_s=duration_s, seed=seed,
                           settle_s=settle_s, perturbations=perturbations, observers=observers,
                           chunk_s=chunk_s)
    ep = Episode(backend, robot, controller, perturbations=perturbations, observers=observers)
    failed = ep.start(seed=seed, settle_s=settle_s)
    if failed is not None:
        failed.plan = plan
        return failed
    n = round(duration_s / backend.dt)
    wall, cpu = time.perf_counter(), time.process_time()
    if plan.blocks:
        ep.blocks(n)
    else:
        ep.steps(n)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return ep.result(n, wall=wall, cpu=cpu, plan=plan)
