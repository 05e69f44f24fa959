"""Hopf oscillator networks against closed forms (docs/physics.md §1.2 and I7)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from locoframe.controllers.hopf import (
    CartesianHopfNetwork,
    HopfNetwork,
    HopfParams,
    PhaseHopfNetwork,
    wrap_angle,
)
from locoframe.errors import ConfigError

DT = 1e-3
F = 1.0  # Hz
OMEGA = 2 * np.pi * F
GAMMA = 15.0
FORMS = [PhaseHopfNetwork, CartesianHopfNetwork]

# Thesis Fig. 4.1, nodes l/r hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll (0-4, 5-9)
PAIRS = [(1, 2), (2, 3), (1, 0), (0, 4), (6, 7), (7, 8), (6, 5), (5, 9), (1, 6)]
SRC = np.array([a for a, b in PAIRS] + [b for a, b in PAIRS])
DST = np.array([b for a, b in PAIRS] + [a for a, b in PAIRS])


def gait(seed: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A HOAP-2-like sine gait: amplitudes 0.05–0.5 rad, arbitrary phases and offsets, (10,)."""
    rng = np.random.default_rng(seed)
    amplitude = np.linspace(0.05, 0.5, 10)
    rng.shuffle(amplitude)
    return amplitude, rng.uniform(-np.pi, np.pi, 10), rng.uniform(-0.3, 0.3, 10)


def params(beta: float = 1.0, **kwargs: object) -> HopfParams:
    A, phi, C = gait()
    return HopfParams.from_sine(A, phi, C, F, src=SRC, dst=DST, beta=beta, **kwargs)


def sine(t: np.ndarray) -> np.ndarray:
    """(T, 10) closed-form gait A sin(2π f t + φ) + C at times t (T,)."""
    A, phi, C = gait()
    return A * np.sin(OMEGA * t[:, None] + phi) + C


def times(n_steps: int) -> np.ndarray:
    return DT * np.arange(1, n_steps + 1)


def lock_error(net: HopfNetwork, phi: np.ndarray) -> float:
    """Largest |(θ_i − θ_ref) − (φ_i − φ_ref)| over the network, wrapped, rad."""
    theta = net.phases()
    return float(np.abs(wrap_angle(theta - theta[1] - (phi - phi[1]))).max())


# --- encoding the sine gait (4.12 corrected) ---------------------------------------------------


def test_cartesian_rk4_reproduces_sine_within_1e3_over_20s() -> None:
    net = CartesianHopfNetwork(params(), gait()[1], integrator="rk4")
    err = np.abs(net.run(DT, 20_000) - sine(times(20_000))).max()
    assert err < 1e-3  # measured 8e-10


def test_cartesian_euler_error_is_the_euler_amplitude_bias() -> None:
    """Explicit Euler inflates a rotation by (1 + Δt²ω²) per step; γ_r pulls back, so r settles
    at μ + Δt ω² / (4 γ_r μ) (0.013 rad for μ = 0.05, 1.3e-3 for μ = 0.5). The error stays below
    that bias plus 5e-4 rad of phase error over 20 s, and the orbit itself is right."""
    A, phi, _ = gait()
    net = CartesianHopfNetwork(params(), phi)
    err = np.abs(net.run(DT, 20_000) - sine(times(20_000))).max(axis=0)
    bias = DT * OMEGA**2 / (4 * GAMMA * A)
    assert np.all(err < bias + 5e-4)
    assert lock_error(net, phi) < 1e-4  # measured 4e-5


def test_printed_412_initial_condition_is_a_time_reversed_sine() -> None:
    """As printed (y = +μ cos φ) the output runs backwards and the network unlocks."""
    A, phi, C = gait()
    net = CartesianHopfNetwork(params(), phi)
    net.set_state(np.stack([A * np.sin(phi) + C, A * np.cos(phi), C]))
    err = np.abs(net.run(DT, 20_000) - sine(times(20_000))).max(axis=0)
    assert err.max() > 0.1
    assert np.all(err[A >= 0.2] > 0.1)


