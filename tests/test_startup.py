"""Start of locomotion (thesis §4.4.1–4.4.2): the ten start-up parameters on the CPG, the
ramp-then-CPG controller, the six-posture fitness and the start-up search (real MuJoCo)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from locoframe.cli import run as cli_run
from locoframe.config import load_toml
from locoframe.controllers.cpg import CpgController
from locoframe.errors import ConfigError
from locoframe.experiments.gait_search import run_search
from locoframe.experiments.startup import (
    DEFAULT,
    RAMP_S,
    STARTUP_KEYS,
    StartupController,
    cpg_params,
    evaluate_startup,
    postures,
)
from locoframe.registry import get_registry
from locoframe.robot import load_robot
from locoframe.run import run
from locoframe.session import Session, resolve_gait

pytestmark = pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                                reason="the start-up search runs on MuJoCo here")
X = np.array([2.5, 7.0, 30.0, 20.0, 10.0, 40.0, 25.0, 35.0, 5.0, 45.0])


@pytest.fixture(scope="module")
def session():
    with Session("mujoco", "hoap2") as s:
        yield s


def test_parameters_set_the_leg_coupling_gains_and_phases(session) -> None:
    robot = session.robot
    gait = resolve_gait(robot, None)[1]
    c = CpgController({"gait": gait, **cpg_params(X)})
    c.reset(robot, np.random.default_rng(0), dt=0.001, q0=robot.standing_roles)
    net, nodes = c.network, c.nodes
    p = net.params
    for k in range(p.src.size):
        a, b = nodes[p.src[k]], nodes[p.dst[k]]
        if a[:2] != b[:2]:  # between the legs: ψ_lr left to right, β_lr
            assert p.psi[k] == pytest.approx(X[0] if a.startswith("l_") else -X[0])
            assert p.beta[k] == X[1]
        else:
            assert p.beta[k] == 50.0  # β_inter
    groups = {"lateral": ("hip_roll", "ankle_roll"), "hip_pitch": ("hip_pitch",),
              "knee": ("knee",), "ankle_pitch": ("ankle_pitch",)}
    for g, joints in groups.items():
        for j in joints:
            for side in "lr":
                i = nodes.index(f"{side}_{j}")
                assert p.gamma_r[i] == X[STARTUP_KEYS.index(f"{g}.gamma_r")]
                assert p.gamma_c[i] == X[STARTUP_KEYS.index(f"{g}.gamma_c")]
    phi = net.phases()
    for j in ("hip_pitch", "knee", "ankle_pitch", "hip_roll", "ankle_roll"):
        d = phi[nodes.index(f"r_{j}")] - phi[nodes.index(f"l_{j}")]
        assert math.remainder(d - X[0], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_ramp_then_the_cpg_from_the_posture(session) -> None:
    robot = session.robot
    gait = resolve_gait(robot, None)[1]
    _, posture = postures(robot)[1]
    ctrl = StartupController(gait, posture, cpg_params(X))
    q0 = robot.standing_roles + 0.01
    ctrl.reset(robot, np.random.default_rng(0), dt=0.001, q0=q0)
    np.testing.assert_allclose(ctrl.step(0.0, None), q0)
    np.testing.assert_allclose(ctrl.step(0.5 * RAMP_S, None), (q0 + posture) / 2)
    out = ctrl.step(RAMP_S, None)  # the CPG's first output: the posture (r0 sin φ off)
    idx = [robot.role_index[n] for n in ctrl.cpg.nodes]
    np.testing.assert_allclose(out[idx], posture[idx], atol=1e-12)
    assert math.isnan(StartupController(gait, posture, cpg_params(X)).phase())


def test_postures_are_six_and_differ_in_com(session) -> None:
    names = [n for n, _ in postures(session.robot)]
    assert len(names) == 6 and names[0] == "upright"
    np.testing.assert_array_equal(postures(session.robot)[0][1], session.robot.standing_roles)
    toddler = load_robot(get_registry().robot_path("toddlerbot"))
    with pytest.raises(ConfigError, match="startup_postures"):
        postures(toddler)


def test_fitness_is_the_mean_over_the_postures_of_their_walks(session) -> None:
    robot, backend = session.robot, session.backend
    res = evaluate_startup(session, {"x": list(X), "gait": None, "horizon_s": 1.5, "seed": 0})
    gait = resolve_gait(robot, None)[1]
    scores = []
    for (name, posture), got in zip(postures(robot), res["postures"], strict=True):
        want = run(backend, robot, StartupController(gait, posture, cpg_params(X)),
                   duration_s=RAMP_S + 1.5, seed=0, stepping="step")
        assert got["posture"] == name and got["forward_m"] == want.forward_m
        scores.append(max(want.forward_m, 0.0) * want.sim_time_s / (RAMP_S + 1.5))
    assert res["fitness"] == pytest.approx(np.mean(scores), rel=1e-12)


def test_startup_search_writes_its_best(tmp_path) -> None:
    run_search(tmp_path / "s", task="startup", particles=4, iterations=1, horizon_s=0.5,
               workers=1, seed=1, quiet=True)
    index = [json.loads(x) for x in (tmp_path / "s" / "index.jsonl").read_text().splitlines()]
    first = next(r for r in index if r["particle"] == 0)
    assert first["x"] == pytest.approx(DEFAULT.tolist())  # the network's own start-up
    best = max(index, key=lambda r: r["fitness"])
    data = load_toml(tmp_path / "s" / "best_startup.toml")
    assert [data["startup"][k] for k in STARTUP_KEYS] == best["x"]
    assert data["cpg"] == {k: v for k, v in cpg_params(best["x"]).items()}
    config = json.loads((tmp_path / "s" / "config.json").read_text())
    assert config["task"] == "startup" and config["frequency_hz"] == 0.75


def test_gait_option_is_for_the_startup_task(tmp_path) -> None:
    with pytest.raises(ConfigError, match="start-up search"):
        cli_run(["search", "--out", str(tmp_path / "x"), "--gait", "starter"])
    with pytest.raises(ConfigError, match="unknown gait"):
        cli_run(["search", "--task", "startup", "--gait", "nope", "--out", str(tmp_path / "y")])


def test_startup_command_reports_every_posture_before_and_after(tmp_path) -> None:
    out = tmp_path / "su"
    assert cli_run(["search", "--task", "startup", "--out", str(out), "--particles", "3",
                    "--iterations", "1", "--duration", "0.5", "--workers", "1",
                    "--json"]) == 0
    rep = json.loads((out / "startup_report.json").read_text())
    assert rep["before"]["x"] == pytest.approx(DEFAULT.tolist())
    best = load_toml(out / "best_startup.toml")["startup"]
    assert rep["after"]["x"] == [best[k] for k in STARTUP_KEYS]
    for label in ("before", "after"):
        assert [r["posture"] for r in rep[label]["postures"]] == [
            "upright", "crouch", "lean_right", "lean_left", "lean_back", "crouch_lean_forward"]
    assert rep["after"]["fitness"] >= rep["before"]["fitness"]  # the default is a particle
