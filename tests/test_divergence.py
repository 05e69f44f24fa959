"""No silent failures: a run that went wrong is a failed run with the true time and reason, on
every installed engine alike (docs/engines.md §1), never a result.

Each case injects one fault at controller time 0.3 s through a tiny test controller or
perturbation and runs :func:`locoframe.run.run`; the per-engine native behaviour behind each case is
in docs/engines.md §2–§4. The command line is checked with engine settings that make standing
itself diverge.
"""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from typing import Any

import numpy as np
import pytest

from locoframe.backend import Backend
from locoframe.controller import Controller, Observation
from locoframe.perturbation import Perturbation
from locoframe.registry import get_registry
from locoframe.robot import Robot
from locoframe.run import run

from .conftest import installed_backends

BACKENDS = installed_backends()
FAULT_S = 0.3
SETTLE_S = 0.2
#: Engine settings with which standing diverges within 0.1 s (the explicit servo law, or
#: MuJoCo's soft contact, is unstable at these steps).
DIVERGING = {"mujoco": {"timestep": 0.02, "solref_timeconst": 0.04},
             "pybullet": {"timestep": 0.01}, "dart": {"timestep": 0.01}}
FAST = r"moving impossibly fast"
TARGET = r"a servo target was NaN, Inf or beyond 1e\+10 rad"


class InjectTarget(Controller):
    """Holds the standing posture; from ``FAULT_S`` on, one role target is ``value``."""

    name = "inject-target"
    open_loop = True  # never reads the observation (MuJoCo: also through mujoco.rollout)

    def __init__(self, value: float):
        super().__init__()
        self.value = value

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        self._q = robot.standing_roles.copy()
        self._bad = self._q.copy()
        self._bad[3] = self.value

    def step(self, t: float, obs: Observation) -> np.ndarray:
        return self._bad if t >= FAULT_S - 1e-9 else self._q


class HoldStill(InjectTarget):
    def __init__(self) -> None:
        super().__init__(0.0)

    def step(self, t: float, obs: Observation) -> np.ndarray:
        return self._q


class InjectForce(Perturbation):
    """``force`` (3,) N on the torso COM during the one step that starts at ``FAULT_S``."""

    name = "inject-force"
    ahead = "forces"  # a COM force from t and its own state (MuJoCo: also in the rollout)

    def __init__(self, force: tuple[float, float, float]):
        super().__init__()
        self.force = np.array(force, dtype=float)

    def reset(self, rng: np.random.Generator, backend: Backend, robot: Robot) -> None:
        self._torso = backend.body_index(robot.spec.torso_link)
        self._done = False

    def apply(self, t: float, backend: Backend) -> None:
        if not self._done and t >= FAULT_S - 1e-9:
            backend.apply_force(self._torso, self.force)
            self._done = True


#: case -> (controller, perturbations, what the reason must say)
CASES: dict[str, tuple[Any, Any, str]] = {
    "nan_target": (lambda: InjectTarget(math.nan), lambda: [], TARGET),
    "inf_target": (lambda: InjectTarget(math.inf), lambda: [], TARGET),
    "nan_force": (HoldStill, lambda: [InjectForce((math.nan, 0.0, 0.0))],
                  r"an external force \[nan, 0\.0, 0\.0\] N at its COM on body 'torso' was "
                  r"NaN/Inf"),
    "huge_force": (HoldStill, lambda: [InjectForce((1e9, 0.0, 0.0))], FAST),
    "push_down": (HoldStill, lambda: [InjectForce((0.0, 0.0, -1e6))],
                  FAST + "|fell through the floor"),
}


def engine(name: str, settings: dict | None = None) -> Backend:
    backend = get_registry().get("backends", name)(settings)
    return backend


def message_time(error: str) -> float:
    """The simulated time since reset that the error names, s."""
    return float(re.search(r" at t = ([0-9.]+) s; the run is void", error).group(1))


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("backend_name", BACKENDS)
def test_fault_is_a_failed_run_at_the_true_time(backend_name, case, hoap2) -> None:
    make_controller, make_perturbations, reason = CASES[case]
    backend = engine(backend_name)
    backend.load(hoap2)
    try:
        res = run(backend, hoap2, make_controller(), duration_s=0.6, seed=0,
                  settle_s=SETTLE_S, perturbations=make_perturbations())
    finally:
        backend.close()
    dt = backend.dt
    assert res.diverged, f"{backend_name} {case}: not detected ({res})"
    assert re.search(reason, res.diverged), res.diverged
    assert "the run is void" in res.diverged
    assert res.fell
    assert abs(res.fall_time_s - FAULT_S) <= dt + 1e-9, res
    assert SETTLE_S + FAULT_S - 1e-9 <= message_time(res.diverged) <= SETTLE_S + FAULT_S + dt + 1e-9
    assert math.isnan(res.forward_m) and math.isnan(res.lateral_m)