def test_corrected_412_starts_on_the_cycle_at_the_sine() -> None:
    A, phi, C = gait()
    net = CartesianHopfNetwork(params(), phi)
    x, y, c = net.state
    np.testing.assert_allclose(x, A * np.sin(phi) + C, atol=1e-15)
    np.testing.assert_allclose(y, -A * np.cos(phi), atol=1e-15)
    np.testing.assert_array_equal(c, C)
    np.testing.assert_allclose(net.outputs(), A * np.sin(phi) + C, atol=1e-15)
    np.testing.assert_allclose(net.amplitudes(), A, atol=1e-15)
    np.testing.assert_allclose(wrap_angle(net.phases() - phi), 0.0, atol=1e-12)


def test_phase_space_euler_reproduces_sine_exactly() -> None:
    net = PhaseHopfNetwork(params(), gait()[1])
    assert np.abs(net.run(DT, 20_000) - sine(times(20_000))).max() < 1e-9


# --- coupling ------------------------------------------------------------------------------------


@pytest.mark.parametrize("beta", [5.0, 50.0])
def test_cartesian_coupling_keeps_amplitude_during_locking(beta: float) -> None:
    """4.10/4.11 change only the phase: |r − μ| stays < 2e-3 while the network locks from
    phases 1.4 rad off, even with the offset target moved. RK4, so that Euler's own bias
    (see above) is not measured."""
    A, phi, C = gait()
    start = phi + np.random.default_rng(7).uniform(-1.0, 1.0, 10)
    net = CartesianHopfNetwork(params(beta), start, integrator="rk4")
    assert lock_error(net, phi) > 1.0
    worst = 0.0
    for k in range(5_000):
        if k == 1_000:
            net.set_offset_target(C + 0.2)
        net.step(DT)
        worst = max(worst, np.abs(net.amplitudes() - A).max())
    assert worst < 2e-3  # measured 4e-11 (β = 5), 5e-7 (β = 50)
    assert lock_error(net, phi) < 1e-2  # it did lock: measured 1.4e-3 (β = 5)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize(("beta", "cycles", "bound"), [(1.0, 5, 0.05), (1.0, 12, 0.01),
                                                       (5.0, 5, 0.01)])
def test_phase_kick_recovers_encoded_differences(
    form: type[HopfNetwork], beta: float, cycles: int, bound: float
) -> None:
    """Kick l_ankle_roll (4 oscillators away from the other leg's) by 0.5 rad.

    Measured after 5 cycles: 0.042 rad (β = 1), 5.4e-4 rad (β = 5); β = 1 needs 11.2 s."""
    phi = gait()[1]
    net = form(params(beta), phi)
    kick = np.zeros(10)
    kick[4] = 0.5
    net.shift_phase(kick)
    assert lock_error(net, phi) > 0.45
    for _ in range(round(cycles / F / DT)):
        net.step(DT)
    assert lock_error(net, phi) < bound


def test_small_kick_decays_like_the_linearised_laplacian() -> None:
    """Near lock δ̇ = −β L δ with L the graph Laplacian: compare the decay after 3 s."""
    beta, kick, t = 1.0, 0.02, 3.0
    phi = gait()[1]
    net = PhaseHopfNetwork(params(beta), phi)
    delta0 = np.zeros(10)
    delta0[4] = kick
    net.shift_phase(delta0)
    for _ in range(round(t / DT)):
        net.step(DT)
    L = np.zeros((10, 10))
    np.add.at(L, (DST, SRC), -beta)
    L[np.diag_indices(10)] = -L.sum(axis=1)
    w, V = np.linalg.eigh(L)
    delta = V @ (np.exp(-w * t) * (V.T @ delta0))
    predicted = np.abs(delta - delta[1]).max()
    assert predicted < 0.5 * kick  # it did decay
    assert lock_error(net, phi) == pytest.approx(predicted, rel=0.02)


def test_phase_shift_moves_phase_only() -> None:
    A, phi, C = gait()
    for form in FORMS:
        net = form(params(), phi)
        net.shift_phase(0.3)
        np.testing.assert_allclose(wrap_angle(net.phases() - phi - 0.3), 0.0, atol=1e-12)
        np.testing.assert_allclose(net.amplitudes(), A, atol=1e-15)
        np.testing.assert_allclose(net.offsets(), C, atol=1e-15)


