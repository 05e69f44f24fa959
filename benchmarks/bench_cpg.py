"""µs per step of the Hopf CPG networks (the 10-node HOAP-2 network and a 13-node one), of the
CPG controller, and the walk-loop rate with the CPG versus the sine controller on MuJoCo.

Run: ``python benchmarks/bench_cpg.py [--steps N] [--repeats R] [--walk-s S] [--no-walk]``.
Prints the best of R runs of N steps each (dt = 1 ms), for both forms and both integrators, the
encoding error of the Cartesian form against the sine gait over 20 s, µs per
``CpgController.step`` (HOAP-2 starter gait, after the start-up ramp, no feedback) next to
``SineController.step``, the same with load feedback on fixed foot loads (the compiled step and
the controller's Python path) with ``phase()``, and step-loop steps/s with sine, cpg Euler and
cpg RK4, interleaved R times; the ratios are of medians measured in this one run (the machine
is shared and noisy).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from locoframe.controller import Controller
from locoframe.controllers.cpg import CpgController
from locoframe.controllers.cpg_network import CpgNetwork
from locoframe.controllers.hopf import (
    CartesianHopfNetwork,
    HopfNetwork,
    HopfParams,
    PhaseHopfNetwork,
)
from locoframe.controllers.sine import SineController
from locoframe.controllers.sine_gait import load_gait
from locoframe.registry import get_registry
from locoframe.robot import Robot, load_robot
from locoframe.run import run

DT = 1e-3
NETWORK_FILE = Path(__file__).resolve().parents[1] / "robots" / "hoap2" / "cpg_network.toml"


def hoap2_params(rng: np.random.Generator) -> tuple[HopfParams, np.ndarray]:
    """The HOAP-2 network of thesis Fig. 4.1 encoding a random 1 Hz sine gait; phases (10,)."""
    net = CpgNetwork.from_toml(NETWORK_FILE)
    n = len(net.nodes)
    phase = rng.uniform(-np.pi, np.pi, n)
    params = net.hopf_params(
        amplitude=np.linspace(0.05, 0.5, n), phase=phase, offset=rng.uniform(-0.3, 0.3, n),
        frequency=1.0,
    )
    return params, phase


def chain13_params(rng: np.random.Generator) -> tuple[HopfParams, np.ndarray]:
    """13 oscillators (legs, torso, arms) in a bidirectional tree of 12 pairs; phases (13,)."""
    pairs = [(1, 2), (2, 3), (1, 0), (0, 4), (6, 7), (7, 8), (6, 5), (5, 9), (1, 10), (10, 6),
             (10, 11), (10, 12)]
    src = [a for a, b in pairs] + [b for a, b in pairs]
    dst = [b for a, b in pairs] + [a for a, b in pairs]
    phase = rng.uniform(-np.pi, np.pi, 13)
    params = HopfParams.from_sine(
        np.linspace(0.05, 0.5, 13), phase, rng.uniform(-0.3, 0.3, 13), 1.0, src=src, dst=dst
    )
    return params, phase


def us_per_step(net: HopfNetwork, steps: int, repeats: int) -> float:
    """Best-of-``repeats`` wall time of one :meth:`HopfNetwork.step`, µs."""
    for _ in range(1000):
        net.step(DT)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            net.step(DT)
        best = min(best, (time.perf_counter() - t0) / steps)
    return best * 1e6


def encoding_error(params: HopfParams, phase: np.ndarray, integrator: str) -> np.ndarray:
    """(N,) max |x − (A sin(ωt + φ) + C)| over 20 s for the Cartesian form."""
    net = CartesianHopfNetwork(params, phase, integrator=integrator)
    out = net.run(DT, 20_000)
    t = DT * np.arange(1, 20_001)[:, None]
    return np.abs(out - (params.mu * np.sin(params.omega * t + phase) + params.C)).max(axis=0)


class _Loads:
    """An observation with fixed foot loads (N): a tenth of the weight on each sensor."""

    def __init__(self, robot: Robot):
        self.foot_loads = np.full((2, 4), robot.mass * 9.81 / 8)


def controller_us_per_step(ctrl: Controller, robot: Robot, steps: int, repeats: int,
                           obs: object = None, python_path: bool = False) -> float:
    """Best-of-``repeats`` wall time of one ``ctrl.step`` (observation ``obs``) after the
    ramp, µs; ``python_path``: the CPG controller held to its Python path."""
    ctrl.reset(robot, np.random.default_rng(0), dt=DT, q0=robot.standing_roles)
    if python_path:
        ctrl._fused = False  # type: ignore[attr-defined]
    k = 0
    for _ in range(3000):  # through the start-up ramp (≤ one period of a 1 Hz gait)
        ctrl.step(k * DT, None)
        k += 1
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            ctrl.step(k * DT, obs)
            k += 1
        best = min(best, (time.perf_counter() - t0) / steps)
    return best * 1e6


def phase_us(ctrl: Controller, steps: int, repeats: int) -> float:
    """Best-of-``repeats`` wall time of one ``ctrl.phase()`` (the sampler asks every step)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(steps):
            ctrl.phase()
        best = min(best, (time.perf_counter() - t0) / steps)
    return best * 1e6


