"""CMA-ES (the ``cma`` package) behind the same ask/tell interface as the thesis' PSO.

Maximises f over a box: the search runs in the box normalised to [0, 1]^d (``cma``'s bound
handling), starting from the first ``initial`` vector (else the centre) with step size
``sigma0`` (a fraction of every range). ``cma`` draws from numpy's global generator; this class
keeps that generator's state as its own (set before, saved after ``ask`` and ``tell``), so a run is
reproducible.

Resuming replays the search (docs/execution.md §2): the state is plain data, the seed and every
iteration's fitness values, and :meth:`restore` makes a fresh strategy from the same seed ask and
be told those values, iteration by iteration. That is the computation of the uninterrupted run,
so a resumed search equals it bit for bit, whatever ``cma`` keeps inside. A digest of every
population asked checks the replay: a state from a ``cma`` that samples differently, or an edited
one, is refused rather than continued on other candidates. The strategy is never pickled: a
pickle in a results folder would run code when read (docs/security.md).
"""

from __future__ import annotations

import contextlib
import hashlib
from collections.abc import Iterator
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from locoframe.config import validate
from locoframe.errors import ConfigError


class CMAState(BaseModel):
    """``state.json`` of a CMA-ES search (``g_best`` and ``g_fit`` are for readers: the replay
    recomputes them)."""

    model_config = ConfigDict(extra="forbid")

    optimizer: Literal["cma"]
    seed: int
    iteration: int = Field(ge=0)
    fitness: list[list[float]]  # per iteration, per candidate
    asked_sha256: str  # of every population asked, in order (:meth:`CMAES.tell`)
    g_best: list[float]
    g_fit: float | None


class CMAES:
    """CMA-ES maximising over ``lower`` <= x <= ``upper`` (d,)."""

    name = "cma"

    def __init__(self, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
                 population: int, periodic: np.ndarray | None = None,
                 initial: np.ndarray | None = None, sigma0: float = 0.25):
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        span = self.upper - self.lower
        self._x0 = (np.full(self.lower.size, 0.5) if initial is None or not len(initial)
                    else (np.clip(np.asarray(initial[0], float), self.lower, self.upper)
                          - self.lower) / span)
        self.seed = int(rng.integers(1, 2**31 - 1))
        self.sigma0 = sigma0
        self.population = population
        self._start()

    def _start(self) -> None:
        """A fresh strategy from the seed: the state before the first ``ask``."""
        import cma

        self._np_state = np.random.RandomState(self.seed).get_state()
        with self._own_random():  # cma seeds numpy's global generator: only ours
            # numbers only: cma evaluates options given as strings (its defaults are expressions)
            self.es = cma.CMAEvolutionStrategy(self._x0.tolist(), float(self.sigma0), {
                "bounds": [0.0, 1.0], "popsize": int(self.population), "seed": self.seed,
                "verbose": -9})
        self._asked: list[np.ndarray] | None = None
        self._digest = hashlib.sha256()
        self._told: list[list[float]] = []
        self.g_best = self.lower + self._x0 * (self.upper - self.lower)
        self.g_fit = -np.inf
        self.iteration = 0

    @classmethod
    def create(cls, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
               population: int, periodic: np.ndarray | None = None,
               initial: np.ndarray | None = None) -> CMAES:
        """The optimiser-plugin constructor (the search's common signature)."""
        return cls(lower, upper, rng, population=population, periodic=periodic,
                   initial=initial)

    def ask(self) -> np.ndarray:
        """This iteration's candidates (population, d); the same until :meth:`tell`."""
        if self._asked is None:
            with self._own_random():
                self._asked = self.es.ask()
        return self.lower + np.array(self._asked) * (self.upper - self.lower)

    def tell(self, fitness: np.ndarray) -> None:
        """Fitness (population,) of the candidates of :meth:`ask`, to maximise."""
        xs = self.ask()
        fitness = np.asarray(fitness, float)
        with self._own_random():
            self.es.tell(self._asked, (-fitness).tolist())
        self._digest.update(np.asarray(self._asked, float).tobytes())
        self._told.append(fitness.tolist())
        best = int(np.argmax(fitness))
        if fitness[best] > self.g_fit:
            self.g_fit, self.g_best = float(fitness[best]), xs[best].copy()
        self._asked = None
        self.iteration += 1

    @contextlib.contextmanager
    def _own_random(self) -> Iterator[None]:
        """numpy's global generator in this optimiser's state while ``cma`` runs."""
        saved = np.random.get_state()
        np.random.set_state(self._np_state)
        try:
            yield
        finally:
            self._np_state = np.random.get_state()
            np.random.set_state(saved)

    def state(self) -> dict[str, Any]:
        """Plain, JSON-serialisable state for resuming (:class:`CMAState`)."""
        return CMAState(optimizer="cma", seed=self.seed, iteration=self.iteration,
                        fitness=self._told, asked_sha256=self._digest.hexdigest(),
                        g_best=self.g_best.tolist(),
                        g_fit=float(self.g_fit) if np.isfinite(self.g_fit) else None
                        ).model_dump()

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from :meth:`state`'s output by replaying its iterations (module doc);
        :class:`~locoframe.errors.ConfigError` if it is not such a state or does not replay."""
        saved = validate(CMAState, state)
        if saved.seed != self.seed:
            raise ConfigError(f"CMA-ES state of seed {saved.seed}, this search's is {self.seed}",
                              field="seed")
        if saved.iteration != len(saved.fitness) or any(
                len(f) != self.population for f in saved.fitness):
            raise ConfigError(f"expected {saved.iteration} iterations of {self.population} "
                              "fitness values", field="fitness")
        self._start()
        for fitness in saved.fitness:
            self.tell(np.array(fitness))
        if self._digest.hexdigest() != saved.asked_sha256:
            self._start()
            raise ConfigError("replaying the CMA-ES search asks other candidates than the "
                              "stored run did (another cma version, or an edited file)",
                              field="asked_sha256")
