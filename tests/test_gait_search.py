"""The gait search writes as it goes and resumes where it stopped, with identical results."""

from __future__ import annotations

import json

import numpy as np
import pytest

from locoframe.controllers.sine_gait import load_gait
from locoframe.errors import ConfigError
from locoframe.experiments.gait_search import run_search
from locoframe.registry import get_registry

#: Sweeps/searches run on their default backend, MuJoCo.
pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

TINY = {"particles": 4, "horizon_s": 0.3, "workers": 1, "seed": 3, "quiet": True}


def test_resume_equals_an_uninterrupted_search(tmp_path) -> None:
    straight = run_search(tmp_path / "a", iterations=3, **TINY)
    run_search(tmp_path / "b", iterations=2, **TINY)
    resumed = run_search(tmp_path / "b", iterations=3, **TINY)
    np.testing.assert_array_equal(resumed.g_best, straight.g_best)
    assert resumed.g_fit == straight.g_fit
    rows = [json.loads(x) for x in (tmp_path / "b" / "evaluations.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [i for i in range(3) for _ in range(4)]
    gait = load_gait(tmp_path / "b" / "best.toml")
    assert gait.to_vector() == resumed.g_best.tolist()  # full precision


def test_interrupted_iteration_is_redone(tmp_path) -> None:
    run_search(tmp_path, iterations=1, **TINY)
    log = tmp_path / "evaluations.jsonl"
    stray = json.loads(log.read_text().splitlines()[0]) | {"iteration": 1}
    log.write_text(log.read_text() + json.dumps(stray) + "\n")  # killed mid-iteration 1
    run_search(tmp_path, iterations=2, **TINY)
    rows = [json.loads(x) for x in log.read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [0] * 4 + [1] * 4


def test_resume_with_other_settings_is_refused(tmp_path) -> None:
    run_search(tmp_path, iterations=1, **TINY)
    with pytest.raises(ConfigError, match="particles"):
        run_search(tmp_path, iterations=2, **{**TINY, "particles": 6})
