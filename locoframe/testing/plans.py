"""Runs on a named plan, for the engines' equality tests (docs/architecture.md §4):
:func:`run_episode` is :func:`locoframe.run.run` on the ``step`` plan, the reference every other
plan equals bit for bit; :func:`run_open_loop` runs the fastest rollout plan the parts allow."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.run import EpisodeResult, plan_run, run

__all__ = ["run_episode", "run_open_loop"]


def run_episode(*args: Any, **kwargs: Any) -> EpisodeResult:
    """:func:`locoframe.run.run` on the ``step`` plan."""
    return run(*args, stepping="step", **kwargs)


def run_open_loop(backend: Backend, robot: Robot, controller: Controller, *,
                  perturbations: Sequence[Perturbation] = (), observers: Sequence[Any] = (),
                  **kwargs: Any) -> EpisodeResult | None:
    """:func:`locoframe.run.run` on the fastest rollout plan the parts allow; None (nothing
    run) when no rollout plan applies."""
    plan = plan_run(backend, controller, perturbations=perturbations, observers=observers)
    if not plan.rollout:
        return None
    return run(backend, robot, controller, perturbations=perturbations, observers=observers,
               stepping=plan.stepping, **kwargs)