@pytest.mark.parametrize("backend_name", BACKENDS)
def test_absurd_timestep_is_a_failed_run(backend_name, hoap2) -> None:
    """Standing diverges at once with these settings: the reason, and the true time."""
    backend = engine(backend_name, DIVERGING[backend_name])
    backend.load(hoap2)
    try:
        res = run(backend, hoap2, HoldStill(), duration_s=1.0, seed=0, settle_s=0.0)
    finally:
        backend.close()
    assert res.diverged and res.fell
    assert re.search(FAST + "|non-finite|MuJoCo reset", res.diverged), res.diverged
    t = message_time(res.diverged)
    assert 0 < t < 0.2
    assert abs(res.fall_time_s - (t - backend.dt)) <= 1e-9  # the step's start, controller time
    assert math.isnan(res.forward_m) and math.isnan(res.lateral_m)


@pytest.mark.parametrize("backend_name", BACKENDS)
def test_a_batch_goes_on_after_failed_runs(backend_name, hoap2) -> None:
    """Runs after failed ones on the same backend are healthy and exactly as on a fresh one."""
    def healthy(backend: Backend):
        res = run(backend, hoap2, HoldStill(), duration_s=0.5, seed=0, settle_s=0.2)
        assert res.diverged is None and not res.fell, res
        return res.forward_m, res.lateral_m, backend.joint_state()[0].tolist()

    backend = engine(backend_name)
    backend.load(hoap2)
    try:
        first = healthy(backend)
        for make_controller, make_perturbations, _ in CASES.values():
            res = run(backend, hoap2, make_controller(), duration_s=0.6, seed=0,
                      settle_s=SETTLE_S, perturbations=make_perturbations())
            assert res.diverged
        assert healthy(backend) == first
    finally:
        backend.close()


@pytest.mark.skipif("mujoco" not in BACKENDS, reason="the MuJoCo backend is not installed")
@pytest.mark.parametrize("case", sorted(CASES))
def test_open_loop_rollout_reports_the_same_failure(case, hoap2) -> None:
    """Through mujoco.rollout (the ``rollout`` plan) the failed run is the step plan's."""
    make_controller, make_perturbations, _ = CASES[case]
    backend = engine("mujoco")
    backend.load(hoap2)
    try:
        a = run(backend, hoap2, make_controller(), duration_s=0.6, seed=0, settle_s=SETTLE_S,
                perturbations=make_perturbations(), stepping="step")
        b = run(backend, hoap2, make_controller(), duration_s=0.6, seed=0, settle_s=SETTLE_S,
                perturbations=make_perturbations(), stepping="rollout")
    finally:
        backend.close()
    assert b.plan.stepping == "rollout" and a.diverged and b.diverged == a.diverged
    assert (b.fall_time_s, b.steps, b.fell) == (a.fall_time_s, a.steps, a.fell)


@pytest.mark.parametrize("backend_name", BACKENDS)
def test_set_targets_inf_is_refused_like_nan(backend_name, hoap2) -> None:
    """Straight to the backend (no target filter): Inf too is refused, not clipped to ±tau_max."""
    from locoframe.errors import SimulationDivergedError

    backend = engine(backend_name)
    backend.load(hoap2)
    try:
        for bad in (math.inf, -math.inf, math.nan, 2e10):
            backend.reset(hoap2.standing_joints, np.array([0, 0, hoap2.standing_base_height()]),
                          np.array([1.0, 0, 0, 0]))
            q = hoap2.standing_joints.copy()
            q[5] = bad
            backend.set_targets(q)
            with pytest.raises(SimulationDivergedError, match=TARGET):
                backend.step()
    finally:
        backend.close()


def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "locoframe", *args, "--json"],
                          capture_output=True, text=True, timeout=600)


@pytest.mark.slow
@pytest.mark.parametrize("command", ["stand", "check", "walk"])
@pytest.mark.parametrize("backend_name", BACKENDS)
def test_cli_reports_divergence_as_failed_with_exit_1(backend_name, command, tmp_path) -> None:
    config = tmp_path / "diverge.toml"
    config.write_text(f'backend = "{backend_name}"\n\n[backend_settings]\n' + "".join(
        f"{k} = {v}\n" for k, v in DIVERGING[backend_name].items()))
    extra = ("--duration", "1") if command != "check" else ()
    out = cli(command, "--config", str(config), *extra)
    assert out.returncode == 1, out.stderr
    assert "Traceback" not in out.stderr, out.stderr
    data = json.loads(out.stdout)
    assert data["failed"] is True and "the run is void" in data["error"], data
    assert data["backend"] == backend_name
    if command == "walk":
        assert data["fell"] and data["distance_m"] is None and data["forward_m"] is None
    if command == "check":
        assert data["passed"] is False
