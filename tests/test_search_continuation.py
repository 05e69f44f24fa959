"""CMA-ES restarts and step size (``--sigma0``, ``--restarts``, ``--stall``), the amplitude
bound on the command line and ``search --protocol continuation`` (docs/servo_and_gaits.md §16).
The optimiser on closed-form functions; the search in tiny MuJoCo runs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from locoframe.cli import run as cli_run
from locoframe.errors import ConfigError
from locoframe.experiments.gait_search import (
    CONTINUATION_PROTOCOL,
    run_search,
    search_bounds,
    search_preset,
)
from locoframe.optimize.cmaes import CMAES
from locoframe.registry import get_registry

LO, HI = np.zeros(3), np.array([1.0, 2.0, 4.0])


def _cma(**kw) -> CMAES:
    return CMAES(LO, HI, np.random.default_rng(5), population=6,
                 initial=np.array([[0.2, 0.4, 0.8]]), **kw)


def _run(es: CMAES, f, iterations: int) -> list[np.ndarray]:
    asked = []
    for _ in range(iterations):
        x = es.ask()
        asked.append(x)
        es.tell(np.array([f(v) for v in x]))
    return asked


def test_no_restart_leaves_the_search_as_it_was() -> None:
    """Restarts allowed but none triggered (a sphere improves every few iterations, no stall
    given): the same candidates as the plain strategy, bit for bit."""
    def sphere(x):
        return -float(np.sum((x - 0.3) ** 2))

    plain = _run(_cma(), sphere, 6)
    allowed = _run(_cma(restarts=5), sphere, 6)
    for a, b in zip(plain, allowed, strict=True):
        np.testing.assert_array_equal(a, b)


def test_a_stall_restarts_from_the_best_so_far_with_sigma0() -> None:
    """A fitness that falls with every iteration never improves the strategy's best: with
    stall = 2 a restart follows two iterations without progress, up to ``restarts``; each new
    strategy is centred on the best so far (normalised) with the step sigma0 again."""
    es = _cma(sigma0=0.1, restarts=2, stall=2)

    def worse(x):  # lower every iteration, a slope in x within one
        return -float(es.iteration) + 1e-3 * float(x[0])

    _run(es, worse, 2)
    assert es.restarted == 0  # iteration 0 sets the best, iteration 1: one without progress
    _run(es, worse, 1)
    assert es.restarted == 1
    np.testing.assert_allclose(es.es.mean, (es.g_best - LO) / (HI - LO), rtol=0, atol=1e-12)
    assert es.es.sigma == pytest.approx(0.1)
    assert es.g_fit == pytest.approx(1e-3 * es.g_best[0])  # the best is of iteration 0
    _run(es, worse, 6)
    assert es.restarted == 2  # at most ``restarts``
    assert es.state()["restarts"] == 2


def test_restarts_replay_on_resume() -> None:
    """A state saved after restarts resumes on the same candidates as the uninterrupted run."""
    rng = np.random.default_rng(0)
    noise = rng.random(200)

    def rough(x):  # deterministic, many ties broken by position: restarts happen
        return float(np.round(noise[int(1e3 * x[0]) % 200], 1))

    straight = _cma(sigma0=0.05, restarts=4, stall=1)
    asked = _run(straight, rough, 8)
    assert straight.restarted > 0
    half = _cma(sigma0=0.05, restarts=4, stall=1)
    _run(half, rough, 4)
    resumed = _cma(sigma0=0.05, restarts=4, stall=1)
    resumed.restore(json.loads(json.dumps(half.state())))
    rest = _run(resumed, rough, 4)
    for a, b in zip(asked[4:], rest, strict=True):
        np.testing.assert_array_equal(a, b)
    assert resumed.restarted == straight.restarted


@pytest.mark.parametrize("bad", [{"sigma0": 0.0}, {"sigma0": 1.5}, {"restarts": -1},
                                 {"stall": 0}])
def test_bad_cma_settings_are_refused(bad) -> None:
    with pytest.raises(ConfigError):
        _cma(**bad)


def test_unknown_cma_setting_is_named() -> None:
    from locoframe.config import validate
    from locoframe.optimize.cmaes import CMASettings

    with pytest.raises(ConfigError, match=r"unknown key.*sigma0"):
        validate(CMASettings, {"sigmo": 0.1})


def test_continuation_preset() -> None:
    kw = search_preset("continuation")
    assert kw["optimizer"] == "cma" and kw["amplitude_scale"] == 1.0
    assert kw["cma"] == CONTINUATION_PROTOCOL["cma"] and kw["horizon_s"] == 20.0
    _, hi, _ = search_bounds(kw["amplitude_scale"])  # Table 2.1's amplitudes, degrees
    np.testing.assert_allclose(np.degrees(hi[[0, 1, 3, 6]]), [20, 60, 60, 30])
    merged = search_preset("continuation", cma={"stall": 3}, particles=4)
    assert merged["cma"] == {**CONTINUATION_PROTOCOL["cma"], "stall": 3}
    assert merged["particles"] == 4


mujoco = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                            reason="MuJoCo is not installed")


@mujoco
def test_continuation_is_recorded_and_starts_at_the_gait(tmp_path, capsys) -> None:
    out = tmp_path / "c"
    code = cli_run(["search", "--protocol", "continuation", "--initial-gaits", "mujoco-0.75hz",
                    "--frequency", "0.75", "--particles", "3", "--iterations", "1",
                    "--duration", "0.5", "--stall", "4", "--executor", "serial",
                    "--out", str(out), "--json"])
    assert code == 0, capsys.readouterr().err
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["protocol"] == "continuation" and cfg["optimizer"] == "cma"
    assert cfg["cma"] == {**CONTINUATION_PROTOCOL["cma"], "stall": 4}  # every field
    assert cfg["amplitude_scale"] == 1.0 and cfg["horizon_s"] == 0.5
    from locoframe.robot import load_robot
    from locoframe.session import resolve_gait

    robot = load_robot(get_registry().robot_path("hoap2"))
    x0 = np.array(resolve_gait(robot, "mujoco-0.75hz")[1].to_vector())
    lo, hi, _ = search_bounds(1.0)
    xs = np.array([json.loads(p.read_text())["x"] for p in (out / "runs").glob("*.json")])
    # sigma0 = 0.05 of every range: candidates within a few steps of the gait
    assert np.all(np.abs(xs - x0) <= 6 * 0.05 * (hi - lo))
    assert not np.all(xs == x0)


@mujoco
def test_amplitude_scale_option_sets_the_bounds(tmp_path, capsys) -> None:
    out = tmp_path / "a"
    code = cli_run(["search", "--amplitude-scale", "0.2", "--frequency", "0.75",
                    "--particles", "6", "--iterations", "1", "--duration", "0.2",
                    "--executor", "serial", "--out", str(out), "--json"])
    assert code == 0, capsys.readouterr().err
    assert json.loads((out / "config.json").read_text())["amplitude_scale"] == 0.2
    _, hi, _ = search_bounds(0.2)
    amp = [0, 1, 3, 6]
    for p in (out / "runs").glob("*.json"):
        x = np.array(json.loads(p.read_text())["x"])
        assert np.all(x[amp] <= hi[amp] + 1e-12)
    np.testing.assert_allclose(np.degrees(hi[amp]), [4, 12, 12, 6])


@mujoco
@pytest.mark.parametrize("words, field", [
    (["--sigma0", "0.1"], "optimizer"),
    (["--protocol", "continuation"], "initial_gaits"),
    (["--amplitude-scale", "0"], "amplitude_scale"),
    (["--optimizer", "cma", "--stall", "0"], "stall"),
    (["--bound", "hip_roll.amplitude=0.2:0.5"], "bounds.hip_roll.amplitude"),
    (["--bound", "hip_roll.amplitude"], "bound"),
])
def test_bad_options_are_one_line_and_run_nothing(tmp_path, capsys, words, field) -> None:
    from locoframe import cli

    out = tmp_path / "x"
    with pytest.raises(SystemExit) as exit_:
        cli.main(["search", "--out", str(out), *words])
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and field in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()


@mujoco
def test_search_with_restarts_resumes_identically(tmp_path) -> None:
    """Restarts inside a search (stall 1): an interrupted search resumes to the same
    candidates, bit for bit."""
    tiny = {"particles": 4, "horizon_s": 0.3, "workers": 1, "seed": 3, "quiet": True,
            "optimizer": "cma", "cma": {"sigma0": 0.1, "restarts": 3, "stall": 1},
            "amplitude_scale": 1.0}
    straight = run_search(tmp_path / "a", iterations=4, **tiny)
    assert straight.restarted > 0
    run_search(tmp_path / "b", iterations=2, **tiny)
    resumed = run_search(tmp_path / "b", iterations=4, **tiny)
    assert resumed.restarted == straight.restarted

    def candidates(folder):
        rows = [json.loads(x) for x in (folder / "index.jsonl").read_text().splitlines()]
        return {r["run_id"]: (r["x"], r["fitness"]) for r in rows}

    assert candidates(tmp_path / "b") == candidates(tmp_path / "a")


@mujoco
def test_a_narrowed_bound_is_recorded_and_kept(tmp_path, capsys) -> None:
    """--bound puts a floor under the hip-roll amplitude: recorded in config.json, every
    candidate inside it, and a start gait below it is lifted onto it."""
    out = tmp_path / "b"
    code = cli_run(["search", "--optimizer", "cma", "--initial-gaits", "mujoco-0.75hz",
                    "--bound", "hip_roll.amplitude=0.12:0.3", "--frequency", "0.75",
                    "--amplitude-scale", "1", "--particles", "4", "--iterations", "1",
                    "--duration", "0.2", "--executor", "serial", "--out", str(out), "--json"])
    assert code == 0, capsys.readouterr().err
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["bounds"]["hip_roll.amplitude"] == [0.12, 0.3]
    assert cfg["bounds"]["hip_pitch.amplitude"] == [0.0, pytest.approx(np.radians(60))]
    xs = np.array([json.loads(p.read_text())["x"] for p in (out / "runs").glob("*.json")])
    assert np.all((xs[:, 0] >= 0.12) & (xs[:, 0] <= 0.3))


@pytest.mark.parametrize("given, field", [
    ({"hip_roll.amplitude": [0.2, 0.5]}, "bounds.hip_roll.amplitude"),  # beyond 20 degrees
    ({"hip_roll.amplitude": [0.3, 0.2]}, "bounds.hip_roll.amplitude"),  # low > high
    ({"hip_rol.amplitude": [0.1, 0.2]}, "bounds"),
    ({"knee.offset": [0.1]}, "bounds.knee.offset"),
])
def test_narrowed_bounds_refuse_what_is_not_a_narrower_range(given, field) -> None:
    from locoframe.controllers.gait_bounds import narrowed_bounds
    from locoframe.controllers.sine_gait import BOUNDS

    with pytest.raises(ConfigError) as exc:
        narrowed_bounds(BOUNDS, given)
    assert exc.value.field == field
    assert narrowed_bounds(BOUNDS, {"knee.offset": [0.1, 0.2]})["knee.offset"] == (0.1, 0.2)
