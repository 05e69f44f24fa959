"""CMA-ES (the ``cma`` package) behind the same ask/tell interface as the thesis' PSO.

Maximises f over a box: the search runs in the box normalised to [0, 1]^d (``cma``'s bound
handling), starting from the first ``initial`` vector (else the centre) with step size
``sigma0`` (a fraction of every range). ``cma`` draws from numpy's global generator; this class
keeps that generator's state as its own (set before, saved after ``ask`` and ``tell``), so a run is
reproducible and resumes identically from :meth:`state`.
"""

from __future__ import annotations

import base64
import contextlib
import pickle
from collections.abc import Iterator
from typing import Any

import numpy as np


class CMAES:
    """CMA-ES maximising over ``lower`` <= x <= ``upper`` (d,)."""

    name = "cma"

    def __init__(self, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
                 population: int, periodic: np.ndarray | None = None,
                 initial: np.ndarray | None = None, sigma0: float = 0.25):
        import cma

        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        span = self.upper - self.lower
        x0 = (np.full(self.lower.size, 0.5) if initial is None or not len(initial)
              else (np.clip(np.asarray(initial[0], float), self.lower, self.upper)
                    - self.lower) / span)
        seed = int(rng.integers(1, 2**31 - 1))
        self._np_state = np.random.RandomState(seed).get_state()
        self.es = cma.CMAEvolutionStrategy(x0.tolist(), sigma0, {
            "bounds": [0.0, 1.0], "popsize": population, "seed": seed, "verbose": -9})
        self.population = population
        self._asked: list[np.ndarray] | None = None
        self.g_best = self.lower + x0 * span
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
        with self._own_random():
            self.es.tell(self._asked, (-np.asarray(fitness, float)).tolist())
        # A restored strategy samples differently from the live object it was pickled from
        # (measured: cma 4.6), so the live run continues from the same round trip as a resume.
        self.es = pickle.loads(pickle.dumps(self.es))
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
        """JSON-serialisable state (the strategy pickled, base64) for resuming."""
        blob = pickle.dumps((self.es, self._np_state))
        return {"optimizer": self.name, "iteration": self.iteration,
                "g_best": self.g_best.tolist(), "g_fit": None if not np.isfinite(self.g_fit)
                else self.g_fit, "strategy": base64.b64encode(blob).decode()}

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from :meth:`state`'s output."""
        self.es, self._np_state = pickle.loads(base64.b64decode(state["strategy"]))
        self.iteration = int(state["iteration"])
        self.g_best = np.array(state["g_best"])
        self.g_fit = -np.inf if state["g_fit"] is None else float(state["g_fit"])
        self._asked = None