# --- convergence of r and c ---------------------------------------------------------------------


def arbitrary_start(form: type[HopfNetwork], integrator: str) -> tuple[HopfNetwork, np.ndarray]:
    rng = np.random.default_rng(3)
    A = rng.uniform(0.2, 0.5, 10)
    p = dataclasses.replace(params(beta=2.0), mu=A)
    net = form(p, rng.uniform(-np.pi, np.pi, 10), r=rng.uniform(0.05, 1.0, 10),
               c=rng.uniform(-1.0, 1.0, 10), integrator=integrator)
    return net, A


@pytest.mark.parametrize(("form", "integrator"), [(PhaseHopfNetwork, "euler"),
                                                  (PhaseHopfNetwork, "rk4"),
                                                  (CartesianHopfNetwork, "rk4")])
def test_r_and_c_converge_from_arbitrary_starts(form: type[HopfNetwork], integrator: str) -> None:
    net, A = arbitrary_start(form, integrator)
    assert np.abs(net.amplitudes() - A).max() > 0.1
    for _ in range(30_000):
        net.step(DT)
    np.testing.assert_allclose(net.amplitudes(), A, atol=1e-6)
    np.testing.assert_allclose(net.offsets(), net.offset_target, atol=1e-9)
    assert lock_error(net, gait()[1]) < 1e-4  # measured 4e-6


def test_cartesian_euler_converges_to_its_exact_discrete_fixed_point() -> None:
    """The Euler map fixes r² = μ² + (1 − √(1 − Δt² ω²)) / (γ_r Δt) once locked."""
    net, A = arbitrary_start(CartesianHopfNetwork, "euler")
    for _ in range(30_000):
        net.step(DT)
    r_eq = np.sqrt(A**2 + (1 - np.sqrt(1 - (DT * OMEGA) ** 2)) / (GAMMA * DT))
    np.testing.assert_allclose(net.amplitudes(), r_eq, atol=1e-7)
    assert np.abs(r_eq - A).min() > 1e-3  # the bias is real, so this can tell


@pytest.mark.parametrize("form", FORMS)
def test_offset_follows_moved_target_in_closed_form(form: type[HopfNetwork]) -> None:
    """Euler on ċ = γ_c (C − c): c_k − C = (c_0 − C)(1 − γ_c Δt)^k, also after a move of C."""
    _, phi, C = gait()
    net = form(params(), phi)
    new_C = C + np.linspace(-0.2, 0.2, 10)
    net.set_offset_target(new_C)
    np.testing.assert_array_equal(net.offset_target, new_C)
    for _ in range(100):
        net.step(DT)
    expected = new_C + (C - new_C) * (1 - GAMMA * DT) ** 100
    np.testing.assert_allclose(net.offsets(), expected, atol=1e-14)
    assert np.abs(net.offsets() - C).max() > 0.1


# --- forms and integrators ----------------------------------------------------------------------


def test_phase_space_and_cartesian_forms_agree() -> None:
    """Same ODE: off the cycle, unlocked, with a moved offset target, RK4 trajectories agree."""
    rng = np.random.default_rng(5)
    start = gait()[1] + rng.uniform(-1, 1, 10)
    r0 = rng.uniform(0.1, 0.8, 10)
    c0 = rng.uniform(-0.5, 0.5, 10)
    nets = [form(params(5.0), start, r=r0, c=c0, integrator="rk4") for form in FORMS]
    outs = []
    for net in nets:
        net.run(DT, 200)
        net.set_offset_target(0.1)
        outs.append(net.run(DT, 3_000))
    assert np.abs(outs[0] - outs[1]).max() < 1e-8
    np.testing.assert_allclose(nets[0].amplitudes(), nets[1].amplitudes(), atol=1e-8)
    np.testing.assert_allclose(wrap_angle(nets[0].phases() - nets[1].phases()), 0.0, atol=1e-8)
    np.testing.assert_allclose(nets[0].offsets(), nets[1].offsets(), atol=1e-12)
    assert np.abs(outs[0][0] - outs[0][-1]).max() > 0.1  # something happened