def controller_variants(gait: object) -> dict[str, Controller]:
    """Sine and the CPG (Cartesian Euler, Cartesian RK4, phase Euler) on ``gait``."""
    return {"sine": SineController({"gait": gait}),
            "cpg phase euler (default)": CpgController({"gait": gait}),
            "cpg cartesian euler": CpgController({"gait": gait, "form": "cartesian"}),
            "cpg cartesian rk4": CpgController({"gait": gait, "form": "cartesian",
                                                "integrator": "rk4"})}


def walk_rates(robot: Robot, gait: object, seconds: float, repeats: int) -> None:
    """Print median step-loop steps/s per controller on MuJoCo (the ``blocks`` plan where the
    controller declares block targets, else ``step``) and the ratios to sine."""
    backend = get_registry().get("backends", "mujoco")()
    backend.load(robot)
    rates: dict[str, list[float]] = {}
    for _ in range(repeats):  # interleaved
        for label, ctrl in controller_variants(gait).items():
            res = run(backend, robot, ctrl, duration_s=seconds, seed=0, settle_s=0.2,
                      stepping="blocks" if ctrl.block_targets else "step")
            rates.setdefault(label, []).append(res.steps_per_second)
    backend.close()
    sine = statistics.median(rates["sine"])
    print(f"walk loop, MuJoCo {backend.engine_version()}, {seconds:g} s x {repeats}, median:")
    for label, values in rates.items():
        med = statistics.median(values)
        print(f"  {label:26s} {med:8.0f} steps/s  ratio to sine {med / sine:5.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--walk-s", type=float, default=10.0, help="walk length, s")
    parser.add_argument("--no-walk", action="store_true", help="skip the MuJoCo walk loop")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    print(f"numpy {np.__version__}; best of {args.repeats} x {args.steps} steps, dt = 1 ms")
    for label, (params, phase) in (("HOAP-2, N=10, E=18", hoap2_params(rng)),
                                   ("tree,   N=13, E=24", chain13_params(rng))):
        for form in (CartesianHopfNetwork, PhaseHopfNetwork):
            for integrator in ("euler", "rk4"):
                net = form(params, phase, integrator=integrator)
                us = us_per_step(net, args.steps, args.repeats)
                print(f"{label}  {form.form:9s}  {integrator:5s}  {us:6.2f} us/step")
    params, phase = hoap2_params(np.random.default_rng(0))
    for integrator in ("euler", "rk4"):
        err = encoding_error(params, phase, integrator)
        print(f"Cartesian {integrator:5s} encoding error over 20 s: max {err.max():.2e} rad "
              f"(mu = {params.mu.min():.2f}: {err[params.mu.argmin()]:.2e}, "
              f"mu = {params.mu.max():.2f}: {err[params.mu.argmax()]:.2e})")
    robot = load_robot(get_registry().robot_path("hoap2"))
    gait = load_gait(robot.gaits_dir / "starter.toml")
    for label, ctrl in controller_variants(gait).items():
        us = controller_us_per_step(ctrl, robot, args.steps, args.repeats)
        print(f"controller step, HOAP-2 starter  {label:26s} {us:6.2f} us/step")
    loads = _Loads(robot)
    for label, python_path in (("compiled", False), ("Python path", True)):
        ctrl = CpgController({"gait": gait, "feedback_gains": (0.01, 0.01)})
        us = controller_us_per_step(ctrl, robot, args.steps, args.repeats, loads, python_path)
        print(f"controller step with load feedback, phase euler, {label:11s} {us:6.2f} us/step; "
              f"phase() {phase_us(ctrl, args.steps, args.repeats):5.2f} us")
    if not args.no_walk and "mujoco" in get_registry().classes("backends"):
        walk_rates(robot, gait, args.walk_s, args.repeats)


if __name__ == "__main__":
    main()
