"""The Observer interface: a part called around a run's physics steps (indicator sampling,
pose recording, checks), and what it declares up front.

Before a run steps, :func:`locoframe.run.plan_run` reads every observer's :class:`Needs` (and
the controller's and perturbations' declarations) and chooses how the run steps
(docs/architecture.md §4). The optional methods below are called only when the observer's
``needs`` declares them; an object with just ``before_step`` and ``on_step`` (the two methods
every observer has) is an observer that needs every step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from locoframe.backend import CONTACTS, Backend
from locoframe.controller import Controller

__all__ = ["CONTACTS", "EVERY_STEP", "Needs", "Observer", "needs_of"]


@dataclass(frozen=True)
class Needs:
    """What an observer needs of a run, declared once.

    - ``targets``: ``on_targets(t, q_target)`` at every step, the servo targets (nj,) sent for
      time ``t``, joint convention (after the target filter; the array is reused: copy what
      you keep). Targets drawn a block at a time are never handed over, so such an observer
      rules out the block plans.
    - ``plan``: it says per step, from the controller alone, what it needs:
      ``plan(t, controller)`` returns False (nothing: ``skip_step()`` follows), :data:`CONTACTS`
      (only the contacts after the step: ``contacts_step()``, then ``on_contacts(bodies)`` once
      they are known, before any later step's ``on_step``) or True (the full step:
      ``before_step_planned(backend)``, the step, ``on_step``). Such observers allow the
      engine's rollout between the steps they need.
    - ``phase``: its ``plan`` reads ``controller.phase()``, so it plans only a controller that
      declares ``phase_ahead``.
    - ``quiet``: ``quiet(ts, phases) -> int`` says how many of the coming steps (times ``ts``,
      controller phases ``phases``, (m,)) it has nothing to do at, and ``skip_quiet(ts,
      phases)`` takes those steps in bulk (the block plans).
    - ``finishes``: it may set ``finished = True`` to end the run (it has all it needs).
    """

    targets: bool = False
    plan: bool = False
    phase: bool = False
    quiet: bool = False
    finishes: bool = False


#: The needs of an observer that declares none: every step, ``before_step`` and ``on_step``.
EVERY_STEP = Needs()


class Observer:
    """Called around every physics step of a run it is given to (docs/timing.md §3).

    ``before_step`` runs after the controller has set the targets for time ``t`` and before
    the physics step (the place to ``prepare_snapshot``); ``on_step`` runs after it. A subclass
    declares more in ``needs`` (:class:`Needs`) and then defines the methods it names.
    """

    needs: ClassVar[Needs] = EVERY_STEP
    #: set True by an observer whose ``needs.finishes`` is declared, to end the run
    finished: bool = False

    def before_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """``t``: controller time at the start of the coming step."""

    def on_step(self, t: float, backend: Backend, controller: Controller) -> None:
        """``t``: controller time at the start of the step just taken."""

    # -- declared by ``needs``; defaults for observers that declare them ----------------
    def on_targets(self, t: float, q_target: np.ndarray) -> None:
        """``needs.targets``: the servo targets (nj,) sent for time ``t``."""

    def plan(self, t: float, controller: Controller) -> bool | str:
        """``needs.plan``: what the coming step needs (False, :data:`CONTACTS` or True)."""
        raise NotImplementedError(f"{type(self).__name__} declares needs.plan without plan()")

    def before_step_planned(self, backend: Backend) -> None:
        """``needs.plan``: the backend half of ``before_step``, for a step planned True."""

    def skip_step(self) -> None:
        """``needs.plan``: a step planned False ran without the observer."""

    def contacts_step(self) -> None:
        """``needs.plan``: a step planned :data:`CONTACTS` ran; its contacts follow."""

    def on_contacts(self, bodies: frozenset[int]) -> None:
        """``needs.plan``: the bodies touching the ground after the oldest ``contacts_step``."""

    def quiet(self, ts: np.ndarray, phases: np.ndarray) -> int:
        """``needs.quiet``: how many of the coming steps need nothing (0: the next does)."""
        return 0

    def skip_quiet(self, ts: np.ndarray, phases: np.ndarray) -> None:
        """``needs.quiet``: the steps ``quiet`` counted, taken in bulk."""


def needs_of(observer: Any) -> Needs:
    """An observer's declaration: its ``needs``, or :data:`EVERY_STEP` for an object that
    declares none (the two-method protocol)."""
    return getattr(observer, "needs", EVERY_STEP)
