"""``search --protocol thesis`` (the thesis' §2.3 as written, read back from config.json) and
``--servo`` (the servo model reaches the engine that walks the candidates). Tiny MuJoCo runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from locoframe.cli import run as cli_run
from locoframe.execution.executors import worker_session
from locoframe.experiments.gait_search import (
    THESIS_PROTOCOL,
    SearchRun,
    evaluate,
    search_bounds,
    search_preset,
)
from locoframe.registry import get_registry

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="MuJoCo is not installed")


def test_thesis_preset_is_section_2_3() -> None:
    kw = search_preset("thesis")
    assert (kw["particles"], kw["iterations"], kw["horizon_s"]) == (100, 400, 60.0)
    assert kw["amplitude_scale"] == 1.0 and kw["fitness"] == "distance"
    assert kw["seeded_fraction"] == 0.0
    assert kw["pso"] == {"inertia0": 1.2, "inertia_decay": 0.998, "c1": 2.0, "c2": 2.0,
                         "wall_damping": 0.6, "v_max_fraction": None}
    # Table 2.1 in degrees: hip roll 20, hip pitch 60, knee 60, ankle pitch 30 (scale 1)
    _, hi, _ = search_bounds(kw["amplitude_scale"])
    np.testing.assert_allclose(np.degrees(hi[[0, 1, 3, 6]]), [20, 60, 60, 30])
    assert search_preset("thesis", particles=8, horizon_s=None)["particles"] == 8


def test_thesis_protocol_written_to_config(tmp_path, capsys) -> None:
    out = tmp_path / "s"
    code = cli_run(["search", "--protocol", "thesis", "--servo", "velocity-limited",
                 "--frequency", "0.75", "--out", str(out), "--particles", "3",
                 "--iterations", "1", "--executor", "serial", "--json"])
    assert code == 0, capsys.readouterr().err
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["protocol"] == "thesis" and cfg["servo"] == "velocity-limited"
    assert cfg["amplitude_scale"] == 1.0 and cfg["horizon_s"] == 60.0
    assert (cfg["particles"], cfg["iterations"]) == (3, 1)  # given over the preset
    assert cfg["pso"] == THESIS_PROTOCOL["pso"] and cfg["seeded_fraction"] == 0.0
    assert cfg["fitness_rule"].startswith("euclidean distance")
    for path in (out / "runs").glob("*.json"):  # fitness = distance at the end or the fall
        run = json.loads(path.read_text())
        assert run["fitness"] == pytest.approx(np.hypot(run["forward_m"], run["lateral_m"]),
                                               rel=1e-12)


def test_servo_option_reaches_the_backend(tmp_path) -> None:
    runs = {servo: SearchRun(tmp_path / servo, particles=2, iterations=1, horizon_s=1.0,
                             servo=servo, fitness="distance", amplitude_scale=1.0)
            for servo in ("pd", "velocity-limited")}
    results = {}
    for servo, run in runs.items():
        spec = run.workers["mujoco"]
        assert spec.settings == {"servo": servo}
        session = worker_session(spec)  # what a worker loads
        assert session.backend.describe()["servo"].startswith(servo)
        x = run.pso.ask()[0].tolist()
        results[servo] = evaluate(session, (x, 0.75, 1.0, 0, "distance"))
    # the same candidate walks differently under the two laws
    assert results["pd"]["forward_m"] != results["velocity-limited"]["forward_m"]


def test_pick_rewalks_with_the_searchs_servo(tmp_path) -> None:
    """pick's re-walk at the search's own horizon and seed reproduces the search's walk
    (forward distance bit for bit) only under the same servo model."""
    from locoframe.experiments.gait_pick import pick_gait
    from locoframe.experiments.gait_search import run_search

    out = tmp_path / "vl"
    run_search(out, particles=2, iterations=1, horizon_s=1.0, workers=1, quiet=True,
               servo="velocity-limited", fitness="distance", amplitude_scale=1.0)
    res = pick_gait(out, duration_s=1.0, top=2, executor="serial")
    runs = {(r["iteration"], r["particle"]): r for r in
            (json.loads(p.read_text()) for p in (out / "runs").glob("*.json"))}
    for c in res["candidates"]:
        walked = runs[(c["iteration"], c["particle"])]
        assert c["recheck"]["mujoco"]["forward_m"] == walked["forward_m"]


def test_cli_budget_is_the_preset_with_the_options_given_over_it() -> None:
    from locoframe.commands.search import SearchConfig, _budget

    cfg = SearchConfig.model_validate({"out": "x", "protocol": "thesis"})
    b = _budget(cfg)
    assert (b["particles"], b["iterations"], b["horizon_s"]) == (100, 400, 60.0)
    assert b["protocol"] == "thesis" and b["fitness"] == "distance"
    b = _budget(SearchConfig.model_validate({"out": "x", "protocol": "thesis", "duration": 5}))
    assert (b["particles"], b["horizon_s"]) == (100, 5.0)
    plain = _budget(SearchConfig.model_validate({"out": "x"}))  # no preset: the options
    assert plain == {"particles": 40, "iterations": 100, "horizon_s": 10.0}
