"""Indicator quality (thesis §5.4.1): which indicator best reflects the loss of stability?

For every indicator component at every Poincaré section (docs/stability.md §3):

* **spread against force**: the std (ddof = 1) and n of the samples of all runs of a force
  level (as ``section_spread``), with a percentile bootstrap interval over *runs* (the samples
  of one run are not independent, so runs, not samples, are resampled): :func:`spread_table`;
* **rank correlation with force**: Spearman's ρ between the force and that std over the force
  levels where the std exists (the thesis: "a high correlation between the level of external
  force and the standard deviation");
* **fall separation**: the AUC of the per-run spread (the std over one run's cycles at that
  section) between runs that fall and runs that do not, counted over pairs of runs *at the same
  force* (``auc_within_force``: the force alone explains nothing there), and over all pairs
  (``auc_pooled``). The samples of the last step (half cycle) before a fall are left out: there
  the robot is already falling, and every indicator separates trivially. AUC = 0.5 is chance,
  1 means every run that fell had a larger spread than every run at its force that did not.

The ranking orders the rows by ``auc_lower``, a lower 95 % bound of ``auc_within_force`` that
shrinks an AUC resting on few runs (higher first; rows without one — no falls, or no run pair —
last), then by the AUC, the number of pairs behind it and ρ; a row with neither an AUC nor a ρ
(e.g. every run fell within its first cycles) has no data to rank: its rank is None, after
every ranked row. The bound is Wilson's score bound with the AUC's largest possible variance, A
(1 − A) / min(m, n) for m runs that fell and n that did not (Birnbaum and Klose 1957), combined
over the force levels with the pairs' weights w_k: the effective count is 1 / Σ w_k² / min(m_k,
n_k). So an AUC of 1 over a single pair (bound 0.21) ranks below 0.87 over 186 pairs
(bound 0.59; a 20-run sweep).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from locoframe.analysis.poincare import SPREAD_KEYS, section_spread
from locoframe.analysis.success import wilson_bounds

#: Bootstrap resamples for the std intervals.
N_BOOT = 1000
#: Samples of a run in the last this many steps (half cycles) before its fall are left out of
#: its per-run spread.
EXCLUDE_STEPS_BEFORE_FALL = 1.0
#: The run code of the samples tables: force index * RUN_CODE + run index.
RUN_CODE = 100_000


def rank(values: Sequence[float]) -> np.ndarray:
    """Average ranks (1-based; ties share their mean rank)."""
    return pd.Series(np.asarray(values, dtype=float)).rank(method="average").to_numpy()


def spearman(x: Sequence[float], y: Sequence[float]) -> float:
    """Spearman's ρ (Pearson correlation of average ranks) over the pairs where both are
    finite; NaN with fewer than 3 pairs or a constant side."""
    a, b = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3:
        return math.nan
    ra, rb = rank(a[ok]), rank(b[ok])
    if ra.std() == 0 or rb.std() == 0:
        return math.nan
    return float(np.corrcoef(ra, rb)[0, 1])


def mann_whitney_u(positive: Sequence[float], negative: Sequence[float]) -> float:
    """U = #{(p, n): p > n} + #{p = n} / 2 over all pairs."""
    p, n = np.asarray(positive, dtype=float), np.asarray(negative, dtype=float)
    if p.size == 0 or n.size == 0:
        return math.nan
    r = rank(np.concatenate([p, n]))
    return float(r[: p.size].sum() - p.size * (p.size + 1) / 2)


def auc(positive: Sequence[float], negative: Sequence[float]) -> float:
    """P(a positive scores above a negative) + P(tie) / 2; NaN if either side is empty."""
    p, n = np.asarray(positive, dtype=float), np.asarray(negative, dtype=float)
    if p.size == 0 or n.size == 0:
        return math.nan
    return mann_whitney_u(p, n) / (p.size * n.size)