def test_rk4_more_accurate_than_euler_for_the_amplitude_transient() -> None:
    """ṙ = γ(μ² − r²) r has r(t)² = μ² / (1 + (μ²/r0² − 1) e^{−2γμ²t})."""
    mu, r0, T = np.array([0.5, 1.0]), np.array([0.1, 1.5]), 1.0
    p = HopfParams(mu=mu, omega=OMEGA, C=0.0, gamma_r=GAMMA, gamma_c=GAMMA,
                   src=[], dst=[], psi=[], beta=[])
    exact = mu / np.sqrt(1 + (mu**2 / r0**2 - 1) * np.exp(-2 * GAMMA * mu**2 * T))
    errors = {}
    for integ in ("euler", "rk4"):
        for form in FORMS:
            net = form(p, 0.0, r=r0, integrator=integ)
            net.run(DT, round(T / DT))
            errors[form.form, integ] = np.abs(net.amplitudes() - exact).max()
    for form in FORMS:
        assert errors[form.form, "rk4"] < 1e-3 * errors[form.form, "euler"]
    assert errors["phase", "euler"] > 1e-5  # Euler's error is visible here


def test_rk4_more_accurate_than_euler_for_the_cartesian_sine() -> None:
    errs = []
    for integ in ("euler", "rk4"):
        net = CartesianHopfNetwork(params(), gait()[1], integrator=integ)
        errs.append(np.abs(net.run(DT, 5_000) - sine(times(5_000))).max())
    assert errs[1] < 1e-3 * errs[0]


# --- start of locomotion (§4.4.1) and the r → 0 guard -------------------------------------------


@pytest.mark.parametrize("form", FORMS)
def test_start_from_zero_amplitude_has_no_nan(form: type[HopfNetwork]) -> None:
    """r = 0, c = joint angles: outputs start at the posture, stay finite, c → C. r = 0 is an
    equilibrium of 4.2, so the amplitude stays exactly 0."""
    _, phi, C = gait()
    posture = np.linspace(-0.4, 0.4, 10)
    net = form.start_of_locomotion(params(50.0), posture, phi)
    np.testing.assert_array_equal(net.outputs(), posture)
    for _ in range(3_000):
        net.step(DT)
        assert np.all(np.isfinite(net.state))
    np.testing.assert_array_equal(net.amplitudes(), 0.0)
    np.testing.assert_allclose(net.outputs(), C, atol=1e-12)


@pytest.mark.parametrize("form", FORMS)
def test_start_from_small_amplitude_grows_to_mu(form: type[HopfNetwork]) -> None:
    """With γ_r raised so every μ grows at γ_r μ² = 5 /s, r0 = 1e-3 reaches μ in seconds."""
    A, phi, _ = gait()
    p = dataclasses.replace(params(50.0), gamma_r=5.0 / A**2)
    net = form.start_of_locomotion(p, np.zeros(10), phi, r0=1e-3, integrator="rk4")
    for _ in range(5_000):
        net.step(DT)
        assert np.all(np.isfinite(net.state))
    np.testing.assert_allclose(net.amplitudes(), A, rtol=1e-3)
    assert lock_error(net, phi) < 1e-3


def test_cartesian_guard_switches_coupling_off_below_eps() -> None:
    """r_i r_j = 1e-14 < eps = 1e-12: R_ij = 0, so phases move exactly as without coupling;
    with eps below the product, coupling acts (the unit vectors are well defined)."""
    phi = gait()[1] + np.random.default_rng(2).uniform(-1, 1, 10)
    uncoupled = dataclasses.replace(params(50.0), beta=np.zeros(SRC.size))
    runs = {}
    for name, p, eps in (("guarded", params(50.0), 1e-12), ("free", uncoupled, 1e-12),
                         ("unguarded", params(50.0), 1e-16)):
        net = CartesianHopfNetwork(p, phi, r=1e-7, coupling_eps=eps)
        net.run(DT, 10)
        runs[name] = net.phases()
    np.testing.assert_array_equal(runs["guarded"], runs["free"])
    assert np.abs(runs["unguarded"] - runs["free"]).max() > 1e-3


