"""Poincaré section detection and per-section spread against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.poincare import (
    SECTIONS,
    SectionDetector,
    section_crossings,
    section_spread,
    unwrap_phase,
)
from locoframe.errors import ConfigError

DT = 1e-3
FREQ = 0.8  # Hz; at t = 5 s and 12.5 s the phase is exactly a cycle boundary, not a section


def _run(detector: SectionDetector, t: np.ndarray, s: np.ndarray) -> list[tuple[float, int, float]]:
    """Feed the detector; return (time, cycle, section) for every reported crossing."""
    out = []
    for ti, si in zip(t.tolist(), s.tolist(), strict=True):
        out.extend((ti, n, sec) for n, sec in detector.update(ti, si))
    return out


def _open_loop(t_end: float) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(round(t_end / DT) + 1) * DT
    return t, np.mod(FREQ * t, 1.0)


def test_sections_constant() -> None:
    assert SECTIONS == (0.125, 0.25, 0.375, 0.625, 0.75, 0.875)


def test_reports_six_sections_per_cycle_at_the_right_times() -> None:
    t, s = _open_loop(12.5)
    got = _run(SectionDetector(start_time=5.0), t, s)
    want = [(n, sec) for n in range(4, 10) for sec in SECTIONS]  # Φ goes from 4.0 to 10.0
    assert [(n, sec) for _, n, sec in got] == want
    for ti, n, sec in got:
        t_exact = (n + sec) / FREQ
        assert 0.0 <= ti - t_exact < DT + 1e-9
        assert ti >= 5.0


def test_cycle_numbers_increase_and_types_are_plain() -> None:
    t, s = _open_loop(4.0)
    got = _run(SectionDetector(), t, s)
    assert len(got) == 6 * 3 + 1  # Φ ends at 3.2: cycles 0–2 complete, then 3.125
    keys = [n + sec for _, n, sec in got]
    assert keys == sorted(keys) and len(set(keys)) == len(keys)
    assert all(type(n) is int and type(sec) is float for _, n, sec in got)


def test_nothing_before_start_time() -> None:
    t, s = _open_loop(3.0)
    assert _run(SectionDetector(start_time=3.5), t, s) == []


def test_start_mid_cycle_and_backward_jitter() -> None:
    det = SectionDetector()
    assert det.update(0.0, 0.3) == []  # first sample never reports
    assert det.update(0.001, 0.2) == []  # 0.25 already passed at the start
    assert det.update(0.002, 0.38) == [(0, 0.375)]
    assert det.update(0.003, 0.37) == []  # small backward step: no wrap
    assert det.update(0.004, 0.38) == []  # 0.375 is not reported twice
    assert det.update(0.005, 0.9) == [(0, 0.625), (0, 0.75), (0, 0.875)]
    assert det.update(0.006, 0.13) == [(1, 0.125)]  # drop > 0.5: wrap
    assert det.unwrapped_phase == pytest.approx(1.13)


def test_first_sample_exactly_at_a_section_is_not_a_crossing() -> None:
    det = SectionDetector()
    assert det.update(0.0, 0.25) == []
    assert det.update(0.001, 0.3) == []  # needs Φ_{k-1} < 0.25: not crossed here
    assert det.update(0.002, 0.375) == [(0, 0.375)]  # n + s* ≤ Φ_k: reached exactly counts


def test_nan_phase_is_skipped() -> None:
    det = SectionDetector()
    det.update(0.0, 0.9)
    assert det.update(0.001, math.nan) == []
    assert det.update(0.002, 0.2) == [(1, 0.125)]


@pytest.mark.parametrize("bad", [(), (0.5, 0.25), (0.25, 1.0), (-0.1,), (0.2, 0.2)])
def test_bad_sections_rejected(bad: tuple[float, ...]) -> None:
    with pytest.raises(ConfigError, match="sections"):
        SectionDetector(sections=bad)


def test_vectorised_crossings_match_detector() -> None:
    rng = np.random.default_rng(20)
    t = np.arange(6000) * DT
    s = np.mod(FREQ * t + 0.37 + 5e-4 * rng.standard_normal(len(t)), 1.0)
    streamed = _run(SectionDetector(), t, s)
    phi = unwrap_phase(s)
    assert np.any(np.diff(phi) < 0)  # the jitter does step backwards
    for sec in SECTIONS:
        k, n, lam = section_crossings(s, sec)
        want = [(ti, c) for ti, c, x in streamed if x == sec]
        assert list(zip(t[k].tolist(), n.tolist(), strict=True)) == want
        assert np.all((lam >= 0) & (lam <= 1))
        crossed = phi[k - 1] + lam * (phi[k] - phi[k - 1])
        np.testing.assert_allclose(crossed, n + sec, atol=1e-12)


def test_unwrap_closed_form() -> None:
    t = np.arange(5000) * DT
    np.testing.assert_allclose(unwrap_phase(np.mod(FREQ * t, 1.0)), FREQ * t, atol=1e-12)


def _random_table(rng: np.random.Generator) -> pd.DataFrame:
    rows = []
    for run in range(4):
        for cycle in range(5):
            for ind, comp in (("cop", "x"), ("cop", "y"), ("omega", "z")):
                for sec in SECTIONS:
                    rows.append((run, cycle, ind, comp, sec, rng.normal(loc=run, scale=2.0)))
    df = pd.DataFrame(rows, columns=["run", "cycle", "indicator", "component", "section", "value"])
    df.loc[rng.random(len(df)) < 0.15, "value"] = np.nan
    return df


def test_section_spread_matches_numpy() -> None:
    df = _random_table(np.random.default_rng(21))
    out = section_spread(df)
    assert list(out.columns) == ["indicator", "component", "section", "std", "mean", "n"]
    assert len(out) == 3 * len(SECTIONS)
    for row in out.itertuples(index=False):
        sel = df[
            (df.indicator == row.indicator)
            & (df.component == row.component)
            & (df.section == row.section)
        ]["value"].to_numpy()
        vals = sel[~np.isnan(sel)]
        assert row.n == len(vals)
        assert row.mean == pytest.approx(np.mean(vals))
        assert row.std == pytest.approx(np.std(vals, ddof=1))


def test_section_spread_small_groups() -> None:
    df = pd.DataFrame(
        {
            "indicator": ["com", "com", "com", "fri", "fri"],
            "component": ["x", "x", "x", "y", "y"],
            "section": [0.25, 0.25, 0.75, 0.25, 0.25],
            "value": [1.0, 3.0, 2.0, 5.0, np.nan],
        }
    )
    out = section_spread(df).set_index(["indicator", "component", "section"])
    assert out.loc[("com", "x", 0.25), "std"] == pytest.approx(math.sqrt(2.0))
    assert out.loc[("com", "x", 0.25), "n"] == 2
    for key in [("com", "x", 0.75), ("fri", "y", 0.25)]:
        assert out.loc[key, "n"] == 1
        assert math.isnan(out.loc[key, "std"])


def test_section_spread_missing_column() -> None:
    with pytest.raises(ConfigError, match="value"):
        section_spread(pd.DataFrame({"indicator": [], "component": [], "section": []}))
