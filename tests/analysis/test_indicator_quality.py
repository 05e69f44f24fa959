"""Indicator quality (analysis.indicator_quality): AUC and Spearman on hand-built cases, the
bootstrap std against a direct resampling, and the ranking on a synthetic sweep."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from locoframe.analysis.indicator_quality import (
    RUN_CODE,
    auc,
    indicator_quality,
    per_run_spread,
    spearman,
    spread_table,
    stratified_auc,
)
from locoframe.analysis.poincare import section_spread


def test_auc_hand_built_cases() -> None:
    assert auc([3, 4, 5], [0, 1, 2]) == 1.0  # perfect separation
    assert auc([0, 1, 2], [3, 4, 5]) == 0.0
    assert auc([1, 1], [1, 1, 1]) == 0.5  # all ties
    # pairs (p, n): (2,1) win, (2,3) loss, (4,1) win, (4,3) win -> 3/4
    assert auc([2, 4], [1, 3]) == 0.75
    # a tie counts one half: (2,2) 0.5, (2,1) 1, (3,2) 1, (3,1) 1 -> 3.5/4
    assert auc([2, 3], [2, 1]) == 0.875
    assert math.isnan(auc([], [1.0]))


def test_stratified_auc_counts_only_pairs_within_a_stratum() -> None:
    # force 0: positive 5 vs negatives 1, 2 (2 wins); force 1: positive 0 vs negative 10 (loss)
    score = [5, 1, 2, 0, 10, 7]
    label = [True, False, False, True, False, True]  # the last one has no negative: no pairs
    stratum = [0, 0, 0, 1, 1, 2]
    value, pairs = stratified_auc(score, label, stratum)
    assert pairs == 3 and value == pytest.approx(2 / 3)
    # pooled, the same data: positives 5, 0, 7 vs negatives 1, 2, 10 -> 2 + 0 + 2 wins of 9
    assert auc([5, 0, 7], [1, 2, 10]) == pytest.approx(4 / 9)


def test_spearman_hand_built_cases() -> None:
    assert spearman([0, 1, 2, 3], [1, 4, 9, 16]) == pytest.approx(1.0)  # monotone, not linear
    assert spearman([0, 1, 2, 3], [3, 2, 1, 0]) == pytest.approx(-1.0)
    # ranks (1,2,3,4) against (2,1,4,3): 1 − 6 Σd² / (n (n² − 1)) = 1 − 6·4/60 = 0.6
    assert spearman([0, 1, 2, 3], [0.2, 0.1, 0.4, 0.3]) == pytest.approx(0.6)
    assert math.isnan(spearman([0, 1], [1, 2])) and math.isnan(spearman([0, 1, 2], [1, 1, 1]))


def _synthetic(seed: int = 0) -> tuple[pd.DataFrame, list[dict]]:
    """Three force levels x 8 runs x 6 cycles; indicator "good" spreads with force and more
    in runs that fall, "flat" does neither. Runs 0-2 fall at forces 1 and 2, after 4 steps of
    a 12-step run (1 Hz, start 0 s: fall at 2.2 s, sampling every 0.1 s)."""
    rng = np.random.default_rng(seed)
    rows, records = [], []
    for k, force in enumerate((0.0, 1.0, 2.0)):
        for r in range(8):
            fell = force > 0 and r < 3
            records.append({"force_index": k, "run": r, "force_n": force, "fell": fell,
                            "fall_time_s": 2.2 if fell else None, "failed": False,
                            "steps_walked": 4 if fell else 12})
            scale = (1 + force) * (3.0 if fell else 1.0)
            for t in np.arange(0.0, 6.0, 0.1):
                if fell and t >= 2.2:
                    break
                section = 0.25 if round(t * 10) % 2 == 0 else 0.75
                for ind, sd in (("good", 0.1 * scale), ("flat", 0.1)):
                    rows.append({"run": k * RUN_CODE + r, "force_n": force, "time": t,
                                 "section": section, "indicator": ind, "component": "x",
                                 "value": 10.0 + rng.normal(0, sd)})
    return pd.DataFrame(rows), records


def test_spread_table_point_values_and_bootstrap_match_direct_resampling() -> None:
    samples, _ = _synthetic()
    table = spread_table(samples, n_boot=300, seed=5)
    ref = section_spread(samples[samples.force_n == 1.0])
    got = table[table.force_n == 1.0].reset_index(drop=True)
    np.testing.assert_allclose(got["std"], ref["std"], rtol=1e-12)
    assert list(got["n"]) == list(ref["n"]) and (got["runs"] == 8).all()
    assert (got["std_lo"] <= got["std"]).all() and (got["std"] <= got["std_hi"]).all()
    # the same resamples of runs, done the slow way: identical interval
    rng = np.random.default_rng([5, 1])  # force index 1
    sub = samples[samples.force_n == 1.0]
    runs = np.unique(sub["run"])
    draws = rng.integers(0, runs.size, size=(300, runs.size))
    g = sub[(sub.indicator == "good") & (sub.section == 0.25)]
    by_run = {r: g[g.run == r]["value"].to_numpy() for r in runs}
    stds = [np.concatenate([by_run[runs[i]] for i in row]).std(ddof=1) for row in draws]
    want = np.quantile(stds, [0.025, 0.975])
    row = got[(got.indicator == "good") & (got.section == 0.25)].iloc[0]
    assert (row["std_lo"], row["std_hi"]) == pytest.approx(tuple(want), rel=1e-9)


def test_per_run_spread_leaves_out_the_last_step_before_a_fall() -> None:
    samples, records = _synthetic()
    pr = per_run_spread(samples, records, frequency_hz=1.0, steps_per_run=12)
    fell = pr[(pr.force_n == 1.0) & (pr.fell) & (pr.indicator == "good") & (pr.section == 0.25)]
    # samples before 2.2 − 0.5 s = 1.7 s at section 0.25: t = 0.0, 0.2, ..., 1.6 -> 9
    assert (fell["n"] == 9).all()


def test_indicator_quality_ranks_the_indicator_that_separates_falls_first() -> None:
    samples, records = _synthetic()
    spread = spread_table(samples, n_boot=100)
    q = indicator_quality(samples, records, spread, frequency_hz=1.0, steps_per_run=12)
    assert list(q["rank"]) == [1, 2, 3, 4]
    assert set(q.iloc[:2]["indicator"]) == {"good"}
    top = q.iloc[0]
    assert top["auc_within_force"] > 0.9 and top["spearman_rho"] == pytest.approx(1.0)
    assert top["pairs_within_force"] == 2 * 3 * 5 and top["runs_fell"] == 6
    flat = q[q.indicator == "flat"]
    assert (flat["auc_within_force"] < 0.9).all()
    # the vectorised AUC equals the reference stratified AUC
    pr = per_run_spread(samples, records, frequency_hz=1.0, steps_per_run=12)
    sel = pr[(pr.indicator == "flat") & (pr.section == 0.75)]
    ref, pairs = stratified_auc(sel["std"], sel["fell"], sel["force_n"])
    row = flat[flat.section == 0.75].iloc[0]
    assert row["auc_within_force"] == pytest.approx(ref) and row["pairs_within_force"] == pairs


def test_auc_lower_bound_shrinks_an_auc_on_few_runs() -> None:
    """The ranking's bound: Wilson's score bound at the AUC's largest variance A (1 − A) / m,
    m the effective minority count 1 / Σ w_k² / min(fell_k, not_k) over the force levels."""
    from locoframe.analysis.indicator_quality import _grouped_auc
    from locoframe.analysis.success import z_value

    def rows(ind, force, fell_stds, kept_stds):
        return [{"indicator": ind, "component": "x", "section": 0.25, "force_n": force,
                 "fell": f, "std": s} for f, ss in ((True, fell_stds), (False, kept_stds))
                for s in ss]
    pr = pd.DataFrame(rows("lucky", 1.0, [2.0], [1.0])
                      + rows("solid", 1.0, [5, 6], [1, 2, 3])  # 6 pairs, minority 2
                      + rows("solid", 2.0, [5, 6, 7, 8], [1]))  # 4 pairs, minority 1
    t = _grouped_auc(pr, ["indicator", "component", "section", "force_n"]).reset_index()
    lucky, solid = (t[t.indicator == name].iloc[0] for name in ("lucky", "solid"))
    z = z_value(0.95)
    assert lucky["auc"] == 1.0 and lucky["n_eff"] == 1.0
    assert lucky["auc_lower"] == pytest.approx(1 / (1 + z * z))  # Wilson at p = 1, n = 1
    n_eff = 1 / (0.6**2 / 2 + 0.4**2 / 1)
    assert solid["auc"] == 1.0 and solid["n_eff"] == pytest.approx(n_eff)
    assert solid["auc_lower"] == pytest.approx(n_eff / (n_eff + z * z))
    assert solid["auc_lower"] > lucky["auc_lower"]


def test_the_ranking_follows_the_lower_bound() -> None:
    samples, records = _synthetic()
    q = indicator_quality(samples, records, spread_table(samples, n_boot=50),
                          frequency_hz=1.0, steps_per_run=12)
    lower = q["auc_lower"].to_numpy(float)
    assert (lower <= q["auc_within_force"].to_numpy(float) + 1e-12).all()
    assert (np.diff(lower[np.isfinite(lower)]) <= 0).all()
