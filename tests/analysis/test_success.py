"""Success measures (analysis.success): Wilson against published values and its closed form,
bootstrap coverage, steps walked, and the success-level rule on non-monotone curves."""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.analysis.success import (
    bootstrap_mean_interval,
    fraction_interval,
    steps_walked,
    success_levels,
    success_table,
    wilson_interval,
    z_value,
)


def _wilson_reference(k: int, n: int, z: float) -> tuple[float, float]:
    """Wilson (1927) as the roots of (p − k/n)² = z² p (1 − p) / n, solved as a quadratic."""
    a = 1 + z * z / n
    b = -(2 * k / n + z * z / n)
    c = (k / n) ** 2
    disc = math.sqrt(b * b - 4 * a * c)
    return (-b - disc) / (2 * a), (-b + disc) / (2 * a)


@pytest.mark.parametrize(("k", "n", "lo", "hi"), [
    (6, 10, 0.3127, 0.8318),    # the example, 6/10
    (81, 263, 0.2553, 0.3662),  # Newcombe (1998), Table I, example (a)
    (15, 148, 0.0624, 0.1605),  # Newcombe (1998), example (b)
    (0, 20, 0.0, 0.1611),       # Newcombe (1998), example (c)
    (1, 29, 0.0061, 0.1718),    # Newcombe (1998), example (d)
])
def test_wilson_matches_published_intervals(k, n, lo, hi) -> None:
    got = wilson_interval(k, n)
    assert got == pytest.approx((lo, hi), abs=6e-5)


@pytest.mark.parametrize(("k", "n"), [(0, 1), (1, 1), (3, 7), (50, 100), (99, 100), (7, 7)])
def test_wilson_equals_the_quadratic_roots(k, n) -> None:
    z = z_value(0.95)
    assert z == pytest.approx(1.959963984540054, abs=1e-12)
    lo, hi = wilson_interval(k, n)
    ref = _wilson_reference(k, n, z)
    assert (lo, hi) == pytest.approx(ref, abs=1e-12)
    assert 0 <= lo <= k / n <= hi <= 1
    assert wilson_interval(k, n, 0.99)[0] <= lo  # wider at a higher confidence


def test_wilson_edge_cases() -> None:
    assert all(math.isnan(v) for v in wilson_interval(0, 0))
    assert wilson_interval(0, 4)[0] == 0.0 and wilson_interval(4, 4)[1] == 1.0
    assert wilson_interval(4, 4)[0] == pytest.approx(4 / (4 + z_value() ** 2))
    with pytest.raises(ValueError):
        wilson_interval(5, 4)


def test_bootstrap_interval_covers_the_mean_about_95_percent() -> None:
    """Coverage sanity: for skewed per-run fractions (n = 60), the 95 % percentile interval
    holds the true mean in roughly 95 % of 400 repeated experiments."""
    rng = np.random.default_rng(1)
    true_mean = 0.8
    hits = 0
    for _ in range(400):
        v = rng.beta(4, 1, size=60)  # mean 0.8, skewed towards 1
        lo, hi = bootstrap_mean_interval(v, n_boot=500, rng=rng)
        hits += lo <= true_mean <= hi
    assert 0.90 <= hits / 400 <= 0.985


def test_bootstrap_is_seeded_and_brackets_the_sample_mean() -> None:
    v = [1.0, 0.5, 0.25, 1.0, 1.0, 0.75]
    a, b = bootstrap_mean_interval(v, rng=3), bootstrap_mean_interval(v, rng=3)
    assert a == b and a[0] <= np.mean(v) <= a[1]
    assert all(math.isnan(x) for x in bootstrap_mean_interval([]))


def test_fraction_interval_does_not_collapse_when_every_run_completes() -> None:
    lo, hi = fraction_interval([1.0] * 10)
    assert bootstrap_mean_interval([1.0] * 10) == (1.0, 1.0)  # the plain bootstrap collapses
    assert lo == pytest.approx(wilson_interval(10, 10)[0]) and hi == 1.0
    lo, hi = fraction_interval([0.0] * 10)
    assert lo == 0.0 and hi == pytest.approx(wilson_interval(0, 10)[1])
    mixed = [1.0] * 6 + [0.5, 0.25, 0.0, 0.75]
    assert fraction_interval(mixed, rng=2) == bootstrap_mean_interval(mixed, rng=2)


