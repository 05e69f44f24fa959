"""µs per step of the Hopf CPG networks: the 10-node HOAP-2 network and a 13-node one.

Run: ``python benchmarks/bench_cpg.py [--steps N] [--repeats R]``. Prints the best of R runs of
N steps each (dt = 1 ms), for both forms and both integrators, plus the encoding error of the
Cartesian form against the sine gait over 20 s.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from locoframe.controllers.cpg_network import CpgNetwork
from locoframe.controllers.hopf import (
    CartesianHopfNetwork,
    HopfNetwork,
    HopfParams,
    PhaseHopfNetwork,
)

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=5)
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


if __name__ == "__main__":
    main()