def stratified_auc(score: Sequence[float], label: Sequence[bool], stratum: Sequence[Any]
                   ) -> tuple[float, int]:
    """AUC over the (positive, negative) pairs within the same stratum, and the number of
    pairs: Σ U_s / Σ n⁺_s n⁻_s. NaN scores are left out."""
    df = pd.DataFrame({"s": np.asarray(score, dtype=float), "y": np.asarray(label, dtype=bool),
                       "g": list(stratum)}).dropna(subset=["s"])
    u = pairs = 0.0
    for _, g in df.groupby("g", sort=False):
        pos, neg = g["s"][g["y"]].to_numpy(), g["s"][~g["y"]].to_numpy()
        if pos.size and neg.size:
            u += mann_whitney_u(pos, neg)
            pairs += pos.size * neg.size
    return (u / pairs if pairs else math.nan), int(pairs)


def spread_table(samples: pd.DataFrame, *, confidence: float = 0.95, n_boot: int = N_BOOT,
                 seed: int = 0) -> pd.DataFrame:
    """Per (force_n, indicator, component, section): ``std, mean, n`` (as ``section_spread``),
    ``runs`` (runs with a sample there) and ``std_lo, std_hi`` (percentile bootstrap over the
    runs of the force level; seeded by (seed, force index))."""
    out = []
    for k, (force, df) in enumerate(samples.groupby("force_n", sort=True)):
        point = section_spread(df)
        lo, hi, runs = _bootstrap_std(df, point, confidence, n_boot,
                                      np.random.default_rng([seed, k]))
        out.append(point.assign(force_n=force, runs=runs, std_lo=lo, std_hi=hi))
    cols = ["force_n", *SPREAD_KEYS, "std", "std_lo", "std_hi", "mean", "n", "runs"]
    if not out:
        return pd.DataFrame(columns=cols)
    return pd.concat(out, ignore_index=True)[cols]


