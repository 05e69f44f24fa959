"""Success measures of a pushed-walk sweep (thesis §5.4.1, Table 5.1), with intervals.

Per force level there are two measures, each with a 95 % interval (docs/stability.md §2):

* ``steps_fraction``: the thesis' measure, the mean over runs of the fraction of the run's steps
  walked. A step is half a gait cycle, counted from the end of the start-up (``start_s``); a
  run of ``cycles`` cycles has ``2 * cycles`` steps (thesis: 20). A run that did not fall walked
  them all; a run that fell at controller time ``t`` walked ``floor(2 f (t - start_s))`` of
  them (``f``: the gait frequency), clipped to [0, 2 cycles] (:func:`steps_walked`). Interval:
  percentile bootstrap over runs; where every run has the same fraction 1 (or 0) there is
  nothing to resample and the bootstrap would give the point [1, 1]: then the Wilson bound of
  that count is used (``E[fraction] >= P(complete)``, ``E[fraction] <= P(fraction > 0)``).
* ``no_fall``: the fraction of runs that walked all their steps without a fall; Wilson score
  interval. As in the thesis, a run ends at its last step: a fall in the run's short tail after
  it (the sampler's last cycle may end there) is not a fall here; ``late_falls`` counts them.

Failed runs (the engine diverged, the job raised) are neither: they are counted apart.

The success-level table (:func:`success_levels`): for each level L, the largest grid force up
to which the measure stays at or above L — the last force before the first force (in increasing
order) at which the measure is below L. The measured curve is not monotone (a level may dip
and come back); the rule takes the first dip, and ``last_at_or_above`` reports the largest force
at which the measure is at or above L anywhere, so a reader sees where the two differ. The same
rule on the lower and the upper interval bounds gives the force's interval (pointwise bands,
not a simultaneous confidence band). A level not reached at the smallest force gives ``None``;
one never left on the grid gives the largest force, flagged ``censored``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from statistics import NormalDist
from typing import Any

import numpy as np
import pandas as pd

#: Table 5.1's levels.
LEVELS: tuple[float, ...] = (0.99, 0.95, 0.9, 0.8, 0.5, 0.25)
#: Bootstrap resamples for the steps measure's interval.
N_BOOT = 2000


def z_value(confidence: float = 0.95) -> float:
    """Two-sided standard normal quantile: 1.959964 for 0.95."""
    if not 0 < confidence < 1:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    return NormalDist().inv_cdf(0.5 + confidence / 2)


def wilson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for k successes in n trials ((nan, nan) for n = 0).

    (p + z²/2n ± z √(p(1−p)/n + z²/4n²)) / (1 + z²/n), p = k/n (Wilson 1927).
    """
    if n <= 0:
        return math.nan, math.nan
    if not 0 <= k <= n:
        raise ValueError(f"need 0 <= k <= n, got k={k}, n={n}")
    lo, hi = wilson_bounds(np.array(k / n), np.array(float(n)), confidence)
    return (0.0 if k == 0 else max(0.0, float(lo))), (1.0 if k == n else min(1.0, float(hi)))


