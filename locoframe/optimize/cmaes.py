"""CMA-ES (the ``cma`` package) behind the same ask/tell interface as the thesis' PSO.

Maximises f over a box: the search runs in the box normalised to [0, 1]^d (``cma``'s bound
handling), starting from the first ``initial`` vector (else the centre) with step size
``sigma0`` (a fraction of every range). ``cma`` draws from numpy's global generator; this class
keeps that generator's state as its own (set before, saved after ``ask`` and ``tell``), so a run is
reproducible.

Restarts (``restarts`` > 0): when ``cma`` stops (its own termination criteria) or the strategy's
best has not improved for ``stall`` iterations, a new strategy starts from the best found so far
with the step size ``sigma0`` again and the next seed (seed + restart number); the population
size stays (the search's run ids are per particle). Several local searches from the best so far:
continuation from a known gait keeps its neighbourhood (docs/servo_and_gaits.md §16).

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
from pydantic import BaseModel, ConfigDict, Field, PositiveInt

from locoframe.config import validate
from locoframe.errors import ConfigError


class CMASettings(BaseModel):
    """Options of the CMA-ES optimiser (a search's ``cma`` in config.json)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    sigma0: float = Field(0.25, gt=0, le=1, description="initial step size, a fraction of "
                          "every range")
    restarts: int = Field(0, ge=0, description="restarts from the best so far, at most")
    stall: PositiveInt | None = Field(None, description="restart after this many iterations "
                                      "without a better strategy best (None: only when cma "
                                      "stops)")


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
    restarts: int = Field(0, ge=0)  # for readers: the replay recomputes it


class CMAES:
    """CMA-ES maximising over ``lower`` <= x <= ``upper`` (d,)."""

    name = "cma"

    def __init__(self, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
                 population: int, periodic: np.ndarray | None = None,
                 initial: np.ndarray | None = None, sigma0: float = 0.25,
                 restarts: int = 0, stall: int | None = None):
        settings = validate(CMASettings, {"sigma0": sigma0, "restarts": restarts,
                                          "stall": stall})
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        span = self.upper - self.lower
        self._x0 = (np.full(self.lower.size, 0.5) if initial is None or not len(initial)
                    else (np.clip(np.asarray(initial[0], float), self.lower, self.upper)
                          - self.lower) / span)
        self.seed = int(rng.integers(1, 2**31 - 1))
        self.sigma0, self.restarts, self.stall = (settings.sigma0, settings.restarts,
                                                  settings.stall)
        self.population = population
        self._start()

    def _start(self) -> None:
        """A fresh strategy from the seed: the state before the first ``ask``."""
        self._np_state = np.random.RandomState(self.seed).get_state()
        self._strategy(self._x0, self.seed)
        self.restarted = 0
        self._asked: list[np.ndarray] | None = None
        self._digest = hashlib.sha256()
        self._told: list[list[float]] = []
        self.g_best = self.lower + self._x0 * (self.upper - self.lower)
        self.g_fit = -np.inf
        self.iteration = 0

    def _strategy(self, x0: np.ndarray, seed: int) -> None:
        """A new ``cma`` strategy from ``x0`` (normalised) with step ``sigma0``."""
        import cma

        with self._own_random():  # cma seeds numpy's global generator: only ours
            # numbers only: cma evaluates options given as strings (its defaults are expressions)
            self.es = cma.CMAEvolutionStrategy(np.asarray(x0, float).tolist(),
                                               float(self.sigma0), {
                "bounds": [0.0, 1.0], "popsize": int(self.population), "seed": int(seed),
                "verbose": -9})
        self._es_best, self._es_since = -np.inf, 0

    def _maybe_restart(self, fitness: np.ndarray) -> None:
        """Restart from the best so far when ``cma`` stops or the strategy stalls (module
        doc), while restarts are left."""
        if fitness.max() > self._es_best:
            self._es_best, self._es_since = float(fitness.max()), 0
        else:
            self._es_since += 1
        if self.restarted >= self.restarts:
            return
        with self._own_random():
            stopped = bool(self.es.stop())
        if stopped or (self.stall is not None and self._es_since >= self.stall):
            self.restarted += 1
            x0 = (self.g_best - self.lower) / (self.upper - self.lower)
            self._strategy(np.clip(x0, 0.0, 1.0), self.seed + self.restarted)

    @classmethod
    def create(cls, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
               population: int, periodic: np.ndarray | None = None,
               initial: np.ndarray | None = None, **settings: Any) -> CMAES:
        """The optimiser-plugin constructor (the search's common signature); ``settings``:
        :class:`CMASettings` fields."""
        return cls(lower, upper, rng, population=population, periodic=periodic,
                   initial=initial, **settings)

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
        self._maybe_restart(fitness)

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
                        g_fit=float(self.g_fit) if np.isfinite(self.g_fit) else None,
                        restarts=self.restarted).model_dump()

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
