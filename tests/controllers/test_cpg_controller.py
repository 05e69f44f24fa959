"""The CPG controller: encoding of the sine gait, start of locomotion, load feedback, walking.

Measured numbers (HOAP-2 starter gait, dt = 1 ms, 20 s) are quoted next to each assertion.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from locoframe.analysis.load_sensors import load_errors
from locoframe.controllers.cpg import CpgController
from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import SineGait, load_gait
from locoframe.errors import ConfigError
from locoframe.experiments.cpg_plots import plot_cpg, simulate_cpg
from locoframe.registry import get_registry
from locoframe.robot import Robot
from locoframe.run import run
from locoframe.sensors import RobotSensors
from locoframe.session import make_controller

DT = 1e-3
GAMMA = 15.0
FAST = {g: 200.0 for g in ("lateral", "hip_pitch", "knee", "ankle_pitch")}


@pytest.fixture(scope="module")
def gait(hoap2: Robot) -> SineGait:
    return load_gait(hoap2.gaits_dir / "starter.toml")


def controller(robot: Robot, gait: SineGait, **params: object) -> CpgController:
    """A reset CPG controller; Cartesian form unless ``form`` is given (the default is phase)."""
    params.setdefault("form", "cartesian")
    c = CpgController({"gait": gait, **params})
    c.reset(robot, np.random.default_rng(0), dt=DT, q0=robot.standing_roles)
    return c


def targets(ctrl: SineController | CpgController, seconds: float = 20.0) -> np.ndarray:
    """(T, n) targets of ``ctrl`` stepped without observations."""
    return np.array([ctrl.step(k * DT, None) for k in range(round(seconds / DT))])


@pytest.fixture(scope="module")
def sine_targets(hoap2: Robot, gait: SineGait) -> np.ndarray:
    s = SineController({"gait": gait})
    s.reset(hoap2, np.random.default_rng(0), dt=DT, q0=hoap2.standing_roles)
    return targets(s)


# --- encoding on the limit cycle -----------------------------------------------------------------


def test_rk4_reproduces_the_sine_controller(hoap2, gait, sine_targets) -> None:
    err = np.abs(targets(controller(hoap2, gait, integrator="rk4")) - sine_targets).max()
    assert err < 1e-3  # measured 1.9e-10 rad


def test_euler_error_is_its_amplitude_bias(hoap2, gait, sine_targets) -> None:
    """Explicit Euler settles at r = μ + Δt ω² / (4 γ_r μ): 8.7 mrad for the hip roll (μ 0.076)."""
    ctrl = controller(hoap2, gait)
    err = np.abs(targets(ctrl) - sine_targets).max(axis=0)
    idx = ctrl._idx
    mu = ctrl.network.params.mu
    bias = DT * gait.omega**2 / (4 * GAMMA * mu)
    assert np.all(err[idx] < bias + 5e-4)  # measured 8.06 mrad (hip/ankle roll), 5.2 (hip pitch)
    assert np.all(err[idx] > 0.5 * bias)  # it is the bias, not something else
    others = np.setdiff1d(np.arange(len(hoap2.roles)), idx)
    assert err[others].max() == 0.0  # torso, arms, neck: exactly the sine controller


def test_phase_form_euler_is_exact(hoap2, gait, sine_targets) -> None:
    err = np.abs(targets(controller(hoap2, gait, form="phase")) - sine_targets).max()
    assert err < 1e-9  # measured 2.3e-12


def test_startup_ramp_is_the_sine_controllers(hoap2, gait, sine_targets) -> None:
    ramp = targets(controller(hoap2, gait), gait.startup_s)
    np.testing.assert_array_equal(ramp, sine_targets[: len(ramp)])


def test_phase_convention_matches_the_sine_controller(hoap2, gait) -> None:
    c, s = controller(hoap2, gait, integrator="rk4"), SineController({"gait": gait})
    s.reset(hoap2, np.random.default_rng(0), dt=DT, q0=hoap2.standing_roles)
    worst = 0.0
    for k in range(0, 5000):
        c.step(k * DT, None)
        s.step(k * DT, None)
        worst = max(worst, abs((c.phase() - s.phase() + 0.5) % 1.0 - 0.5))
    assert worst < 1e-6
    c = controller(hoap2, gait)
    c.step(gait.startup_s, None)
    assert c.phase() == pytest.approx(0.25, abs=1e-12)  # hip roll at its minimum: left stance


def test_a_jump_in_time_is_integrated_in_substeps(hoap2, gait) -> None:
    c, s = controller(hoap2, gait, integrator="rk4"), SineController({"gait": gait})
    s.reset(hoap2, np.random.default_rng(0), dt=DT, q0=hoap2.standing_roles)
    c.step(0.0, None)
    assert np.abs(c.step(5.0, None) - s.targets(5.0)).max() < 1e-6


def test_state_has_amplitude_phase_offset_per_oscillator(hoap2, gait) -> None:
    c = controller(hoap2, gait)
    state = c.state()
    for node in c.nodes:
        assert {f"{node}.r", f"{node}.phase", f"{node}.c"} <= state.keys()
    assert state["l_knee.r"] == pytest.approx(gait.knee.amplitude)
    assert state["l_knee.c"] == pytest.approx(gait.knee.offset)
    assert state["feedback.C_l"] == 0.0


# --- forms, start of locomotion, gains ------------------------------------------------------------


def test_phase_space_and_cartesian_forms_agree_off_the_cycle(hoap2, gait) -> None:
    """Posture start (r and c far from the cycle), RK4: the two forms give the same targets."""
    a = targets(controller(hoap2, gait, start="posture", integrator="rk4", gamma_r=FAST), 5.0)
    b = targets(controller(hoap2, gait, start="posture", integrator="rk4", gamma_r=FAST,
                           form="phase"), 5.0)
    assert np.abs(a - b).max() < 1e-8  # measured 4e-11


def test_posture_start_begins_at_the_posture_and_converges_to_the_gait(hoap2, gait) -> None:
    c = controller(hoap2, gait, start="posture", integrator="rk4", gamma_r=FAST)
    q = targets(c, 8.0)
    idx = c._idx
    np.testing.assert_array_equal(q[0], hoap2.standing_roles)  # everything starts standing
    p = c.network.params
    t = DT * np.arange(len(q))[:, None]
    err = np.abs(q[:, idx] - (p.mu * np.sin(gait.omega * t + c._phi0) + p.C)).max(axis=1)
    assert err[0] > 0.3  # measured 0.485 (knee offset)
    assert err[3000] < 5e-3  # measured 2.1e-3 at 3 s
    assert err[-1] < 1e-6  # measured 2e-8 at 8 s
    torso = hoap2.role_index["torso_pitch"]
    assert q[-1, torso] == pytest.approx(gait.torso_pitch_rad)  # ramped as in the sine controller


def test_posture_start_with_default_gains_grows_slowly(hoap2, gait) -> None:
    """γ_r = 15: initial growth rate γ_r μ² = 0.09/s for the hip roll (docs/physics.md eq. 4.2)."""
    c = controller(hoap2, gait, start="posture", form="phase")
    targets(c, 2.0)
    r = c.state()["l_hip_roll.r"]
    assert 0.01 < r < 0.01 * math.exp(0.2)


def test_gain_overrides_by_group_then_node(hoap2, gait) -> None:
    c = controller(hoap2, gait, gamma_r={"knee": 30.0, "l_knee": 40.0}, gamma_c={"lateral": 5.0})
    p, nodes = c.network.params, c.nodes
    assert p.gamma_r[nodes.index("l_knee")] == 40.0
    assert p.gamma_r[nodes.index("r_knee")] == 30.0
    assert p.gamma_r[nodes.index("l_hip_pitch")] == GAMMA
    assert p.gamma_c[nodes.index("r_ankle_roll")] == 5.0
    with pytest.raises(ConfigError, match="neither a group"):
        controller(hoap2, gait, gamma_r={"kne": 1.0})


class Loads:
    """An observation with only foot loads (2, 4), N."""

    def __init__(self, loads: np.ndarray):
        self.foot_loads = loads


def test_feedback_is_the_discrete_corrected_5_9(hoap2, gait) -> None:
    """C_{k+1} = C_k + γ Δt ε_k + γ T_d (ε_k − ε_{k−1}) on both ankle rolls (ε_l), pitches (ε_f)."""
    g, td = (0.2, 0.3), 0.5
    c = controller(hoap2, gait, start="posture", feedback_gains=g, feedback_td=td)
    w = hoap2.mass * 9.81
    first = np.array([[0.3, 0.1, 0.2, 0.0], [0.1, 0.0, 0.1, 0.0]]) * w  # ε = (0.6, 0.1)
    second = np.array([[0.0, 0.2, 0.1, 0.3], [0.0, 0.1, 0.0, 0.1]]) * w  # ε = (−0.6, 0.0)
    e1, e2 = np.array(load_errors(*first, w)), np.array(load_errors(*second, w))
    C0 = c.network.offset_target
    for k in range(20):
        c.step(k * DT, Loads(first if k < 10 else second))
    # step 0 has Δt = 0 (the posture start), steps 1..19 have Δt = 1 ms
    want = np.array(g) * (DT * (9 * e1 + 10 * e2) + td * (e2 - e1))
    state = c.state()
    assert [state["feedback.C_l"], state["feedback.C_f"]] == pytest.approx(want, abs=1e-12)
    moved = c.network.offset_target - C0
    for axis, roles in enumerate((("l_ankle_roll", "r_ankle_roll"),
                                  ("l_ankle_pitch", "r_ankle_pitch"))):
        for role in roles:
            assert moved[c.nodes.index(role)] == pytest.approx(want[axis], abs=1e-12)
    others = [i for i, n in enumerate(c.nodes) if "ankle" not in n]
    assert np.all(moved[others] == 0.0)


def test_registered_and_made_by_name(hoap2, gait) -> None:
    assert get_registry().get("controllers", "cpg") is CpgController
    c = make_controller("cpg", hoap2, gait, {"integrator": "rk4"})
    assert isinstance(c, CpgController) and c.params.integrator == "rk4"
    with pytest.raises(ConfigError):
        make_controller("cpg", hoap2, gait, {"integrater": "rk4"})


# --- the network alone: phase kick and plots ------------------------------------------------------


def test_phase_kick_recovers(hoap2, gait) -> None:
    """0.5 rad on l_ankle_roll (β = 1): locked before, the lock lost, then regained, to 0.05 rad
    before 0.01 rad. (How long it takes: ``benchmarks/pinned_runs.py``.)"""
    trace = simulate_cpg(hoap2, gait, duration_s=15.0, kick=("l_ankle_roll", 3.0, 0.5))
    assert np.abs(trace.lock_error[:2900]).max() < 1e-4  # locked: 1 % of the 0.01 rad below
    assert np.abs(trace.lock_error[3000:3010]).max() > 0.45  # the kick is there
    coarse, fine = trace.recovery_time(0.05), trace.recovery_time(0.01)
    assert 0 < coarse < fine < trace.t[-1] - 3.0  # recovered within the run


def test_plot_cpg_writes_the_figures(tmp_path: Path, hoap2, gait) -> None:
    paths = plot_cpg(tmp_path, hoap2, gait, duration_s=3.0, kick=("l_ankle_roll", 1.5, 0.5))
    assert [p.name for p in paths] == ["cpg_lateral_hip.png", "cpg_frontal_hip.png",
                                       "cpg_knee.png", "cpg_frontal_ankle.png",
                                       "cpg_phase_lock.png"]
    assert all(p.stat().st_size > 1000 for p in paths)


# --- on every installed engine ----------------------------------------------------------------


#: Engine-specific results that contradict a test's claim, declared with the measured values
#: (strict: a fix shows up as XPASS).
ENGINE_LIMITS = {
    ("dart", "same_targets_same_walk"): (
        "DART amplifies target differences of 2e-10 rad (cpg rk4 against sine) into a 20 s "
        "distance of 0.293 m against 0.359 m (-18 %; starter gait, seed 0); MuJoCo and PyBullet "
        "agree within 1 %"),
    ("dart", "euler_bias_visible"): (
        "the same amplification hides Euler's amplitude bias on DART: |euler - sine| = 0.0014 m "
        "but |rk4 - sine| = 0.066 m over 20 s (starter gait, seed 0)"),
}


def _engine_limit(request, backend: str, claim: str) -> None:
    reason = ENGINE_LIMITS.get((backend, claim))
    if reason:
        request.applymarker(pytest.mark.xfail(reason=reason, strict=True))


@pytest.fixture(scope="module", params=sorted(get_registry().classes("backends")))
def engine(request, hoap2: Robot):
    backend = get_registry().get("backends", request.param)()
    backend.load(hoap2)
    yield backend
    backend.close()


class LoadErrors:
    """Records eq. 5.8's (ε_l, ε_f) from the robot's sensors every ``every`` steps."""

    def __init__(self, robot: Robot, every: int = 10):
        self.robot, self.every = robot, every
        self.t: list[float] = []
        self.eps: list[tuple[float, float]] = []
        self._sensors: RobotSensors | None = None
        self._k = 0

    def before_step(self, t: float, backend, controller) -> None:
        """Nothing before the physics step."""

    def on_step(self, t: float, backend, controller) -> None:
        self._k += 1
        if self._k % self.every:
            return
        if self._sensors is None:
            self._sensors = RobotSensors(backend, self.robot)
        loads = self._sensors.foot_loads()
        self.t.append(t)
        self.eps.append(load_errors(loads[0], loads[1], self.robot.mass * 9.81))

    def window(self, start: float, stop: float) -> np.ndarray:
        """(k, 2) ε_l, ε_f recorded in [start, stop) s."""
        t = np.array(self.t)
        return np.array(self.eps)[(t >= start) & (t < stop)]

    def mean_abs(self, start: float, stop: float) -> np.ndarray:
        """(2,) mean |ε_l|, |ε_f| over [start, stop) s."""
        return np.abs(self.window(start, stop)).mean(axis=0)


#: A static posture: no oscillation, torso leaned forward and hips rolled so that the load sits
#: at the front-left of the soles (ε_l, ε_f > 0 standing still).
LEANING = SineGait(frequency_hz=1.0, startup_s=1.0, torso_pitch_rad=0.6,
                   hip_roll={"amplitude": 0.0}, hip_pitch={"amplitude": 0.0, "phase": 0.0},
                   knee={"amplitude": 0.0, "phase": 0.0, "offset": 0.3},
                   ankle_pitch={"amplitude": 0.0, "phase": 0.0, "offset": -0.2})
LEAN_TRIM = {"l_hip_roll": -0.04, "r_hip_roll": -0.04}


def lean(engine, robot: Robot, gains: tuple[float, float]) -> tuple[LoadErrors, CpgController]:
    ctrl = CpgController({"gait": LEANING, "offset_trim": LEAN_TRIM, "feedback_gains": gains,
                          "feedback_td": 0.0, "feedback_filter_s": 0.5})
    rec = LoadErrors(robot)
    res = run(engine, robot, ctrl, duration_s=6.0, seed=0, observers=[rec])
    assert not res.fell or gains[0] < 0
    return rec, ctrl


@pytest.fixture(scope="module")
def lean_off(engine, hoap2) -> LoadErrors:
    """The leaning posture held 6 s without feedback."""
    return lean(engine, hoap2, (0.0, 0.0))[0]


def test_leaning_posture_is_off_centre_and_stays(lean_off) -> None:
    """Without feedback the load stays at the front-left, as the posture is built: ε_l > 0
    and ε_f > 0 in every record from the end of the ramp to the end (the sizes, per engine:
    ``benchmarks/pinned_runs.py``)."""
    assert np.all(lean_off.window(1.5, 6.0) > 0)


def test_load_feedback_moves_the_load_to_the_sole_centre(engine, hoap2, lean_off) -> None:
    """γ = (0.1, 0.1), T_d = 0, ε low-passed with 0.5 s, from the end of the 1 s ramp. With
    eq. 5.9, Ċ = γ ε: a front-left load (ε > 0) raises both offsets, C_l, C_f > 0, which move
    the load back, so at the end |ε| is below the open-loop |ε| on both axes."""
    on, ctrl = lean(engine, hoap2, (0.1, 0.1))
    assert np.all(on.mean_abs(5.5, 6.0) < lean_off.mean_abs(5.5, 6.0))
    state = ctrl.state()
    assert state["feedback.C_l"] > 0 and state["feedback.C_f"] > 0


def test_load_feedback_with_the_opposite_sign_makes_it_worse(engine, hoap2, lean_off) -> None:
    """The sign check of docs/physics.md eq. 5.9: reversed, the load runs further to the front
    edge than without feedback (and the robot falls)."""
    rec, ctrl = lean(engine, hoap2, (-0.1, -0.1))
    assert rec.mean_abs(2.0, 2.5)[1] > lean_off.mean_abs(2.0, 2.5)[1]
    assert ctrl.state()["feedback.C_f"] < 0


@pytest.fixture(scope="module")
def walks(engine, hoap2, gait) -> dict[str, object]:
    """20 s walks, seed 0, by controller variant (distances: ``benchmarks/pinned_runs.py``)."""
    out = {"backend": engine.name}
    for label, name, extra in (("sine", "sine", {}),
                               ("cpg euler", "cpg", {"form": "cartesian"}),
                               ("cpg rk4", "cpg", {"form": "cartesian", "integrator": "rk4"}),
                               ("cpg phase euler", "cpg", {})):  # the default
        out[label] = run(engine, hoap2, make_controller(name, hoap2, gait, extra),
                         duration_s=20.0, seed=0)
    return out


@pytest.mark.slow
def test_cpg_walks_as_the_sine_it_encodes(request, walks) -> None:
    """RK4 and the phase-space form reproduce the sine targets to 1e-9 rad (above), so the walk
    is the sine's: the same outcome (fall or not), and the distance within the 1 % goal."""
    _engine_limit(request, walks["backend"], "same_targets_same_walk")
    sine = walks["sine"]
    assert sine.fell or sine.forward_m > 0
    for label in ("cpg rk4", "cpg phase euler"):
        res = walks[label]
        assert res.fell == sine.fell, label
        assert res.forward_m == pytest.approx(sine.forward_m, rel=0.01), label


def test_cpg_euler_walk_shows_its_amplitude_bias(request, walks) -> None:
    """Cartesian Euler (the thesis' choice) has the O(Δt ω² / γ μ) amplitude bias (above), far
    above RK4's error: its walk departs from the sine's by more than RK4's does."""
    _engine_limit(request, walks["backend"], "euler_bias_visible")
    sine = walks["sine"].forward_m
    euler, rk4 = walks["cpg euler"].forward_m, walks["cpg rk4"].forward_m
    assert abs(euler - sine) > abs(rk4 - sine)
