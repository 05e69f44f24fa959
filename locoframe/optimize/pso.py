"""Particle swarm optimisation as the thesis defines it (eq. 2.1, §2.3), maximising.

v_{t+1} = w_t v_t + c1 r1 ⊙ (p_best − x_t) + c2 r2 ⊙ (g_best − x_t),  x_{t+1} = x_t + v_{t+1},
with w_t = w0 · decay^t (thesis: 1.2 · 0.998^t), c1 = c2 = 2, r1, r2 ~ U(0, 1) fresh per
dimension and update, and damped reflective walls (x clamped to the bound, v ← −0.6 v).

Two options that the thesis' literal settings need to converge on this problem (measured, see
docs/servo_and_gaits.md §5: with w > 1 and c1 + c2 = 4 the swarm diverges to the bounds): a
velocity clamp as a fraction of each range (``v_max_fraction``; None disables it) and periodic
dimensions (angles) that wrap instead of bouncing. Ask/tell interface so that evaluation can run
in parallel, and a JSON-serialisable state so that a search resumes where it stopped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class PSOSettings:
    """Swarm settings (thesis values by default)."""

    particles: int = 100
    inertia0: float = 1.2
    inertia_decay: float = 0.998
    c1: float = 2.0
    c2: float = 2.0
    wall_damping: float = 0.6
    v_max_fraction: float | None = 0.2


class PSO:
    """Maximise f over a box ``lower`` ≤ x ≤ ``upper`` (d,), some dimensions periodic."""

    name = "pso"

    def __init__(self, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
                 settings: PSOSettings | None = None, periodic: np.ndarray | None = None,
                 initial: np.ndarray | None = None):
        self.lower = np.asarray(lower, float)
        self.upper = np.asarray(upper, float)
        self.s = settings or PSOSettings()
        self.rng = rng
        d = self.lower.size
        self.periodic = np.zeros(d, bool) if periodic is None else np.asarray(periodic, bool)
        span = self.upper - self.lower
        n = self.s.particles
        self.x = self.lower + rng.random((n, d)) * span
        if initial is not None:  # seed some particles (k, d)
            k = min(len(initial), n)
            self.x[:k] = np.clip(initial[:k], self.lower, self.upper)
        self.v = (rng.random((n, d)) - 0.5) * span * 0.1
        self.p_best = self.x.copy()
        self.p_fit = np.full(n, -np.inf)
        self.g_best = self.x[0].copy()
        self.g_fit = -np.inf
        self.iteration = 0

    @classmethod
    def create(cls, lower: np.ndarray, upper: np.ndarray, rng: np.random.Generator, *,
               population: int, periodic: np.ndarray | None = None,
               initial: np.ndarray | None = None) -> PSO:
        """The optimiser-plugin constructor (the search's common signature)."""
        return cls(lower, upper, rng, settings=PSOSettings(particles=population),
                   periodic=periodic, initial=initial)

    @property
    def population(self) -> int:
        """Candidates per iteration."""
        return self.s.particles

    def inertia(self) -> float:
        """w_t = inertia0 · decay^t."""
        return self.s.inertia0 * self.s.inertia_decay**self.iteration

    def ask(self) -> np.ndarray:
        """Positions (n, d) to evaluate."""
        return self.x.copy()

    def tell(self, fitness: np.ndarray) -> None:
        """Record fitness (n,) of the asked positions, then move the swarm one iteration."""
        fitness = np.asarray(fitness, float)
        better = fitness > self.p_fit
        self.p_best[better] = self.x[better]
        self.p_fit[better] = fitness[better]
        i = int(np.argmax(self.p_fit))
        if self.p_fit[i] > self.g_fit:
            self.g_fit, self.g_best = float(self.p_fit[i]), self.p_best[i].copy()
        self._move()
        self.iteration += 1

    def _toward(self, target: np.ndarray) -> np.ndarray:
        """target − x, the short way round on periodic dimensions."""
        diff = target - self.x
        span = self.upper - self.lower
        wrapped = (diff + span / 2) % span - span / 2
        return np.where(self.periodic, wrapped, diff)

    def _move(self) -> None:
        n, d = self.x.shape
        r1, r2 = self.rng.random((n, d)), self.rng.random((n, d))
        self.v = (self.inertia() * self.v + self.s.c1 * r1 * self._toward(self.p_best)
                  + self.s.c2 * r2 * self._toward(self.g_best))
        span = self.upper - self.lower
        if self.s.v_max_fraction is not None:
            vmax = self.s.v_max_fraction * span
            self.v = np.clip(self.v, -vmax, vmax)
        x = self.x + self.v
        wrapped = self.lower + (x - self.lower) % span
        out = (x < self.lower) | (x > self.upper)
        hit = out & ~self.periodic
        self.x = np.where(self.periodic, wrapped, np.clip(x, self.lower, self.upper))
        self.v = np.where(hit, -self.s.wall_damping * self.v, self.v)

    def state(self) -> dict[str, Any]:
        """Everything needed to resume, JSON-serialisable."""
        return {"x": self.x.tolist(), "v": self.v.tolist(), "p_best": self.p_best.tolist(),
                "p_fit": [float(f) if np.isfinite(f) else None for f in self.p_fit],
                "g_best": self.g_best.tolist(),
                "g_fit": float(self.g_fit) if np.isfinite(self.g_fit) else None,
                "iteration": self.iteration, "rng": self.rng.bit_generator.state}

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from :meth:`state`'s output."""
        self.x, self.v = np.array(state["x"]), np.array(state["v"])
        self.p_best = np.array(state["p_best"])
        self.p_fit = np.array([-np.inf if f is None else f for f in state["p_fit"]])
        self.g_best = np.array(state["g_best"])
        self.g_fit = -np.inf if state["g_fit"] is None else state["g_fit"]
        self.iteration = int(state["iteration"])
        self.rng.bit_generator.state = state["rng"]