def _bootstrap_std(df: pd.DataFrame, point: pd.DataFrame, confidence: float, n_boot: int,
                   rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bootstrap (over runs) interval of the pooled std of every group of ``point``, from the
    per-run sums of each group: one count matrix (resamples × runs) serves every group."""
    keys = list(SPREAD_KEYS)
    d = df[[*keys, "run", "value"]].copy()
    d["value"] = pd.to_numeric(d["value"]).astype(float)
    d = d.dropna(subset=["value"])
    gid = point[keys].reset_index(drop=True).reset_index().rename(columns={"index": "g"})
    d = d.merge(gid, on=keys, how="inner")
    d["value"] -= d.groupby("g")["value"].transform("mean")  # centred: exact sums of squares
    d["sq"] = d["value"] ** 2
    runs = np.unique(d["run"].to_numpy())
    G, R = len(point), runs.size
    lo, hi = np.full(G, np.nan), np.full(G, np.nan)
    n_runs = np.zeros(G, dtype=np.int64)
    if R == 0:
        return lo, hi, n_runs
    d["r"] = np.searchsorted(runs, d["run"].to_numpy())
    agg = d.groupby(["r", "g"]).agg(n=("value", "size"), s1=("value", "sum"), s2=("sq", "sum"))
    stats = np.zeros((3, R, G))
    r_idx, g_idx = (agg.index.get_level_values(i).to_numpy() for i in (0, 1))
    for i, col in enumerate(("n", "s1", "s2")):
        stats[i, r_idx, g_idx] = agg[col].to_numpy()
    n_runs = (stats[0] > 0).sum(axis=0)
    draws = rng.integers(0, R, size=(n_boot, R))
    counts = np.bincount((np.arange(n_boot)[:, None] * R + draws).ravel(),
                         minlength=n_boot * R).reshape(n_boot, R).astype(float)
    N, S1, S2 = (counts @ stats[i] for i in range(3))
    with np.errstate(invalid="ignore", divide="ignore"):
        var = np.where(N >= 2, (S2 - S1 * S1 / N) / (N - 1), np.nan)
    std = np.sqrt(np.clip(var, 0, None))
    alpha = 1 - confidence
    enough = np.isfinite(std).mean(axis=0) >= 0.5  # a std in at least half the resamples
    if enough.any():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            q = np.nanquantile(std[:, enough], [alpha / 2, 1 - alpha / 2], axis=0)
        lo[enough], hi[enough] = q
    return lo, hi, n_runs


def per_run_spread(samples: pd.DataFrame, records: Iterable[dict[str, Any]], *,
                   frequency_hz: float, steps_per_run: int,
                   exclude_steps: float = EXCLUDE_STEPS_BEFORE_FALL) -> pd.DataFrame:
    """Per (run, indicator, component, section) of the valid runs: ``force_n``, ``fell``
    (fell before its last step: ``steps_walked < steps_per_run``), ``std`` (ddof = 1, over the
    run's cycles; NaN below 2 samples) and ``n``, leaving out a falling run's samples of its
    last ``exclude_steps`` steps before the fall."""
    meta = pd.DataFrame([
        {"run": r["force_index"] * RUN_CODE + r["run"],
         "fell": r["steps_walked"] < steps_per_run,
         "cutoff": (r["fall_time_s"] - exclude_steps * 0.5 / frequency_hz
                    if r["fell"] and r.get("fall_time_s") is not None else math.inf)}
        for r in records if not r.get("failed") and r.get("steps_walked") is not None])
    keys = ["run", "force_n", *SPREAD_KEYS]
    if meta.empty or samples.empty:
        return pd.DataFrame(columns=[*keys, "fell", "std", "n"])
    d = samples[[*keys, "time", "value"]].merge(meta, on="run", how="inner")
    d = d[d["time"] < d["cutoff"]]
    d = d.assign(value=pd.to_numeric(d["value"]).astype(float))
    g = d.groupby([*keys, "fell"], sort=True, observed=True)["value"]
    return g.agg(std="std", n="count").reset_index()


def _grouped_auc(pr: pd.DataFrame, by: list[str]) -> pd.DataFrame:
    """Per group of ``by``: Mann–Whitney U (sum of positives' average ranks minus its
    minimum) and pairs, from one grouped rank; summed per (indicator, component, section)."""
    keys = list(SPREAD_KEYS)
    d = pr.assign(rk=pr.groupby(by, observed=True)["std"].rank(method="average"))
    d = d.assign(rpos=d["rk"].where(d["fell"], 0.0), pos=d["fell"].astype(float))
    g = d.groupby(by, observed=True).agg(n=("std", "size"), pos=("pos", "sum"),
                                         rpos=("rpos", "sum")).reset_index()
    g["u"] = g["rpos"] - g["pos"] * (g["pos"] + 1) / 2
    g["pairs"] = g["pos"] * (g["n"] - g["pos"])
    g["minority"] = np.minimum(g["pos"], g["n"] - g["pos"])
    t = g.groupby(keys, observed=True)[["u", "pairs"]].sum()
    t["auc"] = (t["u"] / t["pairs"]).where(t["pairs"] > 0)
    # the effective count of the AUC's variance bound (module docstring)
    mixed = g[g["pairs"] > 0]
    w = mixed["pairs"] / mixed.groupby(keys, observed=True)["pairs"].transform("sum")
    inv = mixed.assign(inv=w * w / mixed["minority"]).groupby(keys, observed=True)["inv"].sum()
    t["n_eff"] = (1.0 / inv).reindex(t.index)
    t["auc_lower"] = wilson_bounds(t["auc"].to_numpy(float), t["n_eff"].to_numpy(float))[0]
    return t


def _grouped_spearman(spread: pd.DataFrame) -> pd.Series:
    """Spearman's ρ of std against force per (indicator, component, section), over the force
    levels with a finite std (NaN below 3 levels or for a constant side)."""
    keys = list(SPREAD_KEYS)
    d = spread[np.isfinite(spread["std"].to_numpy(dtype=float))]
    g = d.groupby(keys, observed=True)
    d = d.assign(x=g["force_n"].rank(method="average"), y=g["std"].rank(method="average"))
    d = d.assign(xx=d["x"] ** 2, yy=d["y"] ** 2, xy=d["x"] * d["y"])
    m = d.groupby(keys, observed=True).agg(n=("x", "size"), x=("x", "mean"), y=("y", "mean"),
                                           xx=("xx", "mean"), yy=("yy", "mean"),
                                           xy=("xy", "mean"))
    vx, vy = m["xx"] - m["x"] ** 2, m["yy"] - m["y"] ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = (m["xy"] - m["x"] * m["y"]) / np.sqrt(vx * vy)
    ok = (m["n"] >= 3) & (vx > 1e-12) & (vy > 1e-12)
    return rho.where(ok).clip(-1, 1)


def indicator_quality(samples: pd.DataFrame, records: Sequence[dict[str, Any]],
                      spread: pd.DataFrame, *, frequency_hz: float, steps_per_run: int,
                      exclude_steps: float = EXCLUDE_STEPS_BEFORE_FALL) -> pd.DataFrame:
    """One row per (indicator, component, section), ranked (module docstring): ``rank,
    indicator, component, section, spearman_rho, levels, std_first, std_last, spread_ratio,
    auc_within_force, auc_lower, pairs_within_force, auc_pooled, runs_fell, runs_kept``."""
    keys = list(SPREAD_KEYS)
    cols = ["rank", *keys, "spearman_rho", "levels", "std_first", "std_last",
            "spread_ratio", "auc_within_force", "auc_lower", "pairs_within_force",
            "auc_pooled", "runs_fell", "runs_kept"]
    if spread.empty:
        return pd.DataFrame(columns=cols)
    finite = spread[np.isfinite(spread["std"].to_numpy(dtype=float))].sort_values("force_n")
    fg = finite.groupby(keys, observed=True)["std"]
    q = pd.DataFrame(index=spread.groupby(keys, observed=True).size().index)
    q["spearman_rho"] = _grouped_spearman(spread)
    q["levels"] = fg.size()
    q["std_first"], q["std_last"] = fg.first(), fg.last()
    q["levels"] = q["levels"].fillna(0).astype(int)
    with np.errstate(invalid="ignore", divide="ignore"):
        q["spread_ratio"] = (q["std_last"] / q["std_first"]).where(q["std_first"] > 0)
    pr = per_run_spread(samples, records, frequency_hz=frequency_hz,
                        steps_per_run=steps_per_run, exclude_steps=exclude_steps)
    pr = pr[np.isfinite(pr["std"].to_numpy(dtype=float))]
    if pr.empty:
        q["auc_within_force"], q["auc_lower"], q["pairs_within_force"] = np.nan, np.nan, 0
        q["auc_pooled"], q["runs_fell"], q["runs_kept"] = np.nan, 0, 0
    else:
        within, pooled = _grouped_auc(pr, [*keys, "force_n"]), _grouped_auc(pr, keys)
        q["auc_within_force"], q["auc_lower"] = within["auc"], within["auc_lower"]
        q["pairs_within_force"] = within["pairs"].reindex(q.index).fillna(0).astype(int)
        q["auc_pooled"] = pooled["auc"]
        counts = pr.groupby(keys, observed=True)["fell"].agg(["sum", "size"])
        q["runs_fell"] = counts["sum"].reindex(q.index).fillna(0).astype(int)
        q["runs_kept"] = counts["size"].reindex(q.index).fillna(0).astype(int)
    q = q.reset_index()
    q["section"] = q["section"].astype(float)
    q["has_data"] = q[["auc_within_force", "auc_pooled", "spearman_rho"]].notna().any(axis=1)
    q = q.sort_values(["has_data", "auc_lower", "auc_within_force", "pairs_within_force",
                       "spearman_rho", *keys],
                      ascending=[False, False, False, False, False, True, True, True],
                      na_position="last", kind="stable").reset_index(drop=True)
    q.insert(0, "rank", pd.Series([i + 1 if ok else None for i, ok in enumerate(q["has_data"])],
                                  dtype=object))
    return q[cols]
