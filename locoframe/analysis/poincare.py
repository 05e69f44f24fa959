"""Poincaré sections of the gait cycle and per-section indicator spread (docs/physics.md §3.5).

The gait phase s ∈ [0, 1) is unwrapped to Φ = cycles + s, where a wrap is a drop of s by more
than 0.5 between consecutive samples; cycle numbers count from 0 at the first sample. Section s* of
cycle n is crossed at step k when Φ_{k−1} < n + s* ≤ Φ_k. Each (cycle, section) is reported at most
once, at its first crossing.

* :class:`SectionDetector`: streaming, called once per physics step with plain floats.
* :func:`unwrap_phase` and :func:`section_crossings`: the same rule on whole (n,) arrays.
* :func:`section_spread`: std (ddof = 1), mean and count per (indicator, component, section).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from locoframe.errors import ConfigError

#: Poincaré sections: 1/4, 1/2 and 3/4 of the left (s < 0.5) and right (s ≥ 0.5) steps.
SECTIONS: tuple[float, ...] = (0.125, 0.25, 0.375, 0.625, 0.75, 0.875)

#: A drop of the phase by more than this between two samples is a wrap to the next cycle.
WRAP_DROP = 0.5


def _check_sections(sections: Sequence[float]) -> tuple[float, ...]:
    """Return ``sections`` as a tuple of floats, strictly increasing in [0, 1), or raise."""
    out = tuple(float(s) for s in sections)
    if (
        not out
        or any(not 0.0 <= s < 1.0 for s in out)
        or any(b <= a for a, b in itertools.pairwise(out))
    ):
        raise ConfigError(
            f"sections must be a non-empty, strictly increasing sequence in [0, 1); got {out}"
        )
    return out


class SectionDetector:
    """Streaming Poincaré-section detector, fed the gait phase once per simulation step.

    ``update`` costs a few float comparisons per step: the next section to be crossed is kept as
    a precomputed target Φ value. Crossings at steps with t < ``start_time`` are consumed without
    being reported, so they are never reported later either.

    Args:
        sections: section phases s*, strictly increasing in [0, 1).
        start_time: steps with t < start_time report nothing, s.
    """

    __slots__ = ("_cycles", "_index", "_last_s", "_n", "_target", "sections", "start_time")

    def __init__(self, sections: Sequence[float] = SECTIONS, start_time: float = 0.0) -> None:
        self.sections = _check_sections(sections)
        self.start_time = float(start_time)
        self._cycles = 0
        self._last_s: float | None = None
        self._n = 0
        self._index = 0
        self._target = 0.0

    @property
    def unwrapped_phase(self) -> float:
        """Φ = cycles + s at the last step (NaN before the first step)."""
        return float("nan") if self._last_s is None else self._cycles + self._last_s

    @property
    def cycles(self) -> int:
        """Wraps seen so far (the cycle number of the last phase)."""
        return self._cycles

    @property
    def last_phase(self) -> float | None:
        """The last phase fed (None before the first)."""
        return self._last_s

    def skip(self, phase: float) -> None:
        """Feed a phase that neither wraps nor reaches the next target (``update`` would only
        remember it and return [])."""
        self._last_s = phase

    @property
    def next_target(self) -> float:
        """Unwrapped phase Φ of the next section to be crossed."""
        return self._target

    def _first_target(self, phi: float) -> None:
        """Point the target at the first section strictly after Φ = ``phi``."""
        self._n = int(phi // 1.0)
        self._index = 0
        self._target = self._n + self.sections[0]
        while self._target <= phi:
            self._advance()

    def _advance(self) -> None:
        """Move the target to the next section, rolling over to the next cycle."""
        self._index += 1
        if self._index == len(self.sections):
            self._index = 0
            self._n += 1
        self._target = self._n + self.sections[self._index]

    def update(self, t: float, phase: float) -> list[tuple[int, float]]:
        """Feed the phase s ∈ [0, 1) at time t (s); return the (cycle, section) pairs crossed.

        The list is empty at most steps, at the first step, at steps with t < start_time, and for a
        NaN phase (which is skipped without changing the state).
        """
        if phase != phase:  # NaN
            return []
        last = self._last_s
        self._last_s = phase
        if last is None:
            self._first_target(phase)
            return []
        if last - phase > WRAP_DROP:
            self._cycles += 1
        phi = self._cycles + phase
        crossed: list[tuple[int, float]] = []
        while self._target <= phi:
            if t >= self.start_time:
                crossed.append((self._n, self.sections[self._index]))
            self._advance()
        return crossed


def unwrap_phase(phase: ArrayLike) -> NDArray[np.float64]:
    """Unwrapped phase Φ (n,) of a phase series s (n,) in [0, 1), with the detector's wrap rule.

    NaN samples stay NaN and are skipped when looking for wraps.
    """
    s = np.asarray(phase, dtype=np.float64).reshape(-1)
    phi = np.full(s.shape, np.nan)
    valid = ~np.isnan(s)  # NaN samples are skipped, as in SectionDetector.update
    sv = s[valid]
    wraps = np.diff(sv) < -WRAP_DROP
    phi[valid] = np.concatenate(([0], np.cumsum(wraps))) + sv
    return phi


class Crossings(NamedTuple):
    """Crossings of one section in a sampled phase series; every field has shape (m,)."""

    step: NDArray[np.intp]  #: index k of the first sample with Φ_k ≥ n + s*
    cycle: NDArray[np.intp]  #: cycle number n
    lam: NDArray[np.float64]  #: (n + s* − Φ_{k−1})/(Φ_k − Φ_{k−1}) in [0, 1]


def section_crossings(phase: ArrayLike, section: float) -> Crossings:
    """Steps at which a phase series (n,) crosses ``section``, with interpolation weights.

    Same rule as :class:`SectionDetector` (first crossing only, none at the first sample); if one
    step crosses the section of several cycles, only the last is reported. Sample an indicator at
    the crossing as m_{k−1} + λ (m_k − m_{k−1}), or just m_k.
    """
    phi = unwrap_phase(phase)
    reached = np.fmax.accumulate(np.floor(phi - float(section)))  # last n with n + s* ≤ Φ so far
    prev, cur = reached[:-1], reached[1:]
    step = np.flatnonzero(np.isfinite(prev) & (cur > prev)) + 1
    cycle = reached[step]
    before, after = phi[step - 1], phi[step]
    with np.errstate(invalid="ignore", divide="ignore"):
        lam = (cycle + section - before) / (after - before)
    lam = np.clip(np.where(np.isfinite(lam), lam, 1.0), 0.0, 1.0)
    return Crossings(step=step, cycle=cycle.astype(np.intp), lam=lam)


SPREAD_KEYS = ("indicator", "component", "section")


def section_spread(df: pd.DataFrame) -> pd.DataFrame:
    """Spread of each indicator component at each Poincaré section.

    Args:
        df: tidy table with at least the columns ``indicator, component, section, value``; other
            columns (run, cycle, force level, ...) are ignored, so filter or group before calling.

    Returns:
        One row per (indicator, component, section) with columns ``indicator, component,
        section, std, mean, n``: the standard deviation with ddof = 1, the mean and the sample count
        of ``value``, NaN values excluded from all three; std is NaN when n < 2, mean when n = 0.
    """
    missing = [c for c in (*SPREAD_KEYS, "value") if c not in df.columns]
    if missing:
        raise ConfigError(
            f"section_spread needs columns {[*SPREAD_KEYS, 'value']}; missing {missing}"
        )
    values = df[[*SPREAD_KEYS]].assign(value=pd.to_numeric(df["value"]).astype(np.float64))
    grouped = values.groupby(list(SPREAD_KEYS), dropna=False, observed=True, sort=True)["value"]
    out = grouped.agg(std="std", mean="mean", n="count").reset_index()  # pandas std: ddof=1
    out["n"] = out["n"].astype(np.int64)
    return out