def wilson_bounds(p: np.ndarray, n: np.ndarray, confidence: float = 0.95
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The Wilson score bounds of :func:`wilson_interval` for proportions ``p`` over ``n``
    (arrays of one shape; ``n`` may be an effective, non-integer count), unclipped."""
    z = z_value(confidence)
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return centre - half, centre + half


def bootstrap_mean_interval(values: Sequence[float], confidence: float = 0.95, *,
                            n_boot: int = N_BOOT, rng: np.random.Generator | int | None = 0
                            ) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean of ``values`` (resampling the values, i.e.
    the runs, with replacement); (nan, nan) for no values."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return math.nan, math.nan
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    means = v[gen.integers(0, v.size, size=(n_boot, v.size))].mean(axis=1)
    alpha = 1 - confidence
    lo, hi = np.quantile(means, [alpha / 2, 1 - alpha / 2])
    return float(lo), float(hi)


def fraction_interval(fractions: Sequence[float], confidence: float = 0.95, *,
                      n_boot: int = N_BOOT, rng: np.random.Generator | int | None = 0
                      ) -> tuple[float, float]:
    """Interval of the mean of per-run fractions in [0, 1]: the percentile bootstrap; if every
    run completed (every fraction 1), the Wilson lower bound of n/n complete runs (the mean is at
    least the share of complete runs) and 1; if no run walked a step, 0 and the Wilson upper
    bound of 0/n (the mean is at most the share of runs with a step)."""
    f = np.asarray(fractions, dtype=float)
    if f.size == 0:
        return math.nan, math.nan
    if (f >= 1).all():
        return wilson_interval(f.size, f.size, confidence)[0], 1.0
    if (f <= 0).all():
        return 0.0, wilson_interval(0, f.size, confidence)[1]
    return bootstrap_mean_interval(f, confidence, n_boot=n_boot, rng=rng)


def steps_walked(*, fell: bool | None, fall_time_s: float | None, start_s: float,
                 frequency_hz: float, cycles: int) -> int | None:
    """Steps (half gait cycles) walked after the start-up, at most ``2 * cycles``.

    A run without a fall walked them all. A fall at controller time t: ``floor(2 f (t −
    start_s))`` clipped to [0, 2 cycles] (a fall during the start-up walked none; one after the
    last step, in the run's 0.5 s tail, walked all). None if unknown (a failed run).
    """
    total = 2 * int(cycles)
    if fell is None:
        return None
    if not fell:
        return total
    if fall_time_s is None or not math.isfinite(fall_time_s):
        return None
    done = math.floor(2.0 * frequency_hz * (fall_time_s - start_s) + 1e-9)
    return int(min(max(done, 0), total))


def success_table(records: Iterable[dict[str, Any]], forces: Sequence[float], *,
                  steps_per_run: int, confidence: float = 0.95, n_boot: int = N_BOOT,
                  seed: int = 0) -> pd.DataFrame:
    """One row per force: ``force_n, runs, failed, falls, late_falls, no_fall, no_fall_lo,
    no_fall_hi, steps_fraction, steps_fraction_lo, steps_fraction_hi``. ``falls``: runs that
    fell before their last step; ``late_falls``: runs that fell after it. ``records`` need
    ``force_n``, ``failed``, ``fell`` and ``steps_walked``; the bootstrap is seeded by (seed,
    force index)."""
    records = list(records)
    rows = []
    for k, f in enumerate(forces):
        at = [r for r in records if r["force_n"] == f]
        valid = [r for r in at if not r.get("failed") and r.get("steps_walked") is not None]
        n = len(valid)
        falls = sum(r["steps_walked"] < steps_per_run for r in valid)
        late = sum(bool(r["fell"]) for r in valid) - falls
        fractions = [min(1.0, r["steps_walked"] / steps_per_run) for r in valid]
        nf_lo, nf_hi = wilson_interval(n - falls, n, confidence)
        sf_lo, sf_hi = fraction_interval(fractions, confidence, n_boot=n_boot,
                                         rng=np.random.default_rng([seed, k]))
        rows.append({"force_n": f, "runs": n, "failed": len(at) - n, "falls": falls,
                     "late_falls": late,
                     "no_fall": (n - falls) / n if n else math.nan,
                     "no_fall_lo": nf_lo, "no_fall_hi": nf_hi,
                     "steps_fraction": float(np.mean(fractions)) if n else math.nan,
                     "steps_fraction_lo": sf_lo, "steps_fraction_hi": sf_hi})
    return pd.DataFrame(rows)


def _level_force(forces: np.ndarray, curve: np.ndarray, level: float
                 ) -> tuple[float | None, bool]:
    """(force, censored) by the first-dip rule; NaN points (no runs) are skipped."""
    ok = np.isfinite(curve)
    f, c = forces[ok], curve[ok]
    if f.size == 0 or c[0] < level:
        return None, False
    below = np.flatnonzero(c < level)
    if below.size == 0:
        return float(f[-1]), True
    return float(f[below[0] - 1]), False


def success_levels(forces: Sequence[float], measure: Sequence[float],
                   lo: Sequence[float] | None = None, hi: Sequence[float] | None = None,
                   levels: Sequence[float] = LEVELS) -> list[dict[str, Any]]:
    """Table 5.1 for one curve: per level, ``force_n`` (the first-dip rule, module docstring),
    ``force_ci`` ([rule on the lower bound, rule on the upper bound]), ``censored`` (the curve
    never fell below the level on the grid: the force is at least this) and
    ``last_at_or_above`` (the largest force where the measure is >= the level at all)."""
    order = np.argsort(np.asarray(forces, dtype=float), kind="stable")
    f = np.asarray(forces, dtype=float)[order]
    m = np.asarray(measure, dtype=float)[order]
    out = []
    for level in levels:
        force, censored = _level_force(f, m, level)
        ci = [None, None]
        if lo is not None and hi is not None:
            ci = [_level_force(f, np.asarray(lo, dtype=float)[order], level)[0],
                  _level_force(f, np.asarray(hi, dtype=float)[order], level)[0]]
        above = f[np.isfinite(m) & (m >= level)]
        out.append({"level": level, "force_n": force, "force_ci": ci, "censored": censored,
                    "last_at_or_above": float(above[-1]) if above.size else None})
    return out


def level_key(level: float) -> str:
    """``"0.99"``, ``"0.9"``: a level as a summary.json key."""
    return f"{level:g}"


def mcnemar_exact(b: int, c: int) -> float:
    """Exact two-sided McNemar p-value for b and c discordant pairs: 2 P(X <= min(b, c)),
    X ~ Binomial(b + c, 1/2), at most 1 (1 without discordant pairs)."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(min(b, c) + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def paired_bootstrap_diff(a: Sequence[float], b: Sequence[float], strata: Sequence[Any],
                          confidence: float = 0.95, *, n_boot: int = N_BOOT,
                          rng: np.random.Generator | int | None = 0
                          ) -> tuple[float, tuple[float, float]]:
    """Mean of b − a over pairs, and its percentile bootstrap interval resampling pairs within
    each stratum (the force level), so every resample keeps the design's runs per force."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    s = np.asarray(list(strata))
    if d.size == 0:
        return math.nan, (math.nan, math.nan)
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    total = np.zeros(n_boot)
    for key in np.unique(s):
        ds = d[s == key]
        total += ds[gen.integers(0, ds.size, size=(n_boot, ds.size))].sum(axis=1)
    means = total / d.size
    alpha = 1 - confidence
    lo, hi = np.quantile(means, [alpha / 2, 1 - alpha / 2])
    return float(d.mean()), (float(lo), float(hi))
