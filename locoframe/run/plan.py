"""How a run steps, decided once before it steps: :func:`plan_run` (docs/architecture.md §4).

Every plan gives the same run bit for bit (tests/test_run_plans.py); they differ in how much
Python runs per physics step:

- ``step``: the plain step loop (any controller, perturbation and observer);
- ``blocks``: the step loop with the targets and phases drawn a second at a time and the
  observers' quiet steps taken in bulk (the controller declares ``block_targets``, every
  observer ``needs.quiet``, none ``needs.targets``);
- ``rollout``: the engine's own rollout between the steps the observers need (the controller
  is ``open_loop``, every perturbation's forces are drawn ahead, every observer plans, the
  backend rolls out);
- ``rollout-blocks``: ``rollout`` with the targets and the pushes drawn in blocks (as
  ``blocks``, and every perturbation declares ``"blocks"`` or ``"none"``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from locoframe.backend import Backend
from locoframe.controller import Controller
from locoframe.errors import ConfigError
from locoframe.observer import needs_of
from locoframe.perturbation import Perturbation

#: The plans, from the plainest to the fastest.
STEPPINGS = ("step", "blocks", "rollout", "rollout-blocks")


@dataclass(frozen=True)
class RunPlan:
    """How a run steps (one of :data:`STEPPINGS`) and why no faster plan applies ("" for
    the fastest)."""

    stepping: str
    why: str = ""

    @property
    def rollout(self) -> bool:
        """Whether the engine's rollout runs the unobserved steps."""
        return self.stepping.startswith("rollout")

    @property
    def blocks(self) -> bool:
        """Whether the targets are drawn a block at a time."""
        return self.stepping.endswith("blocks")


def can_roll_out(backend: Backend) -> bool:
    """Whether the backend runs steps whose inputs are known ahead by itself: its declared
    capability ``open_loop_rollout`` (:class:`~locoframe.backend.Capabilities`, narrowed by
    the loaded backend's settings)."""
    return backend.capabilities.open_loop_rollout


def _not_in_blocks(controller: Controller, observers: Sequence[Any]) -> str:
    """Why the targets cannot be drawn in blocks ("" if they can)."""
    if not controller.block_targets:
        return f"controller {controller.name!r} does not declare block_targets"
    for o in observers:
        needs = needs_of(o)
        if needs.targets:
            return f"observer {type(o).__name__} watches the targets"
        if not needs.quiet:
            return f"observer {type(o).__name__} does not declare quiet steps"
    return ""


def _not_ahead(backend: Backend, controller: Controller, perturbations: Sequence[Perturbation],
               observers: Sequence[Any]) -> str:
    """Why the engine cannot roll the run out ("" if it can)."""
    if not controller.open_loop:
        return f"controller {controller.name!r} reads the observation"
    for p in perturbations:
        if p.ahead not in ("none", "forces", "blocks"):
            return f"perturbation {p.name!r} acts on the engine"
    for o in observers:
        needs = needs_of(o)
        if not needs.plan:
            return f"observer {type(o).__name__} does not plan its steps"
        if needs.phase and not controller.phase_ahead:
            return (f"observer {type(o).__name__} plans from the phase, which controller "
                    f"{controller.name!r} does not declare ahead")
    if not can_roll_out(backend):
        return f"backend {backend.name!r} has no rollout"
    return ""


def plan_run(backend: Backend, controller: Controller, *,
             perturbations: Sequence[Perturbation] = (), observers: Sequence[Any] = (),
             stepping: str | None = None) -> RunPlan:
    """The plan of a run, from what its parts declare (nothing is probed).

    ``stepping``: None for the fastest plan that applies; else that plan, and a
    :class:`~locoframe.errors.ConfigError` saying why if the parts do not allow it (``step``
    always applies)."""
    if stepping is not None and stepping not in STEPPINGS:
        raise ConfigError(f"stepping {stepping!r}; allowed: {', '.join(STEPPINGS)}",
                          field="stepping")
    no_blocks = _not_in_blocks(controller, observers)
    no_rollout = _not_ahead(backend, controller, perturbations, observers)
    no_push_blocks = next((f"perturbation {p.name!r} does not declare blocks"
                           for p in perturbations if p.ahead not in ("none", "blocks")), "")
    why = {"step": "", "blocks": no_blocks, "rollout": no_rollout,
           "rollout-blocks": no_rollout or no_blocks or no_push_blocks}
    if stepping is not None:
        if why[stepping]:
            raise ConfigError(f"stepping {stepping!r} does not apply: {why[stepping]}",
                              field="stepping")
        return RunPlan(stepping)
    for name in reversed(STEPPINGS):
        if not why[name]:
            faster = STEPPINGS[STEPPINGS.index(name) + 1:]
            return RunPlan(name, "; ".join(dict.fromkeys(why[f] for f in faster)))
    raise AssertionError("the step plan always applies")
