"""Stability sweeps: seeded by run id (worker count does not matter), resumable, summarised."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from locoframe.errors import ConfigError
from locoframe.experiments.stability import run_stability
from locoframe.registry import get_registry

#: Sweeps/searches run on their default backend, MuJoCo.
pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

SWEEP = {"forces": [0.0, 3.0], "start_s": 1.0, "cycles": 2, "indicators": ["cop", "com"]}


def test_sweep_resumes_and_does_not_depend_on_workers(tmp_path) -> None:
    a = run_stability(tmp_path / "a", runs=1, workers=1, **SWEEP)
    assert a["runs"] == 2
    b = run_stability(tmp_path / "a", runs=2, workers=2, **SWEEP)  # resume: adds one per force
    assert b["runs"] == 4
    once = run_stability(tmp_path / "b", runs=2, workers=2, **SWEEP)
    assert once["success"] == b["success"]
    sa = pd.read_parquet(tmp_path / "a" / "samples.parquet").sort_values(
        ["run", "time", "indicator", "component"]).reset_index(drop=True)
    sb = pd.read_parquet(tmp_path / "b" / "samples.parquet").sort_values(
        ["run", "time", "indicator", "component"]).reset_index(drop=True)
    pd.testing.assert_frame_equal(sa, sb)
    lines = (tmp_path / "a" / "index.jsonl").read_text().splitlines()
    assert len(lines) == 4 and len({json.loads(x)["run_id"] for x in lines}) == 4


def test_summary_tables(tmp_path) -> None:
    s = run_stability(tmp_path, runs=2, workers=2, **SWEEP)
    success = pd.read_csv(tmp_path / "success.csv")
    assert list(success["force_n"]) == [0.0, 3.0] and list(success["runs"]) == [2, 2]
    assert success.loc[0, "success"] == 1.0  # no push, the starter gait does not fall
    assert s["success"][0]["success"] == 1.0
    spread = pd.read_parquet(tmp_path / "spread.parquet")
    assert {"force_n", "indicator", "component", "section", "std", "n"} <= set(spread)
    # CoM height is frame-free; x, y (gait frame) exist only inside the mid-stance records' span
    zero = spread[(spread.force_n == 0.0) & (spread.indicator == "com")
                  & (spread.component == "z")]
    assert len(zero) == 6 and (zero["n"] >= 2).all()  # two runs x one cycle or more


def test_resume_with_other_settings_is_refused(tmp_path) -> None:
    run_stability(tmp_path, runs=1, workers=1, **SWEEP)
    with pytest.raises(ConfigError, match="forces"):
        run_stability(tmp_path, runs=1, workers=1, **{**SWEEP, "forces": [1.0]})