def test_steps_walked_counts_half_cycles_after_the_start_up() -> None:
    kw = {"start_s": 5.0, "frequency_hz": 0.75, "cycles": 10}
    assert steps_walked(fell=False, fall_time_s=None, **kw) == 20
    assert steps_walked(fell=True, fall_time_s=4.0, **kw) == 0     # during the start-up
    # a step lasts 1 / (2 * 0.75) = 2/3 s: 9 full steps by 5 + 6.1 s, not yet 10
    assert steps_walked(fell=True, fall_time_s=5.0 + 6.1, **kw) == 9
    assert steps_walked(fell=True, fall_time_s=5.0 + 6.0 / 0.9, **kw) == 10  # exactly 10
    assert steps_walked(fell=True, fall_time_s=5.0 + 14.0, **kw) == 20  # in the tail: all
    assert steps_walked(fell=None, fall_time_s=None, **kw) is None  # a failed run


def test_success_table_counts_and_intervals() -> None:
    recs = ([{"force_n": 0.0, "fell": False, "steps_walked": 20}] * 5
            + [{"force_n": 1.0, "fell": True, "steps_walked": 10}] * 2
            + [{"force_n": 1.0, "fell": False, "steps_walked": 20}] * 3
            + [{"force_n": 1.0, "fell": True, "steps_walked": 20}]  # fell in the tail
            + [{"force_n": 1.0, "failed": True, "fell": None, "steps_walked": None}])
    t = success_table(recs, [0.0, 1.0], steps_per_run=20)
    assert list(t["runs"]) == [5, 6] and list(t["failed"]) == [0, 1]
    assert list(t["falls"]) == [0, 2] and list(t["late_falls"]) == [0, 1]
    assert t.loc[1, "no_fall"] == pytest.approx(4 / 6)
    assert t.loc[1, "steps_fraction"] == pytest.approx((2 * 0.5 + 4) / 6)
    assert (t.loc[1, "no_fall_lo"], t.loc[1, "no_fall_hi"]) == pytest.approx(
        wilson_interval(4, 6))
    assert t.loc[1, "steps_fraction_lo"] <= t.loc[1, "steps_fraction"] <= 1.0


def test_success_levels_rule_on_a_non_monotone_curve() -> None:
    forces = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5]
    curve = [1.0, 0.97, 0.85, 0.92, 0.6, 0.2]  # dips below 0.9 at 1.0 N, back above at 1.5 N
    rows = {r["level"]: r for r in success_levels(forces, curve, levels=(0.99, 0.9, 0.5,
                                                                         0.1, 1.01))}
    assert rows[0.99]["force_n"] == 0.0
    assert rows[0.9]["force_n"] == 0.5 and rows[0.9]["last_at_or_above"] == 1.5
    assert rows[0.5]["force_n"] == 2.0 and not rows[0.5]["censored"]
    assert rows[0.1]["force_n"] == 2.5 and rows[0.1]["censored"]  # never below on the grid
    assert rows[1.01]["force_n"] is None  # not reached even without a push
    lo = [c - 0.1 for c in curve]
    hi = [min(1.0, c + 0.1) for c in curve]
    r = success_levels(forces, curve, lo, hi, levels=(0.9,))[0]
    assert r["force_ci"] == [0.0, 1.5]  # the rule on the lower and the upper bound
    # order of the input does not matter; NaN levels (no runs) are skipped
    shuffled = success_levels(forces[::-1], curve[::-1], levels=(0.9,))[0]
    assert shuffled["force_n"] == 0.5
    assert success_levels([0.0, 1.0, 2.0], [1.0, math.nan, 0.95], levels=(0.9,))[0][
        "force_n"] == 2.0
