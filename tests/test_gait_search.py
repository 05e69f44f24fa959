"""The gait search writes as it goes and resumes where it stopped, with identical results."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from locoframe.controllers.sine_gait import load_gait
from locoframe.errors import ConfigError
from locoframe.execution import SerialExecutor
from locoframe.experiments.gait_search import SearchRun, run_search, run_searches
from locoframe.registry import get_registry

#: Sweeps/searches run on their default backend, MuJoCo.
pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the default backend (MuJoCo) is not installed")

TINY = {"particles": 4, "horizon_s": 0.3, "workers": 1, "seed": 3, "quiet": True}


def _index(folder) -> list[dict]:
    return [json.loads(x) for x in (folder / "index.jsonl").read_text().splitlines()]


def test_resume_equals_an_uninterrupted_search(tmp_path) -> None:
    straight = run_search(tmp_path / "a", iterations=3, **TINY)
    run_search(tmp_path / "b", iterations=2, **TINY)
    resumed = run_search(tmp_path / "b", iterations=3, **TINY)
    np.testing.assert_array_equal(resumed.g_best, straight.g_best)
    assert resumed.g_fit == straight.g_fit
    rows = sorted(_index(tmp_path / "b"), key=lambda r: r["run_id"])
    assert [r["iteration"] for r in rows] == [i for i in range(3) for _ in range(4)]
    gait = load_gait(tmp_path / "b" / "best.toml")
    assert gait.to_vector() == resumed.g_best.tolist()  # full precision


def test_interrupted_iteration_keeps_its_finished_evaluations(tmp_path) -> None:
    """Killed after two of iteration 1's four evaluations: those two are kept, not redone,
    and the search ends as an uninterrupted one."""
    straight = run_search(tmp_path / "a", iterations=2, **TINY)
    run_search(tmp_path / "b", iterations=1, **TINY)
    for p in (0, 1):  # the runs that had finished when the process was killed
        shutil.copy(tmp_path / "a" / "runs" / f"i00001-p{p:03d}.json", tmp_path / "b" / "runs")
    kept = (tmp_path / "b" / "runs" / "i00001-p000.json").stat().st_mtime_ns
    resumed = run_search(tmp_path / "b", iterations=2, **TINY)
    assert (tmp_path / "b" / "runs" / "i00001-p000.json").stat().st_mtime_ns == kept
    np.testing.assert_array_equal(resumed.g_best, straight.g_best)
    assert len(_index(tmp_path / "b")) == 8


def test_searches_share_one_executor(tmp_path) -> None:
    """Two searches stepped side by side on one executor give what each gives alone."""
    cfg = {k: v for k, v in TINY.items() if k not in ("workers", "quiet")}
    alone = [run_search(tmp_path / f"alone{s}", iterations=2, **{**TINY, "seed": s})
             for s in (1, 2)]
    runs = [SearchRun(tmp_path / f"shared{s}", iterations=2, **{**cfg, "seed": s})
            for s in (1, 2)]
    with runs[0], runs[1]:
        run_searches(runs, SerialExecutor(), quiet=True)
    for a, b in zip(alone, runs, strict=True):
        np.testing.assert_array_equal(a.g_best, b.pso.g_best)


def test_resume_with_other_settings_is_refused(tmp_path) -> None:
    run_search(tmp_path, iterations=1, **TINY)
    with pytest.raises(ConfigError, match="particles"):
        run_search(tmp_path, iterations=2, **{**TINY, "particles": 6})


@pytest.mark.skipif(len(get_registry().classes("backends")) < 2, reason="needs two engines")
def test_a_search_over_several_engines_scores_the_worst(tmp_path) -> None:
    """Fitness of a candidate = the minimum of its fitness on each engine; one evaluation per
    (particle, engine) in the store."""
    engines = sorted(get_registry().classes("backends"))[:2]
    pso = run_search(tmp_path, iterations=1, backends=engines, **TINY)
    rows = _index(tmp_path)
    assert sorted({r["backend"] for r in rows}) == engines and len(rows) == 4 * len(engines)
    per_particle = {}
    for r in rows:
        per_particle.setdefault(r["particle"], []).append(r["fitness"])
    assert pso.g_fit == max(min(v) for v in per_particle.values())


def test_cma_es_search_resumes_identically(tmp_path) -> None:
    """The CMA-ES plugin behind the same search: an interrupted run resumes to the same best."""
    straight = run_search(tmp_path / "a", iterations=3, optimizer="cma", **TINY)
    run_search(tmp_path / "b", iterations=1, optimizer="cma", **TINY)
    resumed = run_search(tmp_path / "b", iterations=3, optimizer="cma", **TINY)
    np.testing.assert_array_equal(resumed.g_best, straight.g_best)
    assert resumed.g_fit == straight.g_fit and resumed.name == "cma"


def test_convergence_is_logged_and_plotted(tmp_path) -> None:
    """One row per iteration: best so far = the running max of the iteration bests, and each
    iteration's mean <= its best (Fig. 2.3's two curves)."""
    run_search(tmp_path, iterations=3, **TINY)
    rows = [line.split(",") for line in
            (tmp_path / "convergence.csv").read_text().splitlines()[1:]]
    assert [int(r[0]) for r in rows] == [0, 1, 2]
    best, it_best, mean = ([float(r[i]) for r in rows] for i in (1, 2, 3))
    assert best == list(np.maximum.accumulate(it_best))
    assert all(m <= b for m, b in zip(mean, it_best, strict=True))
    assert (tmp_path / "convergence.png").stat().st_size > 1000
