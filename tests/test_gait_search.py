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

    def candidates(folder):
        return {r["run_id"]: (r["x"], r["fitness"]) for r in _index(folder)}

    assert candidates(tmp_path / "b") == candidates(tmp_path / "a")  # every one, bit for bit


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


def test_pick_rechecks_the_best_candidates_over_a_longer_horizon(tmp_path) -> None:
    """``pick``: the top candidates walked again over a longer horizon; the written gait is
    the one that does not fall and walks furthest, each figure the walk of that vector."""
    from locoframe.cli import run as cli_run
    from locoframe.controllers.sine import SineController, SineGait, robot_gait_defaults
    from locoframe.experiments.gait_pick import pick_gait
    from locoframe.run import run
    from locoframe.session import Session, resolve_gait

    session = Session("mujoco", "hoap2")
    robust = resolve_gait(session.robot, "robust-0.75hz")[1].to_vector()
    run_search(tmp_path / "s", iterations=1, frequency=0.75, initial=[robust],
               **{**TINY, "horizon_s": 1.0})
    res = pick_gait(tmp_path / "s", duration_s=3.0, top=3, executor="serial",
                    out=tmp_path / "g.toml", command="test")
    cands = res["candidates"]
    assert len(cands) == 3 and len({tuple(c["x"]) for c in cands}) == 3
    assert [c["fitness"] for c in cands] == sorted((c["fitness"] for c in cands), reverse=True)
    defaults = robot_gait_defaults(session.robot)
    for c in cands:  # each re-check is the walk of that vector
        gait = SineGait.from_vector(c["x"], frequency_hz=0.75, **defaults)
        want = run(session.backend, session.robot, SineController({"gait": gait}),
                   duration_s=3.0, seed=0, stepping="step")
        assert c["recheck"]["mujoco"]["forward_m"] == want.forward_m
        assert c["walks"] == (not want.fell)
    walking = [c for c in cands if c["walks"]]
    assert any(c["x"] == robust for c in walking)  # the robust gait walks 3 s
    win = max(walking, key=lambda c: c["recheck_forward_m"])
    assert res["picked"]["x"] == win["x"]
    text = (tmp_path / "g.toml").read_text()
    assert "# re-checked: 3 s, seed 0, no fall" in text and "# command: test" in text
    assert load_gait(tmp_path / "g.toml").to_vector() == win["x"]
    session.close()
    with pytest.raises(ConfigError, match=r"config\.json"):
        cli_run(["pick", str(tmp_path / "nothing")])


def test_a_forward_fall_scores_only_what_was_walked_before_it(tmp_path) -> None:
    """The fitness of every evaluation of a real search is max(forward − h, 0) × survived for
    a walk that fell (h: the torso origin's standing height, the furthest a fall carries it
    forward) and max(forward, 0) × survived for one that did not; the search, seeded with the
    HOAP-2's default gait, has walks of both kinds."""
    from locoframe.experiments.gait_search import walk_fitness
    from locoframe.robot import load_robot

    hoap2 = load_robot(get_registry().robot_path("hoap2"))
    h = hoap2.standing_base_height()
    walker = load_gait(hoap2.gaits_dir / f"{hoap2.spec.default_gait}.toml").to_vector()
    run_search(tmp_path, iterations=2, frequency=0.75, initial=[walker],
               **{**TINY, "particles": 6, "horizon_s": 4.0})
    rows = _index(tmp_path)
    assert {r["fell"] for r in rows} == {True, False}
    assert any(r["fell"] and r["forward_m"] > 0.0 for r in rows)  # the old rule would credit it
    for r in rows:
        credited = r["forward_m"] - h if r["fell"] else r["forward_m"]
        assert r["fitness"] == pytest.approx(max(credited, 0.0) * r["sim_time_s"] / 4.0,
                                             rel=1e-12, abs=1e-15)
    assert walk_fitness(0.8, True, 0.5, 1.0) == 0.0
    assert walk_fitness(1.5, True, 0.5, 1.0) == 0.25
    assert walk_fitness(0.8, False, 1.0, 1.0) == 0.8


def test_the_default_frequency_is_1_hz_at_the_robots_leg_length(tmp_path) -> None:
    """Without a frequency a search runs at 1.0 Hz sqrt(0.2405 m / l) (equal Froude number
    with the HOAP-2 at 1.0 Hz), rounded to 0.01 Hz: the HOAP-2 gets 1.0 Hz back, the ToddlerBot
    its own; best.toml and config.json carry it."""
    import math

    from locoframe.controllers.gait_bounds import leg_geometry
    from locoframe.robot import load_robot

    for name in ("hoap2", "toddlerbot"):
        robot = load_robot(get_registry().robot_path(name))
        want = round(1.0 * math.sqrt(0.2405 / leg_geometry(robot)[1]), 2)
        run_search(tmp_path / name, iterations=1, robot=name, **{**TINY, "particles": 2})
        assert load_gait(tmp_path / name / "best.toml").frequency_hz == want
        assert json.loads((tmp_path / name / "config.json").read_text())["frequency_hz"] == want
        assert (want == 1.0) == (name == "hoap2")