# --- parameters and errors ----------------------------------------------------------------------


def test_psi_defaults_to_encoded_phase_differences() -> None:
    p = params()
    phi = gait()[1]
    np.testing.assert_allclose(p.psi, phi[DST] - phi[SRC])
    np.testing.assert_allclose(p.omega, OMEGA)
    with pytest.raises(ValueError):
        p.mu[0] = 1.0  # read-only


def test_on_the_cycle_the_coupling_is_silent() -> None:
    """With ψ from the gait, every coupling term is 0 at t = 0, so one Euler step advances the
    phase by ω Δt (phase space) or by the Euler rotation angle atan(ω Δt) (Cartesian)."""
    phi = gait()[1]
    for form, advance in ((PhaseHopfNetwork, OMEGA * DT), (CartesianHopfNetwork,
                                                           np.arctan(OMEGA * DT))):
        net = form(params(50.0), phi)
        net.step(DT)
        np.testing.assert_allclose(wrap_angle(net.phases() - phi), advance, rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"mu": [0.1, -0.1]}, "mu"), ({"omega": [1.0, 2.0, 3.0]}, "omega"),
     ({"src": [0, 2], "dst": [1, 0]}, "src"), ({"beta": [-1.0]}, "beta"),
     ({"dst": [1, 0]}, "dst"), ({"C": [np.nan, 0.0]}, "C")],
)
def test_bad_params_name_the_field(kwargs: dict[str, object], field: str) -> None:
    base = {"mu": [0.1, 0.2], "omega": 1.0, "C": 0.0, "gamma_r": 1.0, "gamma_c": 1.0,
            "src": [0], "dst": [1], "psi": 0.0, "beta": 1.0}
    with pytest.raises(ConfigError) as info:
        HopfParams(**{**base, **kwargs})
    assert info.value.field == field


def test_unknown_integrator_lists_the_known_ones() -> None:
    with pytest.raises(ConfigError, match="euler, rk4"):
        PhaseHopfNetwork(params(), 0.0, integrator="rk45")


def test_bad_state_shape_is_an_error() -> None:
    net = CartesianHopfNetwork(params(), 0.0)
    with pytest.raises(ConfigError) as info:
        net.set_state(np.zeros((2, 10)))
    assert info.value.field == "state"


def test_compiled_phase_euler_is_the_numpy_derivative() -> None:
    """The compiled Euler step (the per-step path) against ``_derivative`` in numpy, from an
    arbitrary start with coupling, over 2000 steps, moving the offset target on the way."""
    net, _ = arbitrary_start(PhaseHopfNetwork, "euler")
    ref = net.state
    k = np.empty_like(ref)
    dt = 1e-3
    for i in range(2000):
        if i == 700:
            net.set_offset_target(net.offset_target + 0.1)
        net._derivative(ref, k)  # numpy, on its own copy of the state
        ref += k * dt
        net.step(dt)
    assert np.abs(net.state - ref).max() < 1e-12
    assert np.abs(net.state - arbitrary_start(PhaseHopfNetwork, "euler")[0].state).max() > 0.1


@pytest.mark.parametrize("form", [PhaseHopfNetwork, CartesianHopfNetwork])
@pytest.mark.parametrize("integrator", ["euler", "rk4"])
def test_step_into_is_step_then_outputs(form: type[HopfNetwork], integrator: str) -> None:
    """The controller's per-step call (compiled for the phase form with Euler) gives the
    outputs of ``step`` then ``outputs``, bit for bit, written at ``idx`` only."""
    a, _ = arbitrary_start(form, integrator)
    b, _ = arbitrary_start(form, integrator)
    idx = np.arange(a.n)[::-1] * 2 + 1  # a permutation into every other slot of q
    q = np.full(2 * a.n + 1, 7.0)
    for i in range(1500):
        a.step(1e-3)
        b.step_into(1e-3, q, idx)
        assert np.array_equal(q[idx], a.outputs()), i
    assert np.array_equal(a.state, b.state) and a.time == b.time
    assert np.all(q[::2] == 7.0)
