"""The CPG controller's compiled per-step path against its Python path: the same bits.

The Python path (``CpgController._step_python``, the numpy network step and the scalar law of
eq. 5.9) is tested against the closed forms in test_cpg_controller.py; the compiled path
(:mod:`locoframe.controllers.cpg_kernel`) must give exactly its targets and state.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from locoframe.controller import Controller, Observation
from locoframe.controllers.cpg import CpgController
from locoframe.controllers.hopf import PhaseHopfNetwork, wrap_angle
from locoframe.controllers.sine_gait import load_gait
from locoframe.errors import ConfigError
from locoframe.registry import get_registry
from locoframe.robot import Robot
from locoframe.run import run
from locoframe.servo import TargetFilter

DT = 1e-3
FEEDBACK = {"feedback_gains": (0.3, 0.2), "feedback_td": 0.05, "feedback_filter_s": 0.2}


def pair(robot: Robot, q0: np.ndarray, **params: object) -> tuple[CpgController, CpgController]:
    """Two reset controllers alike: the first compiled, the second held to the Python path."""
    gait = load_gait(robot.gaits_dir / "starter.toml")
    out = []
    for _ in range(2):
        c = CpgController({"gait": gait, **params})
        c.reset(robot, np.random.default_rng(0), dt=DT, q0=q0)
        out.append(c)
    assert out[0]._fused
    out[1]._fused = False
    return out[0], out[1]


class Loads:
    def __init__(self, loads: np.ndarray):
        self.foot_loads = loads


class Twin(Controller):
    """Steps both controllers of a pair on the same observation; fails at the first step
    where their targets or states differ in a bit; sends the compiled one's targets."""

    name = "twin"

    def __init__(self, robot: Robot, **params: object):
        super().__init__()
        self.robot, self.kw = robot, params
        self.steps = 0

    def reset(self, robot: Robot, rng: np.random.Generator, *, dt: float,
              q0: np.ndarray) -> None:
        self.fused, self.python = pair(robot, q0, **self.kw)

    def step(self, t: float, obs: Observation) -> np.ndarray:
        a, b = self.fused.step(t, obs), self.python.step(t, obs)
        assert np.array_equal(a, b), (t, np.abs(a - b).max())
        assert self.fused.state() == self.python.state(), t
        assert self.fused.phase() == self.python.phase(), t
        self.steps += 1
        return a


class FilteredTwin(Twin):
    """A :class:`Twin` stepped through ``step_filtered`` (the step plan's call): the compiled
    controller with the run's filter in its kernel, the Python one through a copy of the
    filter; fails at the first bit of joint targets that differs."""

    def step(self, t: float, obs: Observation) -> np.ndarray:
        raise AssertionError("the step plan calls step_filtered")

    def step_filtered(self, t: float, obs: Observation, targets: TargetFilter) -> np.ndarray:
        if self.steps == 0:
            self.ref = TargetFilter(self.robot, DT, targets.kernel_arrays[1].copy())
        a = self.fused.step_filtered(t, obs, targets)
        b = self.ref(self.python.step(t, obs))
        assert a is targets.kernel_arrays[1]
        assert np.array_equal(a, b), (t, np.abs(a - b).max())
        assert self.fused.state() == self.python.state(), t
        self.steps += 1
        return a


@pytest.mark.skipif("mujoco" not in get_registry().classes("backends"),
                    reason="the walk runs on MuJoCo")
@pytest.mark.parametrize(("start", "twin_class"), [("limit_cycle", Twin), ("posture", Twin),
                                                   ("limit_cycle", FilteredTwin)])
def test_a_feedback_walk_gives_the_python_paths_bits(hoap2, start, twin_class) -> None:
    backend = get_registry().get("backends", "mujoco")()
    backend.load(hoap2)
    try:
        twin = twin_class(hoap2, start=start, **FEEDBACK)
        res = run(backend, hoap2, twin, duration_s=3.0, seed=0, settle_s=0.2)
    finally:
        backend.close()
    assert res.steps == twin.steps == 3000 and not res.fell
    state = twin.fused.state()
    assert abs(state["feedback.C_l"]) > 1e-4 and abs(state["feedback.C_f"]) > 1e-4  # it learned


def test_jumps_sub_steps_and_missing_observations_give_the_python_paths_bits(hoap2) -> None:
    """Times that jump ahead (sub-steps: the Python path), repeat (h = 0) or come without an
    observation, between ordinary steps, on random loads."""
    fused, python = pair(hoap2, hoap2.standing_roles, **FEEDBACK)
    rng = np.random.default_rng(1)
    w = hoap2.mass * 9.81
    t = 0.0
    for k in range(4000):
        t += DT * (3 if k % 97 == 0 else 0 if k % 89 == 0 else 1)
        obs = None if k % 13 == 0 else Loads(rng.uniform(0, 0.25, (2, 4)) * w)
        a, b = fused.step(t, obs), python.step(t, obs)
        assert np.array_equal(a, b), k
    assert fused.state() == python.state()
    assert fused.network.time == python.network.time


def test_the_filter_in_the_kernel_gives_the_two_calls_bits(hoap2) -> None:
    """``step_filtered`` against ``step`` then the filter, on jumps, repeats and missing
    observations (the Python path) between ordinary steps, on random loads."""
    fused, python = pair(hoap2, hoap2.standing_roles, **FEEDBACK)
    fa = TargetFilter(hoap2, DT, hoap2.standing_joints)
    fb = TargetFilter(hoap2, DT, hoap2.standing_joints)
    rng = np.random.default_rng(3)
    w = hoap2.mass * 9.81
    t = 0.0
    for k in range(4000):
        t += DT * (3 if k % 97 == 0 else 0 if k % 89 == 0 else 1)
        obs = None if k % 13 == 0 else Loads(rng.uniform(0, 0.25, (2, 4)) * w)
        a, b = fused.step_filtered(t, obs, fa), fb(python.step(t, obs))
        assert np.array_equal(a, b), k
    assert fused.state() == python.state()
    moved = fa.kernel_arrays[1] - hoap2.standing_joints
    assert np.abs(moved).max() > 0.01  # the filter ran: the targets left the posture


def test_a_non_finite_offset_target_is_refused_on_both_paths(hoap2) -> None:
    fused, python = pair(hoap2, hoap2.standing_roles, **FEEDBACK)
    for k in range(round(2.0 / DT)):  # past the ramp
        fused.step(k * DT, None)
        python.step(k * DT, None)
    bad = Loads(np.full((2, 4), math.inf))
    errors = []
    for c in (fused, python):
        with pytest.raises(ConfigError) as err:
            c.step(2.0, bad)
        errors.append(str(err.value))
    assert errors[0] == errors[1] and "must be finite" in errors[0]


def test_one_oscillators_phase_is_the_wrapped_phase_array() -> None:
    rng = np.random.default_rng(2)
    n = 7
    net = PhaseHopfNetwork.from_sine(rng.uniform(0.1, 0.5, n), rng.uniform(-3, 3, n),
                                     np.zeros(n), 1.0)
    state = net.state
    state[1] = rng.uniform(-1e4, 1e4, n)
    state[1, 0], state[1, 1] = -math.pi, math.pi  # the wrap's edges
    net.set_state(state)
    want = wrap_angle(state[1])
    assert [net.phase_at(i) for i in range(n)] == want.tolist()
    assert [net.amplitude_at(i) for i in range(n)] == net.amplitudes().tolist()
