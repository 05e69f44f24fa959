"""The rollout plans under the name the engine plugins' tests use: :func:`run_open_loop`
(docs/architecture.md §4)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.perturbation import Perturbation
from locoframe.robot import Robot
from locoframe.run import EpisodeResult, plan_run, run

__all__ = ["run_open_loop"]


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
